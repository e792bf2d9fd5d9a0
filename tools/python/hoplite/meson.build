# hoplite._hoplite, built here so that it lands in <build>/tools/python/hoplite/ (the
# package folder of the build tree). Installed next to the .py files, it finds libhoplite
# through a $ORIGIN-relative rpath, so a staged install (meson install --destdir) works.
py_install_dir = get_option('prefix') / py.get_install_dir() / 'hoplite'
libdir_abs = get_option('prefix') / get_option('libdir')
py_rpath = run_command(py, '-c',
  'import os, sys; print(os.path.relpath(sys.argv[1], sys.argv[2]))',
  libdir_abs, py_install_dir, check : true).stdout().strip()
hoplite_ext = py.extension_module('_hoplite', '_hoplite.c',
  dependencies : [hoplite_dep, py_dep, numpy_dep],
  install : true, subdir : 'hoplite',
  install_rpath : '$ORIGIN/' + py_rpath)
py.install_sources(files('__init__.py', 'errors.py'), subdir : 'hoplite')
