# tests/components: one program per component family, each test function registered as
# its own meson test (the program runs the test named by argv[1]).
hydraulic_tests = [
  'types', 'laminar_dp', 'turbulent_dp', 'laminar_series', 'turbulent_series',
  'volume_fill', 'multiport_fill', 'multiport_conserve', 'sign_orifice', 'sign_flow_source',
  'start_values', 'sensors', 'sensor_input', 'sensor_unconnected', 'cavitation',
]
mechanic_tests = [
  'types', 'oscillator', 'two_masses', 'mass_newton', 'spring_static', 'spring_preload', 'mass_accel', 'sign_force',
  'mass_limit', 'mass_rebound', 'sensors', 'start_velocity',
]

test_hydraulic_exe = executable('test_hydraulic', 'test_hydraulic.c',
  include_directories : testkit_inc, dependencies : [components_dep, m_dep])
foreach t : hydraulic_tests
  test('hydraulic/' + t, test_hydraulic_exe, args : [t], suite : 'components', timeout : 30)
endforeach

test_mechanic_exe = executable('test_mechanic', 'test_mechanic.c',
  include_directories : testkit_inc, dependencies : [components_dep, m_dep])
foreach t : mechanic_tests
  test('mechanic/' + t, test_mechanic_exe, args : [t], suite : 'components', timeout : 30)
endforeach
