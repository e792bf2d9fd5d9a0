# tests/lib/valves: the pressure and check valves; each test function is its own meson
# test (the program runs the test named by argv[1]).
valves_tests = [
  'types', 'check_forward', 'check_reverse', 'pilot_check', 'shuttle', 'relief_line',
  'relief_crack', 'relief_hopsan', 'compensator_flow', 'compensator_low',
  'overcentre_pilot', 'cb_closed', 'cb_pilot', 'cb_flow_force',
]
test_valves_exe = executable('test_valves', 'test_valves.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : valves_tests
  test('valves/' + t, test_valves_exe, args : [t], suite : 'lib-valves', timeout : 30)
endforeach
