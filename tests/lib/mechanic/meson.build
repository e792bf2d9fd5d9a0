# tests/lib/mechanic: the mechanic additions of the component library (mass_friction,
# free_length_wall, lever, velocity_transformer). Each test function is its own meson test.
mechanic_lib_tests = [
  'types', 'friction_slide', 'friction_hold', 'friction_scale', 'friction_feedback',
  'friction_limit', 'friction_range', 'stick_slip', 'wall_stop', 'wall_bouncing_ball',
  'lever_force', 'lever_velocity', 'vt_spring', 'vt_sine', 'vt_position_input',
]

test_mechanic_lib_exe = executable('test_mechanic_lib', 'test_mechanic_lib.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep, m_dep])
foreach t : mechanic_lib_tests
  test('lib-mechanic/' + t, test_mechanic_lib_exe, args : [t], suite : 'lib-mechanic',
    timeout : 30)
endforeach
