# tests/cli — the `hoplite` program, run as a user would (test_cli.c, models/).
# Each case is its own meson test; the driver finds the executable and the test netlists
# through the environment.
test_cli = executable('test_cli', 'test_cli.c',
  include_directories : testkit_inc,
  dependencies : [components_dep, cjson_dep])

cli_env = environment()
cli_env.set('HOPLITE_EXE', hoplite_exe.full_path())
cli_env.set('HOPLITE_CLI_MODELS', meson.current_source_dir() / 'models')

cli_tests = [
  'help_main',
  'help_run',
  'help_check',
  'help_components',
  'usage_unknown_command',
  'usage_unknown_option',
  'usage_missing_argument',
  'usage_bad_number',
  'usage_set_malformed',
  'usage_output_conflicts',
  'components_list',
  'components_describe',
  'components_unknown',
  'components_json',
  'run_json',
  'run_csv',
  'run_stdout_json',
  'run_summary',
  'run_set',
  'run_stop_samples',
  'run_log',
  'run_log_unknown',
  'run_deterministic',
  'run_threads',
  'atomic_untouched_on_load_failure',
  'output_unwritable',
  'run_nan_midway',
  'check_ok',
  'bad_unknown_type',
  'bad_unknown_port',
  'bad_unconnected',
  'bad_c_to_c',
  'bad_q_to_q',
  'bad_duplicate',
  'bad_unit',
  'bad_undefined_param',
  'bad_param_cycle',
  'bad_missing_subsystem',
  'bad_malformed_xml',
  'bad_missing_model',
  'bad_set',
]
foreach t : cli_tests
  test('cli_' + t, test_cli, args : [t], env : cli_env, depends : hoplite_exe, suite : 'cli',
    timeout : 60)
endforeach

# The result helpers on their own (tools/results.h).
test_results = executable('test_results', 'test_results.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_results_dep])
foreach t : ['json_number_roundtrip', 'json_number_nonfinite', 'stats', 'out_commit',
             'out_abort_keeps_old', 'out_unwritable']
  test('cli_results_' + t, test_results, args : [t], suite : 'cli')
endforeach

# Only the commands that draw load the drawing library (libhoplite-draw, OSMesa, LLVM).
foreach t : ['no_osmesa', 'missing']
  test('cli_lazy_draw_' + t, python3,
    args : [files('lazy_draw.py'), hoplite_exe.full_path(), meson.project_source_root(), t],
    depends : [hoplite_exe, hoplite_draw_lib, hoplite_studio_lib], suite : 'cli', timeout : 120)
endforeach

# Bad input through the library: the same diagnostics as through the program, returned to
# the caller, never printed (test_api_diag.c).
test_api_diag = executable('test_api_diag', 'test_api_diag.c',
  include_directories : testkit_inc, dependencies : [hoplite_dep],
  c_args : ['-DCLI_MODELS="@0@"'.format(meson.current_source_dir() / 'models'),
            '-DNETLIST_MODELS="@0@"'.format(meson.project_source_root() / 'tests/netlist/models')])
test('cli_api_same_diagnostics', test_api_diag, args : ['same_diagnostics'], env : cli_env,
  depends : hoplite_exe, suite : 'cli', timeout : 120)

# Issue 24, the first hour with hoplite: one case per item, on the crane tutorial circuit
# (examples/crane) and small models here (first_hour.py).
foreach t : ['step_check', 'watch', 'strict', 'tank_three', 'tank_many', 'progress_pty', 'check_step', 'readme_main', 'gravity', 'help_limits',
             'time_units', 'run_says_written', 'completion', 'man_page', 'installed',
             'ports_inputs', 'gauge_unit', 'unit_defined', 'multiport_names', 'crane_lift',
             'readme_tour_out', 'tutorial', 'display_units', 'netlist_display_units', 'signal_units', 'plugin_search', 'long_run']
  test('cli_first_hour_' + t, python3,
    args : [files('first_hour.py'), hoplite_exe.full_path(), meson.project_source_root(), t],
    env : {'HOPLITE_BUILD_DIR' : meson.project_build_root()},
    depends : [hoplite_exe, hoplite_completion, hoplite_man, pump_logic_plugin],
    suite : 'cli', timeout : 120)
endforeach
