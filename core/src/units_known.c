/* hoplite — the unit strings of the built-in component library (units.c): a type table's
 * unit in this list is valid without reading the UDUNITS-2 database, so that making a
 * registry with the built-in library does not read it. The test kernel/units_known checks
 * that every entry parses with UDUNITS-2 and that every unit string of the built-in
 * library is here (a missing one would only cost start-up time, never a wrong check). */
#include <stdlib.h>
#include <string.h>

#include "units.h"

/* Sorted by strcmp. */
static const char *const known[] = {
    "",     "1",       "1/s",       "Hz",         "N",    "N*s/m",  "N/m",   "Pa",
    "Pa*s", "Pa*s/m^3", "Pa*s^2/m^3", "kg",        "kg*m^2", "kg/m^3", "m",     "m/rad",
    "m/s",  "m/s^2",   "m^2",       "m^3",        "m^3/(s*Pa)", "m^3/rev", "m^3/s", "rad",
    "rad/s", "s",
};

static int cmp(const void *key, const void *elem)
{
    return strcmp(key, *(const char *const *)elem);
}

int hl_units_known(const char *unit)
{
    return bsearch(unit, known, sizeof known / sizeof known[0], sizeof known[0], cmp) != NULL;
}

const char *const *hl_units_known_list(size_t *n)
{
    *n = sizeof known / sizeof known[0];
    return known;
}
