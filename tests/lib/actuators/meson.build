# tests/lib/actuators: the cylinders, lines, multi-port sources and the bulk modulus over
# pressure (components/hydraulic/actuators/). One meson test per test function.
actuators_tests = [
  'types', 'cyl_velocity', 'cyl_force', 'cyl_end_stops', 'cyl_leakage', 'leak_units',
  'single', 'cyl_q', 'line_delay', 'hose', 'hose_turbulent', 'multi_sources', 'bulk_table', 'bulk_fill',
]
test_actuators_exe = executable('test_actuators', 'test_actuators.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : actuators_tests
  test('actuators/' + t, test_actuators_exe, args : [t], suite : 'lib-actuators', timeout : 30)
endforeach

# hydraulic.piston_mload (components/hydraulic/actuators/piston_mload.c)
piston_mload_tests = [
  'piston_mload_types', 'piston_mload_velocity', 'piston_mload_friction',
  'piston_mload_end_stops',
]
test_piston_mload_exe = executable('test_piston_mload', 'test_piston_mload.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : piston_mload_tests
  test('actuators/' + t, test_piston_mload_exe, args : [t], suite : 'lib-actuators', timeout : 30)
endforeach
