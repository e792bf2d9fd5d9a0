/* hoplite CLI — the drawing library, for the commands that draw (cli.h, hl_cli_draw). */
#include <hoplite/draw_api.h>

#include "cli.h"

const hl_draw_api *hl_cli_draw(const hl_cli *cli, hl_diag *d)
{
    (void)cli;
    const hl_draw_api *api = hl_draw_api_get(HL_DRAW_API_VERSION);
    if (!api)
        hl_diag_error(d, HL_ERR_INTERNAL, hl_where_none(),
                      "the drawing library does not provide version %d of its functions",
                      HL_DRAW_API_VERSION);
    return api;
}
