# hoplite._hoplite, built here so that it lands in <build>/tools/python/hoplite/ (the
# package folder of the build tree). Installed next to the .py files, it finds libhoplite
# through a $ORIGIN-relative rpath, so a staged install (meson install --destdir) works.

# Where the interpreter looks for packages under the prefix: Debian's python3 searches
# <prefix>/lib/python3.X/dist-packages for /usr/local (sysconfig's platlib), which meson
# 1.0's default (lib/python3/dist-packages: right for the prefix /usr only) is not.
py_site = run_command(py, '-c', '\n'.join([
  'import os, sys, sysconfig',
  'p, pre = sysconfig.get_paths()["platlib"], sys.argv[1]',
  'ok = pre != "/usr" and os.path.commonpath([p, pre]) == pre',
  'print(os.path.relpath(p, pre) if ok else "")']),
  get_option('prefix'), check : true).stdout().strip()
py_install_dir = get_option('prefix') / (py_site != '' ? py_site : py.get_install_dir()) / 'hoplite'
libdir_abs = get_option('prefix') / get_option('libdir')
py_rpath = run_command(py, '-c',
  'import os, sys; print(os.path.relpath(sys.argv[1], sys.argv[2]))',
  libdir_abs, py_install_dir, check : true).stdout().strip()
hoplite_ext = py.extension_module('_hoplite', '_hoplite.c',
  dependencies : [hoplite_dep, py_dep, numpy_dep],
  install : true, install_dir : py_install_dir,
  install_rpath : '$ORIGIN/' + py_rpath)
install_data(files('__init__.py', 'errors.py'), install_dir : py_install_dir)
