/* hoplite — version and plug-in ABI. */
#ifndef HOPLITE_VERSION_H
#define HOPLITE_VERSION_H

#include "api.h"

#define HL_VERSION_STRING "0.1.0"
/* Bumped whenever hl_type, hl_comp or any inline accessor of component.h changes layout.
 * A plug-in built against another ABI is refused. */
#define HL_ABI_VERSION 3

#ifdef __cplusplus
extern "C" {
#endif
/* The library's version string, e.g. "0.1.0". */
HL_API const char *hl_version(void);
#ifdef __cplusplus
}
#endif
#endif
