# Examples double as tests: each runs through the hoplite program and its own check.
ex = meson.project_source_root() / 'examples'
test('example/step-response', find_program('run_example.sh'),
  args : [hoplite_exe, ex / 'step-response/model.xml', ex / 'step-response/check.py'],
  depends : hoplite_exe, suite : 'examples')
test('example/step-response-faster', find_program('run_example.sh'),
  args : [hoplite_exe, ex / 'step-response/model.xml', ex / 'step-response/check.py',
          '--set', 'kc=3e-11', '--threads', '2'],
  depends : hoplite_exe, suite : 'examples')
