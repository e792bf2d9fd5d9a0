# tests/lib/directional: the directional valves (components/hydraulic/directional), one
# meson test per test function of test_directional.c.
directional_tests = [
  'types', 'flow_vs_xv', 'leakage_flow', 'leakage_chamber', 'spool_step', 'rate_limiter',
  'flow_force', 'ls_port', 'cavitation', 'hopsan_43_case', 'valve_22', 'valve_32', 'valve_42',
]
test_directional_exe = executable('test_directional', 'test_directional.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : directional_tests
  test('directional/' + t, test_directional_exe, args : [t], suite : 'lib-directional',
    timeout : 30)
endforeach
