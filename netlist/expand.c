/* hoplite netlist — the table of what subsystem files expand to (expand.h). */
#include <stdint.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>

#include "expand.h"

static size_t slot_of(const nl_count_table *t, dev_t dev, ino_t ino)
{
    uint64_t h = (uint64_t)ino * 0x9e3779b97f4a7c15ull ^ (uint64_t)dev * 0xc2b2ae3d27d4eb4full;
    size_t j = (size_t)(h ^ (h >> 29)) & (t->cap - 1);
    while (t->e[j].used && !(t->e[j].dev == dev && t->e[j].ino == ino))
        j = (j + 1) & (t->cap - 1);
    return j;
}

static int grow(nl_count_table *t)
{
    size_t cap = t->cap ? 2 * t->cap : 16;
    nl_file_count *e = hl_calloc(cap, sizeof *e);
    if (!e)
        return 0;
    nl_count_table n = {e, 0, cap};
    for (size_t i = 0; i < t->cap; i++)
        if (t->e[i].used) {
            n.e[slot_of(&n, t->e[i].dev, t->e[i].ino)] = t->e[i];
            n.n++;
        }
    free(t->e);
    *t = n;
    return 1;
}

nl_file_count *nl_count_get(nl_count_table *t, dev_t dev, ino_t ino)
{
    if ((t->n + 1) * 2 > t->cap && !grow(t))
        return NULL;
    nl_file_count *f = &t->e[slot_of(t, dev, ino)];
    if (!f->used) {
        memset(f, 0, sizeof *f);
        f->used = 1;
        f->dev = dev;
        f->ino = ino;
        t->n++;
    }
    return f;
}

void nl_count_free(nl_count_table *t)
{
    free(t->e);
    memset(t, 0, sizeof *t);
}

size_t nl_count_file(nl_count_table *t, const char *path,
                     size_t (*count)(void *ctx, const char *path), void *ctx)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return 0;
    nl_file_count *f = nl_count_get(t, st.st_dev, st.st_ino);
    if (!f || f->state == NL_COUNT_BUSY)
        return 0;
    if (f->state == NL_COUNT_DONE)
        return f->count;
    f->state = NL_COUNT_BUSY;
    size_t n = count(ctx, path);
    /* counting the files below may have moved the entry */
    f = nl_count_get(t, st.st_dev, st.st_ino);
    if (f) {
        f->state = NL_COUNT_DONE;
        f->count = n;
    }
    return n;
}
