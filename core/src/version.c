/* hoplite — version. */
#include "internal.h"

const char *hl_version(void)
{
    return HL_VERSION_STRING;
}
