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

# Every figure of the paper the example computes (issue 23), by group, each a test reading
# hoplite's results: check.py runs the scenarios of examples/telehandler/model.xml with the
# hoplite program (and evaluates linkage.py's geometry) and checks inputs and fits as
# regression checks, predictions against the paper with their tolerances.
tele_dir = meson.project_source_root() / 'examples' / 'telehandler'
foreach g : ['boom', 'kinematics', 'loads', 'forks', 'sharing']
  test('telehandler/figures_' + g, python3,
    args : [tele_dir / 'check.py', hoplite_exe.full_path(), g],
    depends : hoplite_exe, suite : 'telehandler', timeout : 120)
endforeach
# README.md's generated tables equal the scripts' output today (CPU times only as numbers)
test('example/telehandler_readme', python3,
  args : [meson.project_source_root() / 'tests' / 'examples' / 'readme_figures.py',
          tele_dir / 'README.md', 'HOPLITE=' + hoplite_exe.full_path(),
          'COSIM=' + telehandler_cosim.full_path()],
  depends : [hoplite_exe, telehandler_cosim], suite : 'telehandler', timeout : 300)
# Coupled versus co-simulation (the paper's table 3): CPU times and deviations; a benchmark
# (meson benchmark), not a test: `meson test -C BUILD --benchmark telehandler/table -v`.
benchmark('telehandler/table', python3,
  args : [tele_dir / 'table.py', hoplite_exe.full_path(), telehandler_cosim.full_path(),
          '--cpu-limit', '2'],
  depends : [hoplite_exe, telehandler_cosim], timeout : 300)
# The co-simulation program itself: a short run at each interval (its figures are table.py's).
foreach h : ['1e-3', '2e-3']
  test('telehandler/cosim_' + h, telehandler_cosim,
    args : [tele_dir / 'model.xml', '--interval', h, '--stop', '2'],
    suite : 'telehandler', timeout : 60)
endforeach
