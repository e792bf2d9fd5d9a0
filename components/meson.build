# One source file per component type, grouped by domain. Each domain folder lists its
# files in its own meson.build and its types in <domain>_lib.c (a NULL-terminated table).
components_inc = include_directories('include')
components_src = files('library.c')
subdir('hydraulic')
subdir('mechanic')
subdir('signal')
components_lib = static_library('hoplite_components', components_src,
  include_directories : include_directories('include'),
  dependencies : [core_dep])
# include/hoplite/library.h is public; the domain folders' headers are for the tests.
components_dep = declare_dependency(link_with : components_lib,
  include_directories : include_directories('include', '.'), dependencies : [core_dep])
install_subdir('include/hoplite', install_dir : get_option('includedir'))
