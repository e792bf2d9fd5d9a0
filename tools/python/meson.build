# The Python package (docs/python.md): the extension module hoplite._hoplite over
# libhoplite (hoplite/_hoplite.c) and the pure-Python layer (hoplite/*.py). Built for
# Debian's interpreter (/usr/bin/python3, which has python3-numpy): another python3 on PATH
# may lack numpy. From the build tree, PYTHONPATH=<build>/tools/python:<source>/tools/python
# imports it (the package spans both folders, pkgutil.extend_path); `meson install` puts
# both into that interpreter's site-packages.
pymod = import('python')
py = pymod.find_installation('/usr/bin/python3', modules : ['numpy'])
numpy_inc = run_command(py, '-c', 'import numpy; print(numpy.get_include())',
  check : true).stdout().strip()
# Python's and numpy's headers are not written for -Wconversion -Wpedantic: system headers.
py_dep = py.dependency().as_system('system')
numpy_dep = declare_dependency(include_directories : include_directories(numpy_inc,
  is_system : true))
python_pkg_dir = meson.current_source_dir()
subdir('hoplite')
