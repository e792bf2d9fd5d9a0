# tests/import — the Hopsan importer and `hoplite import` / `hoplite validate`
# (docs/import.md). Each test function is its own meson test. models/ holds a hand-written
# Hopsan model with analytic reference data; the shared Hopsan validation cases are read
# from ../shared/hopsan-validation next to the repository.
test_import_exe = executable('test_import', 'test_import.c',
  include_directories : testkit_inc,
  dependencies : [netlist_dep, components_dep, xml_dep])

# A test plug-in whose output changes from one run to the next in a process, for
# validate's consistency rule (validate_inconsistent).
run_counter_plugin = shared_module('run_counter', files('plugin/run_counter.c'),
  include_directories : core_inc,
  gnu_symbol_visibility : 'hidden')

import_env = environment()
import_env.set('HOPLITE_EXE', hoplite_exe.full_path())
import_env.set('HOPLITE_RUN_COUNTER', run_counter_plugin.full_path())
import_env.set('HOPLITE_IMPORT_MODELS', meson.current_source_dir() / 'models')
import_env.set('HOPLITE_VALIDATION_DIR',
  meson.project_source_root() / '..' / 'shared' / 'hopsan-validation')

foreach t : ['mangle', 'import_model', 'resolve', 'netlist_runs_same', 'nested_subsystem',
             'spread_ports', 'sr_latch', 'unconnected_input', 'external_subsystem', 'external_bomb',
             'bad_unknown_type', 'bad_missing_port', 'bad_missing_component', 'bad_number',
             'bad_number_name', 'bad_unknown_sysparam', 'bad_unknown_param',
             'bad_malformed_xml', 'bad_not_hopsan', 'bad_entity', 'bad_missing_file',
             'map_table', 'settings',
             'shared_import', 'shared_netlist_same', 'shared_validate', 'shared_run',
             'validate_tank_fill', 'validate_scaled_fails', 'validate_nan', 'validate_messages_once',
             'validate_inconsistent', 'validate_bad',
             'cli_import_and_run']
  # The validation runs use exactly 2 threads; run alone, they are not starved by other
  # tests on a small machine.
  test('import_' + t, test_import_exe, args : [t], env : import_env,
    depends : [hoplite_exe, run_counter_plugin], suite : 'import', timeout : 900,
    is_parallel : not (t.startswith('validate') or t.startswith('shared')))
endforeach

# hoplite check takes a Hopsan model too (it is imported first)
test('import_check_hmf', hoplite_exe,
  args : ['check', meson.project_source_root() / '..' / 'shared' / 'hopsan-validation' /
          'position-servo' / 'model.hmf'],
  suite : 'import')

# Parameter variants of every shared case (issue 22): each model at its own parameters and
# with parameters moved by 30-50 %, checked against hand calculations (steady states,
# component laws, directions of change); Hopsan's references exist only at the shared
# parameters, so they are not used.
test('import_shared_variants', python3,
  args : [files('variants.py'), hoplite_exe.full_path(),
          meson.project_source_root() / '..' / 'shared' / 'hopsan-validation'],
  depends : hoplite_exe, suite : 'import', timeout : 300)
