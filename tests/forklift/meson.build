# tests/forklift: the forklift steering example (issue 7). The geometry block in C; the
# example's findings by running the example's models with the hoplite program and reading
# its results JSON (check.py).
test_articulation_exe = executable('test_articulation', 'test_articulation.c',
  include_directories : [testkit_inc, fixture_inc],
  dependencies : [components_dep, m_dep])
foreach t : ['inverse', 'zero_slope', 'clamp']
  test('forklift/articulation_' + t, test_articulation_exe, args : [t], suite : 'forklift',
       timeout : 10)
endforeach

# The thesis' findings, each from the hoplite program's results of the runs it needs
# (examples/forklift-steering/forklift.py check HOPLITE NAME --plugin SO, with the build's
# pump-logic plug-in; about 1-4 s of CPU each).
forklift_py = meson.project_source_root() / 'examples' / 'forklift-steering' / 'forklift.py'
python3 = find_program('python3')
foreach c : ['reloads', 'max_flow', 'compensator', 'leakage', 'double_valves',
             'wider_cylinders', 'accumulator_sizing']
  test('forklift/' + c, python3,
       args : [forklift_py, 'check', hoplite_exe, c, '--plugin', pump_logic_plugin.full_path()],
       depends : [hoplite_exe, pump_logic_plugin], suite : 'forklift', timeout : 300)
endforeach
