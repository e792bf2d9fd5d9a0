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

# Results writers and readers (JSON, CSV, MAT-files: version 5 written by results_mat5.c,
# version 7.3 written and every version read through matio). The powers of five of the
# shortest number formatting are computed at build time (results/gen_pow5.py).
# matio is loaded with dlopen when a MAT-file is first read or a 7.3 one written
# (results_mat.c): only its headers at build time, its SONAME read from the library found
# here.
matio_full = dependency('matio')
matio_dep = matio_full.partial_dependency(compile_args : true, includes : true)
matio_soname = 'libmatio.so.11'
matio_libdir = matio_full.get_variable(pkgconfig : 'libdir', default_value : '')
objdump = find_program('objdump', required : false)
if objdump.found() and matio_libdir != ''
  r = run_command(objdump, '-p', matio_libdir / 'libmatio.so', check : false)
  foreach l : r.stdout().split('\n')
    if l.contains('SONAME')
      matio_soname = l.split()[-1]
    endif
  endforeach
endif
pow5_h = custom_target('pow5.h', output : 'pow5.h',
  input : files('results/gen_pow5.py'),
  command : [python3, '@INPUT@', '@OUTPUT@'])
hoplite_results_lib = static_library('hoplite_results',
  files('results/results_stats.c', 'results/results_num.c', 'results/results_json.c',
        'results/results_csv.c', 'results/results_mat.c', 'results/results_mat5.c',
        'results/results_write.c', 'results/results_stream.c',
        'results/results_read.c'),
  pow5_h,
  include_directories : tools_results_inc,
  c_args : ['-DHL_MATIO_SONAME="@0@"'.format(matio_soname)],
  dependencies : [core_dep, cjson_dep, matio_dep, thread_dep, dl_dep])
hoplite_results_dep = declare_dependency(link_with : hoplite_results_lib,
  include_directories : tools_results_inc, dependencies : [core_dep, cjson_dep])

# Batch plans, the run store and the engine.
hoplite_batch_lib = static_library('hoplite_batch',
  files('batch/batch_plan.c', 'batch/batch_store.c', 'batch/batch_run.c',
        'batch/batch_sens.c'),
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

# libhoplite.so: the kernel, the components, the netlist and Hopsan readers and every
# library above but drawing, one shared library with a versioned SONAME (libhoplite.so.0)
# built from the static archives above (which the tests of internals and the fuzz targets
# link directly). Only HL_API symbols are exported (-fvisibility=hidden, meson.build);
# -Bsymbolic-functions binds the library's calls of its own public functions inside it.
symbolic = cc.get_supported_link_arguments(['-Wl,-Bsymbolic-functions'])
hoplite_public_inc = [core_inc, components_inc, netlist_inc, tools_job_inc, tools_results_inc,
                      tools_batch_inc, tools_diagnose_inc]
hoplite_lib = shared_library('hoplite',
  link_whole : [core_lib, components_lib, netlist_lib, hoplite_job_lib, hoplite_results_lib,
                hoplite_batch_lib, hoplite_diagnose_lib],
  dependencies : [m_dep, thread_dep, dl_dep, xml_dep, cjson_dep, udunits_dep, sundials_dep,
                  nlopt_dep],
  link_args : symbolic,
  version : meson.project_version(), soversion : '0',
  install : true)
hoplite_dep = declare_dependency(link_with : hoplite_lib,
  include_directories : hoplite_public_inc)
foreach d : ['job', 'results', 'batch', 'diagnose', 'plot']
  install_subdir(d / 'include' / 'hoplite', install_dir : get_option('includedir'))
endforeach
pkg = import('pkgconfig')
pkg.generate(hoplite_lib,
  name : 'hoplite',
  description : 'hoplite TLM simulator: the library (kernel, components, netlists, job, '
                + 'results, batch, diagnose) for embedders and component plug-ins',
  version : meson.project_version())

# libhoplite-draw.so: drawing (OSMesa raster + PNG, SVG, FreeType), plots and block
# diagrams, a library of its own so that what only simulates never maps OSMesa and LLVM.
# The hoplite program loads it with dlopen for plot, render and diagnose's figures
# (cli/draw_load.c); embedders may link it (pkg-config hoplite-draw).
osmesa_dep = dependency('osmesa')
png_dep = dependency('libpng')
freetype_dep = dependency('freetype2')
hoplite_draw_lib = shared_library('hoplite-draw',
  files('plot/draw.c', 'plot/draw_gl.c', 'plot/draw_svg.c', 'plot/plot.c', 'plot/render.c',
        'plot/draw_api.c', 'plot/plot_results.c'),
  include_directories : tools_plot_inc,
  dependencies : [hoplite_dep, osmesa_dep, png_dep, freetype_dep, m_dep, cjson_dep],
  link_args : symbolic,
  version : meson.project_version(), soversion : '0',
  install : true)
hoplite_draw_dep = declare_dependency(link_with : hoplite_draw_lib,
  include_directories : tools_plot_inc, dependencies : [hoplite_dep])
pkg.generate(hoplite_draw_lib,
  name : 'hoplite-draw',
  description : 'hoplite TLM simulator: drawing (plots, block diagrams; OSMesa, FreeType)',
  requires : ['hoplite'],
  version : meson.project_version())

# The hoplite program (tools/cli/): it links libhoplite only (never OSMesa); its build path
# build/tools/hoplite is what the tests, scripts and docs run. Installed, it finds the
# libraries in ../<libdir> from its own folder (a staged or relocated install works).
# hoplite studio (tools/studio/): the server on libmicrohttpd, and the page's files built
# into the program by embed_assets.py, so that an installed hoplite serves them as they
# are in the source tree and the page fetches nothing else.
microhttpd_dep = dependency('libmicrohttpd')
studio_web = files('studio/web/index.html', 'studio/web/app.js', 'studio/web/app.css',
                      'studio/web/favicon.svg')
studio_assets = custom_target('studio_assets',
  input : studio_web,
  output : 'studio_assets.c',
  command : [python3, files('studio/embed_assets.py'), '@OUTPUT@', '@INPUT@'])

# libhoplite-studio.so: the studio's server (libmicrohttpd, which links GnuTLS and ten more
# libraries) and its page, loaded with dlopen by `hoplite studio` only (studio/studio.h).
hoplite_studio_lib = shared_library('hoplite-studio',
  files('studio/studio.c'), studio_assets,
  include_directories : [tools_plot_inc, include_directories('studio')],
  dependencies : [hoplite_dep, cjson_dep, microhttpd_dep, thread_dep],
  link_args : symbolic,
  version : meson.project_version(), soversion : '0',
  install : true)

hoplite_exe = executable('hoplite',
  files(
    'cli/main.c',
    'cli/cli.c',
    'cli/docgen.c',
    'cli/draw_load.c',
    'cli/guard.c',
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
    'cli/cmd_studio.c',
  ),
  include_directories : [tools_plot_inc, # hoplite/draw_api.h: declarations only
                         include_directories('studio')],
  dependencies : [hoplite_dep, cjson_dep, dl_dep, thread_dep],
  install_rpath : '$ORIGIN/../' + get_option('libdir'),
  install : true)
subdir('cli')
subdir('python')

# hoplite-mpi (tools/mpi/): a batch plan over the ranks of an MPI job. Built only when an
# MPI (Debian: openmpi-bin, libopenmpi-dev) is found; the hoplite program never links it.
mpi_dep = dependency('mpi', language : 'c', required : false)
if mpi_dep.found()
  hoplite_mpi_exe = executable('hoplite-mpi', files('mpi/hoplite_mpi.c'),
    dependencies : [hoplite_dep, mpi_dep, m_dep],
    install_rpath : '$ORIGIN/../' + get_option('libdir'),
    install : true)
endif
