/* hoplite drawing library — its entry point for programs that load it at run time.
 *
 * libhoplite-draw (OSMesa, FreeType, libpng: plots, block diagrams, figures) is a library
 * of its own so that what only simulates never maps OSMesa and LLVM. A program may link it
 * (-lhoplite-draw, pkg-config hoplite-draw) and call plot.h, render.h and draw.h directly,
 * or load it with dlopen(HL_DRAW_LIBRARY) only when it draws, look up HL_DRAW_API_SYMBOL
 * and call it with HL_DRAW_API_VERSION: the table it returns holds the functions a drawing
 * command needs (the `hoplite` program does this for plot, render and diagnose's figures).
 */
#ifndef HOPLITE_DRAW_API_H
#define HOPLITE_DRAW_API_H

#include <hoplite/api.h>
#include <hoplite/plot.h>
#include <hoplite/render.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The file name dlopen() finds the library by (its SONAME). */
#define HL_DRAW_LIBRARY "libhoplite-draw.so.0"
/* The entry point's name, and the version of the table below: bumped when it changes. */
#define HL_DRAW_API_SYMBOL "hl_draw_api_get"
#define HL_DRAW_API_VERSION 2

typedef struct hl_draw_api {
    int version; /* HL_DRAW_API_VERSION of the library */
    hl_status (*plot_write)(const hl_plot_spec *spec, const char *path, hl_diag *d);
    hl_status (*render_write)(const hl_model *m, const hl_render_opts *o, const char *path,
                              hl_diag *d);
    int (*parse_size)(const char *s, int *w, int *h);
    int (*format_of)(const char *path);
    hl_status (*plot_results)(const hl_plot_request *r, const hl_registry *reg,
                              const char *path, hl_diag *d);
    /* version 2: hoplite studio's symbols and layouts (render.h) */
    hl_status (*render_layout_json)(const hl_model *m, const hl_render_opts *o, char **out,
                                    size_t *len, hl_diag *d);
    hl_status (*render_symbols_json)(const hl_registry *reg, char **out, size_t *len,
                                     hl_diag *d);
} hl_draw_api;

typedef const hl_draw_api *(*hl_draw_api_fn)(int version);

/* The table of version `version`, or NULL when this library does not provide it. */
HL_API const hl_draw_api *hl_draw_api_get(int version);

#ifdef __cplusplus
}
#endif
#endif
