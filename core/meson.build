core_inc = include_directories('include')
core_src = files(
  'src/status.c',
  'src/memory.c',
  'src/map.c',
  'src/node.c',
  'src/registry.c',
  'src/units.c',
  'src/expr.c',
  'src/def.c',
  'src/compile.c',
  'src/run.c',
  'src/results.c',
  'src/threads.c',
  'src/comp_api.c',
  'src/version.c',
)
core_lib = static_library('hoplite_core', core_src,
  include_directories : core_inc,
  dependencies : [m_dep, thread_dep, udunits_dep])
core_dep = declare_dependency(link_with : core_lib, include_directories : core_inc,
  dependencies : [m_dep, thread_dep, udunits_dep])
