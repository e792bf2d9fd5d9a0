/* hoplite render — the block diagram of a netlist or Hopsan model (hoplite/render.h), drawn
 * by the drawing library. The model is loaded as 'hoplite check' loads it (no run, no
 * init), so a diagram can be drawn of a model that does not check yet, as long as it
 * reads. */
#include <stddef.h>
#include <string.h>

#include <hoplite/draw_api.h>

#include "cli.h"

typedef struct render_args {
    hl_cli_list pos; /* MODEL */
    const char *out, *system, *size;
    int auto_layout;
} render_args;

#define F(x) offsetof(render_args, x)
static const hl_cli_opt render_opts[] = {
    {"-o", NULL, HL_OPT_STRING, "FILE", "output image, .png or .svg (required)", F(out),
     HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {"--size", NULL, HL_OPT_STRING, "WxH",
     "fit the diagram into this many pixels (default: the\ndiagram's own size)", F(size),
     HL_NOFIELD, 0, 0, 0, NULL, "WIDTHxHEIGHT in pixels", NULL, NULL},
    {"--system", NULL, HL_OPT_STRING, "PATH",
     "draw the inside of subsystem PATH ('load', 'load.inner')", F(system), HL_NOFIELD, 0, 0,
     0, NULL, "a subsystem path", NULL, NULL},
    {"--auto-layout", NULL, HL_OPT_FLAG, NULL, "ignore the x/y hints", F(auto_layout),
     HL_NOFIELD, 0, 0, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F

static int render(const hl_cli *cli, void *vargs)
{
    static const char *const cmd = "render";
    const render_args *a = vargs;
    if (!a->out)
        return hl_cli_usage_error(cmd, "missing -o DIAGRAM.png or DIAGRAM.svg");
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite render: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    const hl_draw_api *api = hl_cli_draw(cli, d);
    hl_render_opts ro;
    memset(&ro, 0, sizeof ro);
    ro.system = a->system;
    ro.auto_layout = a->auto_layout;
    int code = -1;
    if (!api) {
        hl_cli_print_diag(d, stderr);
        code = HL_EXIT_FAILED;
    } else if (a->size && !api->parse_size(a->size, &ro.width, &ro.height)) {
        code = hl_cli_usage_error(cmd, "--size wants WIDTHxHEIGHT in pixels, each 100..8192");
    } else if (!api->format_of(a->out)) {
        code = hl_cli_usage_error(cmd, "-o '%s': the output must end in .png or .svg", a->out);
    }
    if (code >= 0) {
        hl_diag_destroy(d);
        return code;
    }
    hl_job_opts o = hl_cli_job_opts(cli, a->pos.v[0]);
    hl_job *job = NULL;
    hl_model *m = NULL;
    hl_status s = hl_job_create(&o, d, &job);
    if (s == HL_OK)
        s = hl_job_load(job, NULL, 0, d, &m, NULL);
    if (s == HL_OK)
        s = api->render_write(m, &ro, a->out, d);
    hl_cli_print_diag(d, stderr);
    if (m)
        hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return hl_cli_exit_code(s);
}

const hl_cli_cmd hl_cmd_render = {
    "render",
    "MODEL -o DIAGRAM.png|DIAGRAM.svg [options]\n"
    "(a MODEL ending in .hmf is a Hopsan model, imported first)",
    "draw the block diagram of a netlist",
    "Draw the block diagram of MODEL: each component as a symbol (pumps,\n"
    "accumulators, directional valves, cylinders, tanks, orifices, check and\n"
    "relief valves, pressure sources) or a labelled box, subsystems as dashed\n"
    "boxes, ports as dots with their names, and the connections coloured by\n"
    "domain (hydraulic, mechanic, rotational solid; signal dashed). Positions come\n"
    "from the x/y attributes of the netlist when every item has them, else from\n"
    "an automatic layered layout. The format follows the output file name.",
    render_opts,
    1,
    1,
    offsetof(render_args, pos),
    "missing MODEL (a netlist file)",
    NULL,
    sizeof(render_args),
    NULL,
    render,
};
