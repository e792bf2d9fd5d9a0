/* hoplite — version. */
#include <hoplite/version.h>

const char *hl_version(void)
{
    return HL_VERSION_STRING;
}
