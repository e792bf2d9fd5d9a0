/* A plug-in built for another ABI: its info block says HL_ABI_VERSION + 1. The entry point
 * is written out by hand (HL_PLUGIN_DEFINE always writes this build's ABI). */
#include <hoplite/plugin.h>

static hl_status never_called(hl_registry *r, const char *origin, hl_diag *d)
{
    (void)r;
    (void)origin;
    return hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(),
                         "the loader called a plug-in of the wrong ABI");
}

HL_PLUGIN_EXPORT const hl_plugin_info *hoplite_plugin_entry(void);
HL_PLUGIN_EXPORT const hl_plugin_info *hoplite_plugin_entry(void)
{
    static const hl_plugin_info info = {HL_ABI_VERSION + 1, "wrong-abi", never_called};
    return &info;
}
