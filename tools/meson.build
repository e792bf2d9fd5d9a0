# tools — the libraries around the simulation (ARCHITECTURE §1), each in its own folder with
# its public headers under include/hoplite/, and the `hoplite` command line (tools/cli/).
tools_results_inc = include_directories('results/include')
tools_batch_inc = include_directories('batch/include')
tools_plot_inc = include_directories('plot/include')
tools_diagnose_inc = include_directories('diagnose/include')
tools_cli_inc = include_directories('cli')

# Results writers and readers (JSON, CSV) and atomic output files.
hoplite_results_lib = static_library('hoplite_results',
  files('results/results_common.c', 'results/results_json.c', 'results/results_csv.c',
        'results/results_read.c'),
  include_directories : tools_results_inc,
  dependencies : [core_dep, cjson_dep])
hoplite_results_dep = declare_dependency(link_with : hoplite_results_lib,
  include_directories : tools_results_inc, dependencies : [core_dep, cjson_dep])

# hoplite batch: reading plans, run records and summary.json.
hoplite_batch_lib = static_library('hoplite_batch',
  files('batch/batch_plan.c', 'batch/batch_store.c'),
  include_directories : tools_batch_inc,
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep])
hoplite_batch_dep = declare_dependency(link_with : hoplite_batch_lib,
  include_directories : tools_batch_inc,
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep])

# Drawing (OSMesa raster + PNG, SVG), plots and block diagrams.
osmesa_dep = dependency('osmesa')
png_dep = dependency('libpng')
freetype_dep = dependency('freetype2')
hoplite_plot_lib = static_library('hoplite_plot',
  files('plot/draw.c', 'plot/draw_gl.c', 'plot/draw_svg.c', 'plot/plot.c', 'plot/render.c'),
  include_directories : tools_plot_inc,
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])
hoplite_plot_dep = declare_dependency(link_with : hoplite_plot_lib,
  include_directories : tools_plot_inc,
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])

# hoplite diagnose: measured-data reader, effects catalogue, fitting loop, report.
nlopt_dep = dependency('nlopt')
hoplite_diagnose_lib = static_library('hoplite_diagnose',
  files('diagnose/measured.c', 'diagnose/effects.c', 'diagnose/engine.c', 'diagnose/loop.c',
        'diagnose/report.c', 'cli/cli.c'),
  include_directories : [tools_diagnose_inc, tools_cli_inc],
  dependencies : [core_dep, netlist_dep, components_dep, cjson_dep, nlopt_dep, m_dep,
                  hoplite_results_dep])
hoplite_diagnose_dep = declare_dependency(link_with : hoplite_diagnose_lib,
  include_directories : [tools_diagnose_inc, tools_cli_inc],
  dependencies : [core_dep, cjson_dep, nlopt_dep, m_dep, hoplite_results_dep])

hoplite_exe = executable('hoplite',
  files(
    'cli/main.c',
    'cli/cli.c',
    'cli/cmd_run.c',
    'cli/cmd_check.c',
    'cli/cmd_components.c',
    'cli/cmd_import.c',
    'cli/cmd_validate.c',
    'cli/cmd_batch.c',
    'cli/cmd_plot.c',
    'cli/cmd_render.c',
    'cli/cmd_diagnose.c',
    'cli/cmd_synth.c',
  ),
  include_directories : tools_cli_inc,
  dependencies : [netlist_dep, components_dep, cjson_dep, hoplite_results_dep,
                  hoplite_batch_dep, hoplite_plot_dep, hoplite_diagnose_dep],
  link_whole : core_lib,
  export_dynamic : true,
  install : true)
