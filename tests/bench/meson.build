# Benchmarks: built with the tests, run by hand (they print figures, they are not tests).
# Each has a short smoke run that keeps it working: smoke.py checks what it prints (the
# rows asked for, the counts, figures positive and consistent with each other), not the
# figures' size, which depends on the machine.
smoke = [python3, files('smoke.py')]
#   build/tests/bench/bench_chain            N = 10, 100, 1000 pairs; 1 and 2 threads
bench_chain = executable('bench_chain', 'bench_chain.c',
  dependencies : [components_dep])
test('bench/chain_smoke', smoke[0],
  args : [smoke[1], 'chain', '10:2000', '--', bench_chain, '10', '--steps', '2000'],
  depends : bench_chain, suite : 'bench')
#   build/tests/bench/bench_models ../shared/hopsan-validation/{position-servo,load-sensing-system}/model.hmf
# linked with libhoplite.so, as the hoplite program is: the step loop of the shared library
bench_models = executable('bench_models', 'bench_models.c',
  dependencies : [hoplite_dep])
shared_dir = meson.project_source_root() / '..' / 'shared' / 'hopsan-validation'
test('bench/models_smoke', smoke[0],
  args : [smoke[1], 'models', '500', '--', bench_models, '--reps', '1', '--stop', '0.05',
          shared_dir / 'position-servo' / 'model.hmf'],
  depends : bench_models, suite : 'bench')
#   build/tests/bench/bench_batch build/tools/hoplite tests/batch/models/charge.xml [--runs 200]
#   `hoplite batch` throughput: 200 runs of a small model with --jobs 1 and --jobs 2
bench_batch = executable('bench_batch', 'bench_batch.c')
test('bench/batch_smoke', smoke[0],
  args : [smoke[1], 'batch', '6', '--', bench_batch, hoplite_exe.full_path(),
          meson.project_source_root() / 'tests' / 'batch' / 'models' / 'charge.xml',
          '--runs', '6'],
  depends : [bench_batch, hoplite_exe], suite : 'bench')
#   build/tests/bench/bench_check 1000 10000 100000 [--kind hydraulic|signal|mixed] [--reverse]
#   `hoplite check` cost per component as the model grows (read + check, from memory);
#   --netlist N writes the netlist, for timing the command itself
bench_check = executable('bench_check', 'bench_check.c',
  include_directories : [testkit_inc], dependencies : [netlist_dep, components_dep])
test('bench/check_smoke', smoke[0],
  args : [smoke[1], 'check', '1000:1004', '--', bench_check, '--reps', '1', '1000'],
  depends : bench_check, suite : 'bench')
