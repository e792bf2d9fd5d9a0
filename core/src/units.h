/* hoplite — units and dimensions through UDUNITS-2 (units.c). Private to core/src. */
#ifndef HOPLITE_UNITS_H
#define HOPLITE_UNITS_H

#include <stddef.h>

#include <hoplite/status.h>

typedef struct hl_units hl_units;
hl_units *hl_units_create(hl_diag *d);
void hl_units_destroy(hl_units *u);
/* Whether the unit system has read its database yet (it does on first need). */
int hl_units_loaded(const hl_units *u);

/* A dimension: an SI-coherent udunits unit, or "wildcard" (a plain number: takes the
 * dimension its context wants). Owned by whoever holds it; free with hl_dim_free. */
typedef struct hl_dim hl_dim;
hl_dim *hl_dim_wild(void);
hl_dim *hl_dim_copy(const hl_units *u, const hl_dim *a);
void hl_dim_free(hl_dim *d);
int hl_dim_is_wild(const hl_dim *d);
/* Parse a unit string; *scale_to_si converts a value in it to its SI-coherent unit
 * (offset units such as degC handled through value conversion: use hl_units_to_si). */
hl_status hl_units_parse(const hl_units *u, const char *unit, hl_dim **dim);
/* value in `unit` -> SI value and its dimension. */
hl_status hl_units_to_si(const hl_units *u, const char *unit, double value, double *si,
                         hl_dim **dim);
/* Convert an SI value of dimension `dim` to the unit `declared` ("" dimensionless). Fails
 * (HL_ERR_UNIT) when the dimensions differ; a wildcard dim passes value unchanged. */
hl_status hl_units_from_si(const hl_units *u, const hl_dim *dim, double si,
                           const char *declared, double *out);
/* Arithmetic on dimensions (results newly allocated; NULL on mismatch for add). */
hl_dim *hl_dim_mul(const hl_units *u, const hl_dim *a, const hl_dim *b);
hl_dim *hl_dim_div(const hl_units *u, const hl_dim *a, const hl_dim *b);
hl_dim *hl_dim_pow(const hl_units *u, const hl_dim *a, int power);
hl_dim *hl_dim_root(const hl_units *u, const hl_dim *a, int root);
/* For + and -: the common dimension (wildcards adopt the other), NULL if incompatible. */
hl_dim *hl_dim_add(const hl_units *u, const hl_dim *a, const hl_dim *b);
/* Whether dimensionless (or wildcard). */
int hl_dim_is_one(const hl_units *u, const hl_dim *a);
/* Format a dimension for messages into buf. */
void hl_dim_format(const hl_units *u, const hl_dim *a, char *buf, size_t n);
int hl_units_valid(const hl_units *u, const char *unit);

/* The built-in library's unit strings (units_known.c): valid without asking UDUNITS.
 * hl_units_known_list is the sorted list itself, for the test. */
int hl_units_known(const char *unit);
const char *const *hl_units_known_list(size_t *n);

#endif
