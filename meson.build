project('hoplite', 'c',
  version : '0.1.0',
  license : 'Apache-2.0',
  meson_version : '>= 1.0',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
add_project_arguments(cc.get_supported_arguments([
  '-Wshadow', '-Wconversion', '-Wmissing-prototypes', '-Wstrict-prototypes',
  '-Wno-sign-conversion', '-D_GNU_SOURCE']), language : 'c')
# Math functions need not set errno: nothing in hoplite reads errno after sqrt(), pow() and
# the like (failures are found by the kernel's NaN/Inf check), and without the errno path
# GCC emits sqrt() as one instruction instead of a call on every negative-argument check.
# Results are bit-identical (IEEE 754 sqrt is correctly rounded either way).
add_project_arguments(cc.get_supported_arguments(['-fno-math-errno']), language : 'c')
# libhoplite and libhoplite-draw export only what their public headers mark HL_API
# (core/include/hoplite/api.h); everything else stays inside the library, and calls within
# it bind directly: hidden symbols need no PLT or GOT, and -fno-semantic-interposition (with
# -Bsymbolic-functions at the link, tools/meson.build) does the same for public functions
# the library calls itself, so the step loop costs what it did in one executable.
add_project_arguments(cc.get_supported_arguments(['-fvisibility=hidden',
  '-fno-semantic-interposition']), language : 'c')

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
# SUNDIALS (libsundials-dev) ships CMake config files only: the kernel's continuous-state
# service (core/src/ode.c) uses CVODE with the serial vector and dense linear solver.
sundials_dep = dependency('SUNDIALS', method : 'cmake',
  modules : ['SUNDIALS::cvode', 'SUNDIALS::nvecserial'])

# Fuzz build (tests/fuzz/run.sh): every library gets libFuzzer's coverage instrumentation;
# only the fuzz targets link libFuzzer itself (tests/fuzz/meson.build).
if get_option('fuzz')
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang: CC=clang meson setup build-fuzz -Dfuzz=true ...')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

# Debian's interpreter, which has python3-numpy and friends: another python3 may come first on
# PATH (pyenv, a virtualenv) without them. Every Python script of the build and the tests runs
# through this one.
python3 = find_program('/usr/bin/python3', 'python3')

subdir('core')
subdir('components')
subdir('netlist')
subdir('tools')
subdir('examples/plugins')
subdir('examples/telehandler')
subdir('tests')
