/* A shared library that is not a hoplite plug-in: no hoplite_plugin_entry. */
int hoplite_plugin_entry_missing(void);
__attribute__((visibility("default"))) int hoplite_plugin_entry_missing(void)
{
    return 42;
}
