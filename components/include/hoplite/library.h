/* hoplite — the built-in component library (components/, one file per type; the types are
 * described in docs/components/). */
#ifndef HOPLITE_LIBRARY_H
#define HOPLITE_LIBRARY_H

#include <hoplite/api.h>
#include <hoplite/registry.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Register every built-in type in r (origin "built-in"). Returns HL_OK, or the first
 * refusal of hl_registry_add with its message in d (a type of that name is already in r). */
HL_API hl_status hl_library_register(hl_registry *r, hl_diag *d);

#ifdef __cplusplus
}
#endif
#endif
