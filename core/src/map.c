/* hoplite — a string-keyed hash map (open addressing, FNV-1a), for name lookups at build
 * time. Keys are copied. Not used while stepping. */
#include <stdlib.h>
#include <string.h>
#include <hoplite/alloc.h>

#include "map.h"

static uint64_t fnv(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211ull;
    }
    return h;
}

void hl_map_free(hl_map *m)
{
    for (size_t i = 0; i < m->cap; i++)
        free(m->keys[i]);
    free(m->keys);
    free(m->vals);
    memset(m, 0, sizeof *m);
}

static int rehash(hl_map *m, size_t cap)
{
    char **keys = hl_calloc(cap, sizeof *keys);
    size_t *vals = hl_calloc(cap, sizeof *vals);
    if (!keys || !vals) {
        free(keys);
        free(vals);
        return 0;
    }
    for (size_t i = 0; i < m->cap; i++) {
        if (!m->keys[i])
            continue;
        size_t j = (size_t)fnv(m->keys[i]) & (cap - 1);
        while (keys[j])
            j = (j + 1) & (cap - 1);
        keys[j] = m->keys[i];
        vals[j] = m->vals[i];
    }
    free(m->keys);
    free(m->vals);
    m->keys = keys;
    m->vals = vals;
    m->cap = cap;
    return 1;
}

int hl_map_get(const hl_map *m, const char *key, size_t *val)
{
    if (!m->cap)
        return 0;
    size_t j = (size_t)fnv(key) & (m->cap - 1);
    while (m->keys[j]) {
        if (strcmp(m->keys[j], key) == 0) {
            if (val)
                *val = m->vals[j];
            return 1;
        }
        j = (j + 1) & (m->cap - 1);
    }
    return 0;
}

int hl_map_put(hl_map *m, const char *key, size_t val)
{
    if ((m->n + 1) * 2 > m->cap && !rehash(m, m->cap ? m->cap * 2 : 64))
        return -1;
    size_t j = (size_t)fnv(key) & (m->cap - 1);
    while (m->keys[j]) {
        if (strcmp(m->keys[j], key) == 0) {
            m->vals[j] = val;
            return 0;
        }
        j = (j + 1) & (m->cap - 1);
    }
    size_t n = strlen(key);
    char *k = hl_malloc(n + 1);
    if (!k)
        return -1;
    memcpy(k, key, n + 1);
    m->keys[j] = k;
    m->vals[j] = val;
    m->n++;
    return 1;
}
