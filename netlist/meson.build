# netlist: the XML netlist reader and writer (libxml2). docs/netlist.md describes the format.
netlist_src = files('paths.c', 'reader.c', 'writer.c', 'hmf.c', 'hmf_map.c')
netlist_lib = static_library('hoplite_netlist', netlist_src,
  dependencies : [core_dep, xml_dep])
netlist_dep = declare_dependency(link_with : netlist_lib,
  include_directories : include_directories('.'), dependencies : [core_dep, xml_dep])
