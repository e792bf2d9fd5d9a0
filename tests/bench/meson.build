# Benchmarks: built with the tests, run by hand (they print figures, they are not tests):
#   build/tests/bench/bench_chain            N = 10, 100, 1000 pairs; 1 and 2 threads
bench_chain = executable('bench_chain', 'bench_chain.c',
  dependencies : [components_dep])
# A short smoke run so that the benchmark keeps working (its figures are not checked).
test('bench/chain_smoke', bench_chain, args : ['10', '--steps', '2000'], suite : 'bench')
