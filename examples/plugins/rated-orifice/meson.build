# Build the rated-orifice plug-in against an installed hoplite (pkg-config hoplite):
#     meson setup build && ninja -C build        (PKG_CONFIG_PATH=... for another prefix)
#     hoplite run demo.xml --plugin build/librated_orifice.so
# A plug-in links libhoplite (pkg-config gives -lhoplite), where the kernel functions its
# components call are; only the entry point is visible.
project('rated-orifice', 'c',
  version : '0.1.0',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=debugoptimized'])

hoplite_dep = dependency('hoplite')

shared_module('rated_orifice', 'rated_orifice.c',
  dependencies : hoplite_dep,
  gnu_symbol_visibility : 'hidden')
