/* hoplite — the connection and node stages of the build (nodes.c): port endpoints joined
 * by a union-find, one node per group of joined endpoints, each component's node slots and
 * the start values written into the nodes. Private to core/src. */
#ifndef HOPLITE_NODES_H
#define HOPLITE_NODES_H

#include "compile.h"

/* An endpoint: one port (or one connection of a multi-port) of a component, or a boundary
 * port of a subsystem. */
enum { EL_COMP, EL_BOUNDARY };

typedef struct element {
    int kind;
    hl_comp *comp;   /* EL_COMP: the component */
    int port;        /* EL_COMP: port index (virtual input ports after the declared ones) */
    int k;           /* connection index of a multi-port */
    hl_sys *sys;     /* EL_BOUNDARY: the subsystem whose boundary port this is */
    int bport;       /* EL_BOUNDARY: index in sys->def->ports */
    size_t parent;   /* union-find */
    const hl_loc *loc; /* connect that attached it (for messages) */
    size_t node;     /* node index after grouping */
    size_t next;     /* next member of the same group, SIZE_MAX ends */
} element;

/* Per-group tallies, valid at the root. */
typedef struct tally {
    int domain; /* -1 unknown */
    int nc, nq, nout;
    size_t c_el, q_el, out_el; /* the element that is the C, Q or signal writer */
} tally;

typedef struct conn_ctx {
    element *el;
    tally *ta;
    size_t n, cap; /* elements, and the room for them in el */
    size_t capta;  /* room in ta */
    /* per component: first element index of each port (multi-ports: list via ports) */
    size_t **port_el;   /* [ncomps][nports_all] element of a single port and of a
                           HL_PORT_PLAIN_ONE port's first connection; other multi: SIZE_MAX */
    size_t **boundary_el; /* [nsystems][nports] */
    /* endpoint names: every component and subsystem item by its full name (index in
     * m->comps), every boundary port by its system's path and its name ("load.P1": index
     * in that system's def->ports) */
    hl_map items, bports;
    char *key; /* scratch for a lookup key */
    size_t keycap;
} conn_ctx;

/* The root of element i's group (path halving). */
static inline size_t uf_find(element *el, size_t i)
{
    while (el[i].parent != i) {
        el[i].parent = el[el[i].parent].parent;
        i = el[i].parent;
    }
    return i;
}

/* The endpoint's name in messages and variable names: "comp.port", "comp.port[k]" for a
 * multi-port connection, "sub.port" for a boundary port. Formats into buf as snprintf
 * does and returns the length of the whole name (buf NULL, n 0: the length only). */
size_t hl_el_name(const element *e, char *buf, size_t n);

/* Stage: every port's endpoint, and every connect statement joined (checked as it joins:
 * domains, at most one C, one Q and one signal writer per node). Sets cc->x. */
hl_status hl_stage_connect(compile_ctx *cc);
/* Stage: one node per group, C/Q pairing and unconnected-port checks, subsystem kinds
 * (all power boundary ports C -> C, all Q -> Q, none -> S, mixed is an error). */
hl_status hl_stage_nodes(compile_ctx *cc);
/* Stage: each component's slots (port_first, port_count) and node pointers. */
hl_status hl_stage_slots(compile_ctx *cc);
/* Stage: start values per slot, then into the nodes. */
hl_status hl_stage_starts(compile_ctx *cc);

/* Free cc->x (after the build, whether it succeeded or not). */
void hl_conn_free(compile_ctx *cc);

#endif
