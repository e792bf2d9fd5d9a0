kernel_tests = ['units', 'determinism', 'determinism_one_cpu', 'auto_threads', 'time_and_samples', 'expressions',
  'expression_errors', 'override', 'start_values', 'subsystem', 'subsystem_errors',
  'nan_stops_run', 'nan_flags', 'nan_copied', 'constant_outputs', 'connection_errors',
  'conformance', 'registry_checks']
test_kernel = executable('test_kernel', 'test_kernel.c',
  include_directories : [testkit_inc, include_directories('../components')],
  dependencies : [components_dep])
foreach t : kernel_tests
  test('kernel/' + t, test_kernel, args : [t], suite : 'kernel', timeout : 120)
endforeach

# docs/components pages agree with the type tables
test_docs = executable('test_docs', 'test_docs.c',
  include_directories : [testkit_inc], dependencies : [components_dep])
test('docs/pages', test_docs, args : ['pages'], suite : 'kernel',
  env : {'HOPLITE_DOCS_DIR' : meson.project_source_root() / 'docs' / 'components'})

# stepping never allocates: every allocation of hoplite's (static) code is counted
test_noalloc = executable('test_noalloc', 'test_noalloc.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep],
  link_args : ['-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc'])
test('kernel/no_allocation', test_noalloc, args : ['no_allocation'], suite : 'kernel')

# values of a running model for embedding programs (hoplite/embed.h, signal.input)
test_embed = executable('test_embed', 'test_embed.c',
  include_directories : [testkit_inc, fixture_inc], dependencies : [components_dep])
foreach t : ['set_input', 'refused']
  test('kernel/embed_' + t, test_embed, args : [t], suite : 'kernel')
endforeach

# the core helpers: whole-file reading, atomic output through links, devices and FIFOs,
# suggestions (hoplite/files.h, hoplite/util.h)
test_files = executable('test_files', 'test_files.c',
  include_directories : [testkit_inc], dependencies : [core_dep, thread_dep])
foreach t : ['read', 'out_link', 'out_device_fifo', 'suggest']
  test('core/' + t, test_files, args : [t], suite : 'kernel')
endforeach

# the worker pool of batch and diagnose (hoplite/workers.h): a process per task, and reuse
test_workers = executable('test_workers', 'test_workers.c',
  include_directories : [testkit_inc], dependencies : [core_dep])
foreach t : ['one_per_task', 'reuse']
  test('core/workers_' + t, test_workers, args : [t], suite : 'kernel', timeout : 60)
endforeach

# the unit system reads its database on first need; the built-in library's unit strings
test_units = executable('test_units', 'test_units.c',
  include_directories : [testkit_inc], dependencies : [netlist_dep, components_dep],
  c_args : ['-DIMPORT_DIR="@0@"'.format(meson.project_source_root() / 'tests/import/models')])
foreach t : ['units_known', 'units_lazy', 'units_style']
  test('kernel/' + t, test_units, args : [t], suite : 'kernel')
endforeach

# separate models on separate threads at the same time, through libhoplite
test_threads = executable('test_threads', 'test_threads.c',
  include_directories : [testkit_inc], dependencies : [hoplite_dep, thread_dep],
  c_args : ['-DEXAMPLES_DIR="@0@"'.format(meson.project_source_root() / 'examples'),
            '-DSHARED_DIR="@0@"'.format(meson.project_source_root() / '..' / 'shared' /
                                        'hopsan-validation')])
test('kernel/threads_two_models', test_threads, args : ['two_models_at_once'],
  suite : 'kernel', timeout : 300)

# hl_job_run: chunks give the results of one run, progress every chunk, stopping
test_job = executable('test_job', 'test_job.c',
  include_directories : [testkit_inc], dependencies : [hoplite_dep],
  c_args : ['-DEXAMPLES_DIR="@0@"'.format(meson.project_source_root() / 'examples'),
            '-DSHARED_DIR="@0@"'.format(meson.project_source_root() / '..' / 'shared' /
                                        'hopsan-validation')])
foreach t : ['chunks_identical', 'stop', 'load_with']
  test('kernel/job_' + t, test_job, args : [t], suite : 'kernel', timeout : 120)
endforeach

# reading and checking cost no more than linear in the model; names have no length limit
# (issue 25): every string comparison of hoplite's (static) code is counted
test_cost = executable('test_cost', 'test_cost.c',
  include_directories : [testkit_inc], dependencies : [netlist_dep, components_dep],
  link_args : ['-Wl,--wrap=strcmp'])
foreach t : ['compares_linear', 'check_100k', 'long_names']
  test('kernel/cost_' + t, test_cost, args : [t], suite : 'kernel', timeout : 120)
endforeach
