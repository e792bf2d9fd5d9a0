/* hoplite studio — the local HTTP server behind `hoplite studio` (docs/studio.md).
 *
 * One process serves one folder to a page running in the user's browser on the same
 * machine. It is bound to 127.0.0.1 only; every request carries the random token printed
 * in the URL (header X-Hoplite-Token or the cookie the first page load sets), a Host naming
 * the loopback address and port (DNS rebinding) and, when it has one, an Origin of the
 * server itself (cross-site requests); paths are resolved under the served folder and
 * links out of it refused. Models are read, checked, run and written through libhoplite's
 * public API only (hoplite/netlist_json.h, netlist.h, hmf.h, job.h, batch.h).
 */
#ifndef HOPLITE_TOOLS_STUDIO_H
#define HOPLITE_TOOLS_STUDIO_H

#include <stddef.h>

#include <hoplite/draw_api.h>
#include <hoplite/job.h>

typedef struct hl_studio_opts {
    const char *folder;          /* served folder (the current directory when NULL) */
    const char *open;            /* model to open first, relative to folder, or NULL */
    unsigned port;               /* 0: any free port */
    const char *const *plugins;  /* plug-ins of the command line: the only ones loaded */
    size_t nplugins;
    hl_limits limits;            /* readers and results buffers */
    size_t max_body;             /* bytes of one request body (0: HL_STUDIO_MAX_BODY) */
    int max_runs;                /* runs at once (0: HL_STUDIO_MAX_RUNS) */
    const hl_draw_api *draw;     /* the drawing library: the symbols and layouts of
                                    hoplite render (render.h), the same for the page */
} hl_studio_opts;

#define HL_STUDIO_MAX_BODY ((size_t)16 << 20)
#define HL_STUDIO_MAX_RUNS 2

typedef struct hl_studio hl_studio;

/* Start serving (threads of its own). On success *out is running, and hl_studio_url gives
 * the URL to print. Problems (folder missing, port taken) go to d. */
hl_status hl_studio_start(const hl_studio_opts *o, hl_diag *d, hl_studio **out);
/* The URL with the token ("http://127.0.0.1:PORT/?token=..."), owned by s. */
const char *hl_studio_url(const hl_studio *s);
/* Stop serving: runs are stopped, threads joined, everything freed. */
void hl_studio_stop(hl_studio *s);

/* The studio is a library of its own, libhoplite-studio.so.0, which `hoplite studio`
 * loads with dlopen: libmicrohttpd and what it links (GnuTLS and ten more libraries) are
 * then mapped by that command only, not by every command (they cost each ~3 ms of
 * start-up). The program looks up HL_STUDIO_API_SYMBOL, a function that returns the table
 * below for the version asked (NULL for another). */
#define HL_STUDIO_LIBRARY "libhoplite-studio.so.0"
#define HL_STUDIO_API_SYMBOL "hl_studio_api_get"
#define HL_STUDIO_API_VERSION 1
typedef struct hl_studio_api {
    hl_status (*start)(const hl_studio_opts *o, hl_diag *d, hl_studio **out);
    const char *(*url)(const hl_studio *s);
    void (*stop)(hl_studio *s);
} hl_studio_api;
typedef const hl_studio_api *(*hl_studio_api_fn)(int version);
HL_API const hl_studio_api *hl_studio_api_get(int version);

#endif
