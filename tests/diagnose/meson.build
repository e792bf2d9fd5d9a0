# tests/diagnose — `hoplite diagnose` and `hoplite synth` (issue 9): the measured-data
# reader and the effects catalogue in C (test_measured.c), the command run as a user would
# (test_diagnose.py, models/). The larger accuracy / false-alarm matrix runs with the meson
# option long_tests.
test_measured = executable('test_measured', 'test_measured.c',
  include_directories : testkit_inc,
  c_args : ['-DDIAG_MODELS="' + meson.current_source_dir() / 'models' + '"',
            '-DDIAG_DOCS="' + meson.project_source_root() / 'docs' + '"'],
  dependencies : [hoplite_diagnose_dep, netlist_dep, components_dep])
foreach t : ['parse_rates_gaps_units', 'bad_rows', 'map', 'bind', 'channel_at_gap',
             'catalogue']
  test('diagnose_' + t, test_measured, args : [t], suite : 'diagnose')
endforeach

diag_env = environment()
diag_env.set('HOPLITE_EXE', hoplite_exe.full_path())
diag_env.set('DIAG_MODELS', meson.current_source_dir() / 'models')
diag_env.set('HOPSAN_VALIDATION',
             meson.project_source_root() / '..' / 'shared' / 'hopsan-validation')
diag_py = python3
diag_cases = ['matrix_leakage', 'matrix_friction', 'matrix_valve_bulk',
              'matrix_accumulator_pump', 'negative_control', 'unexplained_residual', 'report',
              'deterministic', 'synth_rates_gaps_map', 'bad_input', 'synth_model_logs',
              'hopsan_names', 'servo_hunting', 'servo_friction', 'servo_overlap',
              # every effect hidden by other means than the catalogue's code (issue 22)
              'hidden_valves', 'hidden_cylinder', 'hidden_mass', 'hidden_supply',
              'hidden_cbv',
              # issue 22's pump leakage in Hopsan's Load Sensing System, its own candidate
              'lss_pump_leakage_alone']
# Under the sanitizers a diagnosis runs ~10x slower; the matrix, negative-control and
# determinism cases repeat the code paths of the cases kept here, so the sanitizer build
# runs these (about 3 minutes instead of 10) and the normal build runs them all.
if get_option('b_sanitize') != 'none'
  diag_cases = ['matrix_accumulator_pump', 'unexplained_residual', 'report',
                'synth_rates_gaps_map', 'bad_input', 'synth_model_logs', 'hopsan_names_bad',
                'hidden_supply']
endif
foreach t : diag_cases
  test('diagnose_' + t, diag_py, args : [files('test_diagnose.py'), t], env : diag_env,
       depends : hoplite_exe, suite : 'diagnose', timeout : 300)
endforeach
# The matrix's figures (named right >= 90 %, false alarms <= 5 %): one seed per effect and 5
# negative-control seeds in the normal build, 5 seeds and 20 with long_tests.
if get_option('b_sanitize') == 'none'
  fig_env = environment()
  fig_env.set('HOPLITE_EXE', hoplite_exe.full_path())
  fig_env.set('DIAG_MODELS', meson.current_source_dir() / 'models')
  fig_env.set('DIAG_LONG_SEEDS', '1')
  fig_env.set('DIAG_NEG_SEEDS', '5')
  test('diagnose_matrix_figures', diag_py, args : [files('test_diagnose.py'), 'matrix_long'],
       env : fig_env, depends : hoplite_exe, suite : 'diagnose', timeout : 900)
endif
if get_option('long_tests')
  test('diagnose_matrix_long', diag_py, args : [files('test_diagnose.py'), 'matrix_long'],
       env : diag_env, depends : hoplite_exe, suite : 'diagnose_long', timeout : 3600)
endif

# The forklift example (examples/forklift-steering/diagnose/run.sh): wire-guidance data with
# the valve leakage hidden; checks the named effect, the fitted overlap (within 20 % when
# identifiable) and that the cylinder-pressure gap shrinks (fkdiag.py check). The first 3 s
# of the scenario (two corrections; README.md shows 6 s): 15-35 s. Not in the sanitizer
# build (4 minutes there, and the diagnose cases kept above cover its code paths).
if get_option('b_sanitize') == 'none'
fk_diag_env = environment()
fk_diag_env.set('PUMP_LOGIC', pump_logic_plugin.full_path())
fk_diag_env.set('STOP', '3')
test('diagnose_forklift', find_program('bash'),
     args : [meson.project_source_root() / 'examples' / 'forklift-steering' / 'diagnose' /
             'run.sh', hoplite_exe.full_path(), meson.current_build_dir() / 'forklift'],
     env : fk_diag_env, depends : [hoplite_exe, pump_logic_plugin], suite : 'diagnose',
     timeout : 600)
endif
