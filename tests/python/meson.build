# The Python package's tests (docs/python.md): pytest (python3-pytest) under Debian's
# interpreter, with the package from the build tree (its extension module) and the source
# tree (its .py files). One meson test per file. The sanitizer build runs them with the
# sanitizers' runtime preloaded into the interpreter (tests/python/sanitized.sh).
py_test_env = environment()
py_test_env.set('PYTHONPATH', meson.project_build_root() / 'tools' / 'python' + ':' +
                python_pkg_dir)
py_test_env.set('HOPLITE_ROOT', meson.project_source_root())
py_test_env.set('HOPLITE_BUILD_ROOT', meson.project_build_root())
py_test_env.set('HOPLITE_CLI', hoplite_exe.full_path())
py_test_env.set('HOPLITE_PLUGIN', pump_logic_plugin.full_path())
py_test_env.set('MPLBACKEND', 'Agg')
py_test_env.set('PYTHONDONTWRITEBYTECODE', '1')
py_sanitized = get_option('b_sanitize') != 'none'
py_runner = [python3]
if py_sanitized
  # an instrumented extension in an uninstrumented interpreter: ASan's runtime first
  py_test_env.set('HOPLITE_SANITIZED', '1')
  py_test_env.set('HOPLITE_ASAN_LIB', run_command(cc, '-print-file-name=libasan.so',
    check : true).stdout().strip())
  py_runner = [find_program('sanitized.sh'), python3.full_path()]
endif
foreach t : ['api', 'identical', 'threads', 'memory', 'interrupt', 'examples', 'batch_diagnose',
            'installed']
  test('python/' + t, py_runner[0],
    args : py_runner.length() > 1 ? [py_runner[1], '-m', 'pytest', '-q', '-rs', '-p',
                                     'no:cacheprovider', files('test_' + t + '.py')]
                                  : ['-m', 'pytest', '-q', '-rs', '-p', 'no:cacheprovider',
                                     files('test_' + t + '.py')],
    env : py_test_env, depends : [hoplite_ext, hoplite_exe, pump_logic_plugin],
    suite : 'python', timeout : 600, is_parallel : t not in ['threads', 'installed'])
endforeach
