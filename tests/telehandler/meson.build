# tests/telehandler: the continuous-state service (core/src/ode.c), the planar mechanism
# (components/mechanic/planar_mechanism.c) and the telehandler example (examples/telehandler).
mechanism_tests = ['ode_decay', 'ode_failure', 'ode_threads', 'mech_static', 'mech_frequency',
  'mech_cosim', 'mech_end_stop', 'mech_fourbar_static', 'mech_fourbar_swing',
  'mech_loop_assembly']
test_mechanism_exe = executable('test_mechanism', 'test_mechanism.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : mechanism_tests
  test('telehandler/' + t, test_mechanism_exe, args : [t], suite : 'telehandler',
    timeout : 60)
endforeach

# The example's findings (issue 8), each a test reading hoplite's results: the check script
# runs a scenario of examples/telehandler/model.xml with the hoplite program.
python3 = find_program('python3')
tele_dir = meson.project_source_root() / 'examples' / 'telehandler'
foreach c : ['idle_lift_apl', 'lowering_apl', 'kinematics', 'forks_disturb', 'flow_sharing']
  test('telehandler/example_' + c, python3,
    args : [tele_dir / 'check.py', hoplite_exe.full_path(), c],
    depends : hoplite_exe, suite : 'telehandler', timeout : 120)
endforeach
# Coupled versus co-simulation (the paper's table 3): CPU times and deviations; a benchmark
# (meson benchmark), not a test: `meson test -C BUILD --benchmark telehandler/table -v`.
benchmark('telehandler/table', python3, args : [tele_dir / 'table.py', hoplite_exe.full_path()],
  depends : hoplite_exe, timeout : 300)
