# tests/studio — hoplite studio (docs/studio.md): the server's security rules over plain
# HTTP (test_security.py), and the page in Debian's chromium driven by playwright-core
# (test_browser.py; skipped, exit 77, without chromium or npm).
studio_env = environment()
studio_env.set('HOPLITE_EXE', hoplite_exe.full_path())
studio_env.set('HOPLITE_SOURCE_ROOT', meson.project_source_root())
studio_env.set('HOPLITE_BUILD_ROOT', meson.project_build_root())
studio_env.set('HOPLITE_PUMP_LOGIC', pump_logic_plugin.full_path())
studio_env.set('PYTHONDONTWRITEBYTECODE', '1')
foreach t : ['token', 'origin', 'paths', 'size', 'runs', 'plugins', 'plugins_cli', 'data_files',
             'sweep_concurrent']
  test('studio/security_' + t, python3, args : [files('test_security.py'), t],
    env : studio_env, depends : [hoplite_exe, hoplite_studio_lib, pump_logic_plugin], suite : 'studio',
    timeout : 60)
endforeach
foreach t : ['build_step', 'open_models', 'qq_refused', 'wrong_unit', 'lss_open',
             'responsive', 'editing', 'plot', 'sweep', 'save_edit', 'rotate_flip', 'group']
  test('studio/browser_' + t, python3, args : [files('test_browser.py'), t],
    env : studio_env, depends : [hoplite_exe, hoplite_studio_lib, pump_logic_plugin], suite : 'studio',
    timeout : 300)
endforeach
