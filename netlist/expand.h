/* hoplite netlist — what each subsystem file expands to, counted once per file (internal to
 * netlist/): the netlist reader and the .hmf importer look a file up here before they
 * expand it, so that a file whose instances would pass the component limit is refused at
 * once, before any of them is made (issue 25: 31 files of 200 bytes, each including the
 * next twice, are 2^30 instances).
 *
 * Files are known by device and inode (the same file by any path is one file). The table
 * is a hash table: a model of many files costs no more per lookup than one of few.
 */
#ifndef HOPLITE_NETLIST_EXPAND_H
#define HOPLITE_NETLIST_EXPAND_H

#include <stddef.h>
#include <sys/types.h>

enum { NL_COUNT_NEW = 0, NL_COUNT_BUSY, NL_COUNT_DONE };

typedef struct nl_file_count {
    dev_t dev;
    ino_t ino;
    int used;     /* the slot holds a file */
    int state;    /* NL_COUNT_NEW, NL_COUNT_BUSY (being counted: a file on the way to
                     itself), NL_COUNT_DONE */
    size_t count; /* components and subsystem items of one instance, its subsystem files'
                     included, at most the cap it was counted with */
} nl_file_count;

typedef struct nl_count_table {
    nl_file_count *e;
    size_t n, cap;
} nl_count_table;

/* The entry of (dev, ino), made (state NL_COUNT_NEW) when absent; NULL when out of memory.
 * The pointer holds until the next nl_count_get. */
nl_file_count *nl_count_get(nl_count_table *t, dev_t dev, ino_t ino);
void nl_count_free(nl_count_table *t);

/* What the file `path` expands to: count(ctx, path) the first time the file is asked for
 * (which may ask for the files it names), the stored count after. A file that cannot be
 * found, or is asked for while it is being counted (it leads back to itself), counts 0:
 * reading it proper reports why. */
size_t nl_count_file(nl_count_table *t, const char *path,
                     size_t (*count)(void *ctx, const char *path), void *ctx);

/* a + b, at most cap. */
static inline size_t nl_count_add(size_t a, size_t b, size_t cap)
{
    return a >= cap || b >= cap - a ? cap : a + b;
}

#endif
