# tests/results — results files: every format read back bit-identical by hoplite's reader
# and by real clients (Python's json and csv, scipy.io.loadmat, h5py), the rules of output
# files and the I/O-failure walk, interrupted and streamed runs.
test_outputs = executable('test_outputs', 'test_outputs.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_dep],
  c_args : ['-DCLI_MODELS="@0@"'.format(meson.project_source_root() / 'tests/cli/models'),
            '-DRESULTS_MODELS="@0@"'.format(meson.current_source_dir() / 'models')])
foreach t : ['refuses_inputs', 'roundtrip_all_formats', 'roundtrip_incomplete', 'mode_and_read_only',
             'links_and_devices', 'io_failure_walk']
  test('results_' + t, test_outputs, args : [t], suite : 'results', timeout : 120)
endforeach

# Real clients from Debian (python3-scipy, python3-h5py; scripts/install-deps.sh).
test('results_clients_chain', python3,
  args : [files('clients.py'), hoplite_exe.full_path(),
          meson.project_source_root() / 'tests/cli/models/chain.xml'],
  depends : hoplite_exe, suite : 'results', timeout : 120)
lss = (meson.project_source_root() / '..' / 'shared' / 'hopsan-validation' /
       'load-sensing-system' / 'model.hmf')
if import('fs').exists(lss)
  test('results_clients_load_sensing', python3,
    args : [files('clients.py'), hoplite_exe.full_path(), lss],
    depends : hoplite_exe, suite : 'results', timeout : 300)
endif

# Interrupted runs: SIGINT and SIGTERM mid-run (and SIGINT with stderr a terminal).
foreach s : [['int', 'INT', ''], ['term', 'TERM', ''], ['int_tty', 'INT', 'tty']]
  test('results_interrupt_' + s[0], python3,
    args : [files('interrupt.py'), hoplite_exe.full_path(),
            meson.project_source_root() / 'tests/cli/models/chain.xml', s[1]]
           + (s[2] != '' ? [s[2]] : []),
    depends : hoplite_exe, suite : 'results', timeout : 120)
endforeach

# No output replaces one of the model's inputs (netlist, subsystem file, table, links).
test('results_refuse_inputs', python3,
  args : [files('inputs.py'), hoplite_exe.full_path(), meson.current_source_dir() / 'models'],
  depends : hoplite_exe, suite : 'results', timeout : 60)

# Streamed runs: flat memory, rows identical to a run in memory, SIGINT while streaming.
test('results_stream', python3,
  args : [files('stream.py'), hoplite_exe.full_path(),
          meson.project_source_root() / 'tests/cli/models/chain.xml'],
  depends : hoplite_exe, suite : 'results', timeout : 600)

# hoplite's own readers: plot and diagnose take every format hoplite writes.
test('results_own_readers', python3,
  args : [files('own_readers.py'), hoplite_exe.full_path(),
          meson.project_source_root() / 'tests/diagnose/models/vcm.xml', 'pA.out'],
  depends : [hoplite_exe, hoplite_draw_lib], suite : 'results', timeout : 300)

# Batch: results as MAT-files; only the batch's own marked temporary files are removed.
test('results_batch_outputs', python3,
  args : [files('batch_outputs.py'), hoplite_exe.full_path(),
          meson.project_source_root() / 'examples/step-response/sweep.json'],
  depends : hoplite_exe, suite : 'results', timeout : 300)

# MAT-file version 5 written by hoplite itself: no matio loaded, read by scipy; MAT-file and
# CSV through a FIFO.
test('results_mat5_own_writer', python3,
  args : [files('mat5.py'), hoplite_exe.full_path(),
          meson.project_source_root() / 'tests/cli/models/chain.xml'],
  depends : hoplite_exe, suite : 'results', timeout : 120)
