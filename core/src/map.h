/* hoplite — string-keyed hash map (build time only). Zero-initialise to create. */
#ifndef HOPLITE_MAP_H
#define HOPLITE_MAP_H

#include <stddef.h>
#include <stdint.h>

typedef struct hl_map {
    char **keys;
    size_t *vals;
    size_t n, cap;
} hl_map;

void hl_map_free(hl_map *m);
/* 1 and *val when found, else 0. */
int hl_map_get(const hl_map *m, const char *key, size_t *val);
/* 1 inserted, 0 replaced, -1 out of memory. */
int hl_map_put(hl_map *m, const char *key, size_t val);

#endif
