/* hoplite drawing library — the table of hoplite/draw_api.h. */
#include <stddef.h>

#include <hoplite/draw.h>
#include <hoplite/draw_api.h>

static const hl_draw_api api_v2 = {
    HL_DRAW_API_VERSION, hl_plot_write,     hl_render_write,       hl_draw_parse_size,
    hl_draw_format_of,   hl_plot_results,   hl_render_layout_json, hl_render_symbols_json,
};

const hl_draw_api *hl_draw_api_get(int version)
{
    return version == HL_DRAW_API_VERSION ? &api_v2 : NULL;
}
