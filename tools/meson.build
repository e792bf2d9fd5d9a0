# tools — the `hoplite` command line program (ARCHITECTURE §4, docs/cli.md).
# One file per subcommand; the result writers and atomic output files are a small library
# of their own so that tests/cli can test them directly.
hoplite_results_lib = static_library('hoplite_results',
  files('results_common.c', 'results_json.c', 'results_csv.c', 'csv_scan.c'),
  dependencies : [core_dep, cjson_dep])
hoplite_results_dep = declare_dependency(link_with : hoplite_results_lib,
  include_directories : include_directories('.'), dependencies : [core_dep, cjson_dep])

# hoplite batch: reading plans, run records and summary.json (tools/batch_*.c), apart so
# that tests/batch can test them directly.
hoplite_batch_lib = static_library('hoplite_batch',
  files('batch_plan.c', 'batch_store.c'),
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep])
hoplite_batch_dep = declare_dependency(link_with : hoplite_batch_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep])

# Drawing (OSMesa raster + PNG, SVG), plots, block diagrams and reading results back
# (tools/draw/, plot.c, render.c, results_read.c): a library of their own so that tests
# and other commands can draw from arrays.
osmesa_dep = dependency('osmesa')
png_dep = dependency('libpng')
freetype_dep = dependency('freetype2')
hoplite_plot_lib = static_library('hoplite_plot',
  files('draw/draw.c', 'draw/draw_gl.c', 'draw/draw_svg.c', 'plot.c', 'render.c',
        'results_read.c'),
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])
hoplite_plot_dep = declare_dependency(link_with : hoplite_plot_lib,
  include_directories : include_directories('.'),
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])

# hoplite diagnose: measured-data reader, effects catalogue, fitting loop, report
# (tools/diagnose/), apart so that tests/diagnose can test the reader and catalogue.
nlopt_dep = dependency('nlopt')
hoplite_diagnose_lib = static_library('hoplite_diagnose',
  files('diagnose/measured.c', 'diagnose/effects.c', 'diagnose/engine.c', 'diagnose/loop.c',
        'diagnose/report.c', 'cli.c'),
  dependencies : [core_dep, netlist_dep, components_dep, cjson_dep, nlopt_dep, m_dep,
                  hoplite_results_dep, hoplite_plot_dep])
hoplite_diagnose_dep = declare_dependency(link_with : hoplite_diagnose_lib,
  include_directories : include_directories('.', 'diagnose'),
  dependencies : [core_dep, cjson_dep, nlopt_dep, m_dep, hoplite_results_dep,
                  hoplite_plot_dep])

hoplite_exe = executable('hoplite',
  files(
    'main.c',
    'cli.c',
    'cmd_run.c',
    'cmd_check.c',
    'cmd_components.c',
    'cmd_import.c',
    'cmd_validate.c',
    'cmd_batch.c',
    'cmd_plot.c',
    'cmd_render.c',
    'cmd_diagnose.c',
    'cmd_synth.c',
  ),
  dependencies : [netlist_dep, components_dep, cjson_dep, hoplite_results_dep,
                  hoplite_batch_dep, hoplite_plot_dep, hoplite_diagnose_dep],
  # Plug-ins resolve the kernel API from this executable (docs/plugins.md): the whole core
  # library is linked in and its symbols exported, even those no subcommand calls.
  link_whole : core_lib,
  export_dynamic : true,
  install : true)
