/* hoplite — the registry of component types.
 *
 * A registry is an object the caller creates and passes around (no global state). It holds
 * const type tables by name, checks each table on registration, and owns the unit system
 * (UDUNITS-2, with hoplite's additions `rev` and `deg`) that parameters are converted with.
 * Ownership: hl_registry_create() -> hl_registry_destroy(); the tables themselves stay
 * owned by whoever registered them (static data, or a loaded plug-in that outlives the
 * registry).
 */
#ifndef HOPLITE_REGISTRY_H
#define HOPLITE_REGISTRY_H

#include <stddef.h>

#include "api.h"

#include "component.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hl_registry hl_registry;

/* Create an empty registry; NULL (and a message in d) if the unit system fails to load. */
HL_API hl_registry *hl_registry_create(hl_diag *d);
HL_API void hl_registry_destroy(hl_registry *r);

/* Register a type. Refuses (HL_ERR_DUPLICATE / HL_ERR_TYPE_TABLE, with a message naming
 * the type and `origin`) a duplicate name, a bad name, a missing init/step, a port or
 * parameter table with duplicates or bad units, a default outside its range.
 * origin: "built-in", or the plug-in's path; used in messages only. */
HL_API hl_status hl_registry_add(hl_registry *r, const hl_type *t, const char *origin, hl_diag *d);

/* Register a NULL-terminated list of types (a library's table). Stops at the first error. */
HL_API hl_status hl_registry_add_all(hl_registry *r, const hl_type *const *types,
                                     const char *origin, hl_diag *d);

/* Lookup by name; NULL when unknown. */
HL_API const hl_type *hl_registry_find(const hl_registry *r, const char *name);
/* Where a registered type came from ("built-in" or a plug-in path), NULL when unknown. */
HL_API const char *hl_registry_origin(const hl_registry *r, const char *name);

/* Types in name order: count, and the i-th. */
HL_API size_t hl_registry_count(const hl_registry *r);
HL_API const hl_type *hl_registry_at(const hl_registry *r, size_t i);

/* A registered type name close to `name` (for "did you mean"), or NULL. */
HL_API const char *hl_registry_suggest(const hl_registry *r, const char *name);

/* Parse a quantity "210 bar", "20 L/min", "-0.05 mm", "3" into SI for the unit `si_unit`
 * ("Pa", "m^3/s", "" for dimensionless). A missing unit means the value is already SI.
 * Returns HL_ERR_UNIT (wrong dimension or unknown unit) or HL_ERR_PARSE, with a message. */
HL_API hl_status hl_registry_quantity(const hl_registry *r, const char *text, const char *si_unit,
                                      double *out, hl_diag *d, hl_where w);

/* Convert a value between two units ("Pa" -> "bar"); for display. */
HL_API hl_status hl_registry_convert(const hl_registry *r, double value, const char *from,
                                     const char *to, double *out);
/* Whether two unit strings have the same dimension (1) or not (0); -1 if either is unknown. */
HL_API int hl_registry_units_compatible(const hl_registry *r, const char *a, const char *b);

#ifdef __cplusplus
}
#endif
#endif
