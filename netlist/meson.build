# netlist: the XML netlist reader and writer (libxml2), the Hopsan .hmf importer.
# docs/netlist.md describes the format. Public headers in include/hoplite/; paths.h is
# internal to netlist/ and its tests.
netlist_inc = include_directories('include')
netlist_src = files('paths.c', 'plugin_path.c', 'expand.c', 'xml_safe.c', 'reader.c', 'writer.c', 'update.c',
  'hmf.c', 'hmf_map.c', 'hvc.c', 'json.c')
netlist_lib = static_library('hoplite_netlist', netlist_src,
  include_directories : netlist_inc, dependencies : [core_dep, xml_dep, cjson_dep])
netlist_dep = declare_dependency(link_with : netlist_lib,
  include_directories : [netlist_inc, include_directories('.')],
  dependencies : [core_dep, xml_dep, cjson_dep])
install_subdir('include/hoplite', install_dir : get_option('includedir'))
