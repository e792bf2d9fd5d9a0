/* hoplite render — the block diagram of a netlist or Hopsan model (render.h).
 * The model is loaded as 'hoplite check' loads it (no run, no init), so a diagram can be
 * drawn of a model that does not check yet, as long as it reads. */
#include <string.h>

#include "cli.h"
#include <hoplite/render.h>

void hl_cmd_render_help(FILE *f)
{
    fputs("Usage: hoplite render MODEL -o DIAGRAM.png|DIAGRAM.svg [options]\n"
          "(a MODEL ending in .hmf is a Hopsan model, imported first)\n"
          "\n"
          "Draw the block diagram of MODEL: each component as a symbol (pumps,\n"
          "accumulators, directional valves, cylinders, tanks, orifices, check and\n"
          "relief valves, pressure sources) or a labelled box, subsystems as dashed\n"
          "boxes, ports as dots with their names, and the connections coloured by\n"
          "domain (hydraulic, mechanic, rotational solid; signal dashed). Positions come\n"
          "from the x/y attributes of the netlist when every item has them, else from\n"
          "an automatic layered layout. The format follows the output file name.\n"
          "\n"
          "Options:\n"
          "  -o FILE          output image, .png or .svg (required)\n"
          "  --size WxH       fit the diagram into this many pixels (default: the\n"
          "                   diagram's own size)\n"
          "  --system PATH    draw the inside of subsystem PATH ('load', 'load.inner')\n"
          "  --auto-layout    ignore the x/y hints\n"
          "  -h, --help       show this help\n"
          "\n",
          f);
    hl_cli_exit_codes_help(f);
}

int hl_cmd_render(int argc, char **argv)
{
    static const char *const cmd = "render";
    const char *model = NULL, *out = NULL, *val = NULL;
    hl_render_opts o;
    memset(&o, 0, sizeof o);
    int opts_done = 0;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (opts_done || arg[0] != '-' || arg[1] == '\0') {
            if (model)
                return hl_cli_usage_error(cmd, "unexpected argument '%s'", arg);
            model = arg;
            continue;
        }
        int r;
        if (strcmp(arg, "--") == 0) {
            opts_done = 1;
        } else if (hl_cli_is_help(arg)) {
            hl_cmd_render_help(stdout);
            return HL_EXIT_OK;
        } else if (strcmp(arg, "--auto-layout") == 0) {
            o.auto_layout = 1;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "-o", &val)) != 0) {
            if (r < 0)
                return hl_cli_usage_error(cmd, "-o needs a file name");
            out = val;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--system", &val)) != 0) {
            if (r < 0)
                return hl_cli_usage_error(cmd, "--system needs a subsystem path");
            o.system = val;
        } else if ((r = hl_cli_opt_value(argc, argv, &i, "--size", &val)) != 0) {
            if (r < 0 || !hl_draw_parse_size(val, &o.width, &o.height))
                return hl_cli_usage_error(cmd, "--size wants WIDTHxHEIGHT in pixels, each "
                                               "100..8192");
        } else {
            return hl_cli_usage_error(cmd, "unknown option '%s'", arg);
        }
    }
    if (!model)
        return hl_cli_usage_error(cmd, "missing MODEL (a netlist file)");
    if (!out)
        return hl_cli_usage_error(cmd, "missing -o DIAGRAM.png or DIAGRAM.svg");
    if (!hl_draw_format_of(out))
        return hl_cli_usage_error(cmd, "-o '%s': the output must end in .png or .svg", out);

    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite render: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    hl_registry *reg = NULL;
    hl_model *m = NULL;
    hl_status s = hl_cli_registry(&reg, d);
    if (s == HL_OK)
        s = hl_cli_load_model_plugins(reg, model, d, &m);
    if (s == HL_OK)
        s = hl_render_write(m, &o, out, d);
    hl_cli_print_diag(d, stderr);
    int code = hl_status_exit_code(s);
    hl_model_destroy(m);
    hl_registry_destroy(reg);
    hl_diag_destroy(d);
    return code;
}
