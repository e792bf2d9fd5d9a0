# The example plug-ins, built by the project's own build too so that tests and other
# examples can load them from the build folder: <build>/examples/plugins/libpump_logic.so.
# Each plug-in folder also has its own meson.build and Makefile for building it outside
# the tree against the installed headers (pkg-config hoplite), the way a user would.
# A plug-in links libhoplite (the kernel functions its components call come from there);
# everything but the entry point is hidden.
pump_logic_plugin = shared_module('pump_logic', files('pump-logic/pump_logic.c'),
  dependencies : [hoplite_dep],
  gnu_symbol_visibility : 'hidden')
# The Q-component example: a restriction on the TLM laws of <hoplite/tlm.h>.
rated_orifice_plugin = shared_module('rated_orifice', files('rated-orifice/rated_orifice.c'),
  dependencies : [hoplite_dep],
  gnu_symbol_visibility : 'hidden')
