# tests/signal: the signal component types. One program, each test its own meson test.
test_signal_exe = executable('test_signal', 'test_signal.c',
  include_directories : testkit_inc,
  dependencies : [components_dep, m_dep])
foreach t : ['types', 'step_integrator', 'sources', 'arithmetic', 'divide_by_zero',
             'unit_delay', 'unit_delay_loop', 'algebraic_loop', 'table_interp',
             'table_relative', 'table_missing', 'table_bad_number', 'table_time_order',
             'table_unknown_column', 'table_empty']
  test(t, test_signal_exe, args : [t], suite : 'signal', timeout : 10)
endforeach
