core_inc = include_directories('include')
# Each module's private header is its own name in src/ (model.h, compile.h, ...); the
# public headers are include/hoplite/*.h. src/model.h says who calls whom.
core_src = files(
  'src/status.c',
  'src/memory.c',
  'src/map.c',
  'src/node.c',
  'src/registry.c',
  'src/units.c',
  'src/units_known.c',
  'src/expr.c',
  'src/def.c',
  'src/model.c',
  # the build of a model (compile.c: the driver; then one file per stage)
  'src/compile.c',
  'src/layout.c',
  'src/params.c',
  'src/nodes.c',
  'src/order.c',
  'src/logs.c',
  # stepping
  'src/step.c',
  'src/finite.c',
  'src/run.c',
  'src/physcheck.c',
  'src/threads.c',
  'src/results.c',
  'src/inputs.c',
  'src/comp_api.c',
  'src/version.c',
  'src/ode.c',
)
# Values of a running model for programs that embed it (hoplite/embed.h).
core_src += files('src/embed.c')
# The limits record and its names (hoplite/limits.h, docs/robustness.md "Limits").
core_src += files('src/limits.c')
# The plug-in loader (dlopen; docs/plugins.md).
core_src += files('src/plugin.c')
# The one CSV record scanner of every table reader (hoplite/csv.h).
core_src += files('src/csv.c')
# Whole-file reading, atomic output files (hoplite/files.h); suggestions, the clock
# (hoplite/util.h).
core_src += files('src/files.c', 'src/util.c')
# The worker pool of batch and diagnose (hoplite/workers.h).
core_src += files('src/workers.c')
core_lib = static_library('hoplite_core', core_src,
  include_directories : core_inc,
  dependencies : [m_dep, thread_dep, udunits_dep, sundials_dep, dl_dep])
core_dep = declare_dependency(link_with : core_lib, include_directories : core_inc,
  dependencies : [m_dep, thread_dep, udunits_dep, sundials_dep, dl_dep])

# The public headers, installed under include/hoplite/ with those of the other library
# folders (tools/meson.build makes libhoplite and hoplite.pc).
install_subdir('include/hoplite', install_dir : get_option('includedir'))
