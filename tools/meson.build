# tools — the libraries around the simulation (ARCHITECTURE §1), each in its own folder with
# its public headers under include/hoplite/, and the `hoplite` command line (tools/cli/).
tools_job_inc = include_directories('job/include')
tools_results_inc = include_directories('results/include')
tools_batch_inc = include_directories('batch/include')
tools_plot_inc = include_directories('plot/include')
tools_diagnose_inc = include_directories('diagnose/include')

# The job layer: load a model (netlist or .hmf), overrides, logs, init, run with progress.
hoplite_job_lib = static_library('hoplite_job', files('job/job.c'),
  include_directories : tools_job_inc,
  dependencies : [core_dep, netlist_dep, components_dep])
hoplite_job_dep = declare_dependency(link_with : hoplite_job_lib,
  include_directories : tools_job_inc, dependencies : [core_dep, netlist_dep, components_dep])

# Results writers and readers (JSON, CSV).
hoplite_results_lib = static_library('hoplite_results',
  files('results/results_stats.c', 'results/results_json.c', 'results/results_csv.c',
        'results/results_read.c'),
  include_directories : tools_results_inc,
  dependencies : [core_dep, cjson_dep])
hoplite_results_dep = declare_dependency(link_with : hoplite_results_lib,
  include_directories : tools_results_inc, dependencies : [core_dep, cjson_dep])

# Batch plans, the run store and the engine.
hoplite_batch_lib = static_library('hoplite_batch',
  files('batch/batch_plan.c', 'batch/batch_store.c', 'batch/batch_run.c'),
  include_directories : tools_batch_inc,
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep, hoplite_job_dep])
hoplite_batch_dep = declare_dependency(link_with : hoplite_batch_lib,
  include_directories : tools_batch_inc,
  dependencies : [core_dep, cjson_dep, m_dep, hoplite_results_dep, hoplite_job_dep])

# hoplite diagnose and synth: measured-data reader, effects catalogue, fitting loop,
# report, test-data generator.
nlopt_dep = dependency('nlopt')
hoplite_diagnose_lib = static_library('hoplite_diagnose',
  files('diagnose/measured.c', 'diagnose/effects.c', 'diagnose/engine.c', 'diagnose/loop.c',
        'diagnose/report.c', 'diagnose/synth.c'),
  include_directories : tools_diagnose_inc,
  dependencies : [core_dep, netlist_dep, components_dep, cjson_dep, nlopt_dep, m_dep,
                  hoplite_results_dep, hoplite_job_dep])
hoplite_diagnose_dep = declare_dependency(link_with : hoplite_diagnose_lib,
  include_directories : tools_diagnose_inc,
  dependencies : [core_dep, cjson_dep, nlopt_dep, m_dep, hoplite_results_dep,
                  hoplite_job_dep])

# Drawing (OSMesa raster + PNG, SVG), plots and block diagrams.
osmesa_dep = dependency('osmesa')
png_dep = dependency('libpng')
freetype_dep = dependency('freetype2')
hoplite_plot_lib = static_library('hoplite_plot',
  files('plot/draw.c', 'plot/draw_gl.c', 'plot/draw_svg.c', 'plot/plot.c', 'plot/render.c',
        'plot/draw_api.c'),
  include_directories : tools_plot_inc,
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])
hoplite_plot_dep = declare_dependency(link_with : hoplite_plot_lib,
  include_directories : tools_plot_inc,
  dependencies : [core_dep, cjson_dep, osmesa_dep, png_dep, freetype_dep, m_dep,
                  hoplite_results_dep])

hoplite_exe = executable('hoplite',
  files(
    'cli/main.c',
    'cli/cli.c',
    'cli/draw_load.c',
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
  dependencies : [netlist_dep, components_dep, cjson_dep, hoplite_results_dep, hoplite_job_dep,
                  hoplite_batch_dep, hoplite_plot_dep, hoplite_diagnose_dep],
  link_whole : core_lib,
  export_dynamic : true,
  install : true)
