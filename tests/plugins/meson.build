# tests/plugins — the plug-in loader, --plugin and <plugin>, the example plug-in built the
# way a user would, and the kernel API the hoplite program exports (docs/plugins.md).

# Bad plug-ins (bad/*.c), each refused by the loader for its own reason; bad/not_a_library.so
# is a text file.
plugin_test_mods = []
foreach b : ['no_entry', 'wrong_abi', 'duplicate', 'table', 'undefined', 'crash']
  src = b == 'table' ? 'bad/bad_table.c' : 'bad/' + b + '.c'
  plugin_test_mods += shared_module('bad_' + b, src,
    dependencies : [hoplite_dep],
    gnu_symbol_visibility : 'hidden')
endforeach
plugin_env = environment()
plugin_env.set('HOPLITE_EXE', hoplite_exe.full_path())
plugin_env.set('HOPLITE_PUMP_LOGIC', pump_logic_plugin.full_path())
plugin_env.set('HOPLITE_PLUGIN_DIR', meson.current_build_dir())
plugin_env.set('HOPLITE_NOT_A_LIBRARY', meson.current_source_dir() / 'bad' / 'not_a_library.so')
plugin_env.set('HOPLITE_SOURCE_ROOT', meson.project_source_root())
plugin_env.set('HOPLITE_BUILD_ROOT', meson.project_build_root())
plugin_env.set('PYTHONDONTWRITEBYTECODE', '1')
# a program built against a sanitized libhoplite needs the sanitizer too (user_build)
plugin_env.set('HOPLITE_SANITIZE', get_option('b_sanitize'))
plugin_deps = [hoplite_exe, pump_logic_plugin] + plugin_test_mods

# The loader through the C API, linking libhoplite as the hoplite program and plug-ins do.
test_plugins = executable('test_plugins', 'test_plugins.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_dep])
foreach t : ['good', 'same_file', 'missing_file', 'not_a_library', 'directory', 'no_entry',
             'wrong_abi', 'duplicate', 'duplicate_between_plugins', 'bad_table',
             'undefined_symbol', 'where']
  test('plugins/loader_' + t, test_plugins, args : [t], env : plugin_env,
    depends : plugin_deps, suite : 'plugins')
endforeach

# The hoplite program: --plugin and <plugin>, good and bad, and the pump logic's behaviour.
py = python3
cli_plugin_cases = ['bad_cli', 'bad_netlist', 'components', 'netlist_order', 'subsystem',
                    'every_command', 'usage', 'logic_replay', 'trust', 'trust_check',
                    'crash']
foreach t : cli_plugin_cases
  test('plugins/cli_' + t, py, args : [files('test_cli_plugins.py'), t], env : plugin_env,
    depends : plugin_deps, suite : 'plugins', timeout : 60)
endforeach

# The example the issue asks for: install, build the plug-in with its own Makefile and
# meson.build against the installed headers (pkg-config), run demo.xml, check the switching.
test('plugins/user_build', py, args : [files('test_user_build.py')], env : plugin_env,
  depends : plugin_deps, suite : 'plugins', timeout : 180, is_parallel : false)

# Every function of the public headers is exported by the hoplite program (nm -D).
test('plugins/exports', py, args : [files('test_exports.py')], env : plugin_env,
  depends : plugin_deps, suite : 'plugins')
