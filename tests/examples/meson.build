# Examples double as tests: each runs through the hoplite program and its own check.
ex = meson.project_source_root() / 'examples'
test('example/step-response', find_program('run_example.sh'),
  args : [hoplite_exe, ex / 'step-response/model.xml', ex / 'step-response/check.py'],
  depends : hoplite_exe, suite : 'examples')
# a faster response (kc 3x) on exactly 2 threads (run_example.sh checks the count: the
# model is too small for the kernel to choose them itself)
test('example/step-response-faster', find_program('run_example.sh'),
  args : [hoplite_exe, ex / 'step-response/model.xml', ex / 'step-response/check.py',
          '--set', 'kc=3e-11', '--threads', '2', '--exact-threads'],
  depends : hoplite_exe, suite : 'examples')
