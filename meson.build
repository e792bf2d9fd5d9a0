project('hoplite', 'c',
  version : '0.1.0',
  license : 'Apache-2.0',
  meson_version : '>= 1.0',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
add_project_arguments(cc.get_supported_arguments([
  '-Wshadow', '-Wconversion', '-Wmissing-prototypes', '-Wstrict-prototypes',
  '-Wno-sign-conversion', '-D_GNU_SOURCE']), language : 'c')

m_dep = cc.find_library('m', required : true)
thread_dep = dependency('threads')
dl_dep = cc.find_library('dl', required : false)
xml_dep = dependency('libxml-2.0')
cjson_dep = dependency('libcjson')
udunits_dep = dependency('udunits', required : false)
if not udunits_dep.found()
  # Debian's libudunits2-dev ships no pkg-config file on every release; fall back to the
  # library and header directly.
  udunits_dep = declare_dependency(dependencies : cc.find_library('udunits2', required : true))
endif

subdir('core')
subdir('components')
subdir('netlist')
subdir('tools')
subdir('tests')
