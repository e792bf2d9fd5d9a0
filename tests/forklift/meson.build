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

# Every figure of the thesis the example computes (issue 23), by group: the runs it needs
# with the hoplite program and the build's pump-logic plug-in
# (examples/forklift-steering/forklift.py check HOPLITE GROUP --plugin SO); inputs and fits
# as regression checks, predictions against the thesis with their tolerances.
forklift_py = meson.project_source_root() / 'examples' / 'forklift-steering' / 'forklift.py'
foreach g : ['supply', 'valve', 'characteristic', 'mechanics', 'double_valves', 'accumulator',
           'interference', 'zigzag']
  test('forklift/figures_' + g, python3,
       args : [forklift_py, 'check', hoplite_exe, g, '--plugin', pump_logic_plugin.full_path()],
       depends : [hoplite_exe, pump_logic_plugin], suite : 'forklift', timeout : 300)
endforeach
# README.md's tables equal the script's output today (the figures table and the table of
# what moved with the valve characteristic: every run three times, 70-80 s here). Not in the
# sanitizer build, where it takes over 300 s: the figures_* tests above run the same runs
# and checks there, and this test adds only the comparison of the text.
if get_option('b_sanitize') == 'none'
test('example/forklift_readme', python3,
  args : [meson.project_source_root() / 'tests' / 'examples' / 'readme_figures.py',
          meson.project_source_root() / 'examples' / 'forklift-steering' / 'README.md',
          'HOPLITE=' + hoplite_exe.full_path(), 'PLUGIN=' + pump_logic_plugin.full_path()],
  depends : [hoplite_exe, pump_logic_plugin], suite : 'forklift', timeout : 300)
endif
