# tests/batch — `hoplite batch` (docs/batch.md): the plan reader, sweeps, metrics and run
# keys on their own (test_plan.c), and the command run as a user would (test_batch.c,
# models/). Each case is its own meson test.
test_batch_plan = executable('test_batch_plan', 'test_plan.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_batch_dep])
foreach t : ['grid_order_and_names', 'lhs_strata', 'sampling_deterministic', 'bad_plans',
             'metrics', 'keys', 'sobol_ishigami', 'morris_no_effect']
  test('batch_plan_' + t, test_batch_plan, args : [t], suite : 'batch')
endforeach

test_batch = executable('test_batch', 'test_batch.c',
  include_directories : testkit_inc,
  dependencies : [core_dep, cjson_dep, hoplite_results_dep])
batch_env = environment()
batch_env.set('HOPLITE_EXE', hoplite_exe.full_path())
batch_env.set('HOPLITE_BATCH_MODELS', meson.current_source_dir() / 'models')
batch_env.set('HOPLITE_PUMP_LOGIC', pump_logic_plugin.full_path())
# tests/plugins/bad/crash.c, the last of the bad test plug-ins
batch_env.set('HOPLITE_CRASH_PLUGIN', plugin_test_mods[-1].full_path())
foreach t : ['grid_physics', 'resume_after_kill', 'changed_run_redone', 'diverging_run',
             'timeout', 'plugin', 'bad_unknown_parameter', 'bad_unknown_component_parameter',
             'bad_value', 'bad_empty_sweep', 'bad_json', 'bad_missing_model',
             'bad_metric_variable', 'bad_threshold_unit', 'bad_output_unwritable',
             'bad_overwrite', 'locked_output', 'list', 'usage', 'check_crash', 'changed_results_redone',
             'check_hang', 'summary_csv', 'morris_report', 'plot_sweep', 'plot_carpet', 'shards_merge',
             'merge_errors', 'slurm_script']
  test('batch_' + t, test_batch, args : [t], env : batch_env,
    depends : [hoplite_exe, pump_logic_plugin] + plugin_test_mods,
    suite : 'batch', timeout : 120)
endforeach

# hoplite-mpi under mpirun --oversubscribe -n 3 (when an MPI was found): run by run the
# local batch's results; resuming after the whole job is killed; a rank killed midway;
# --timeout (with tests/plugins/bad/crash.c, the last of the bad test plug-ins).
mpirun = find_program('mpirun', required : false)
if mpi_dep.found() and mpirun.found()
  foreach t : ['identical', 'resume_after_kill', 'rank_killed', 'timeout']
    test('batch_mpi_' + t, python3,
      args : [files('test_mpi.py'), hoplite_exe.full_path(), hoplite_mpi_exe.full_path(),
              meson.current_source_dir() / 'models', t, plugin_test_mods[-1].full_path()],
      depends : [hoplite_exe, hoplite_mpi_exe] + plugin_test_mods, suite : 'batch',
      timeout : 180, is_parallel : false)
  endforeach
endif

# A real Slurm: munged, slurmctld and slurmd (Debian's munge, slurmctld, slurmd,
# slurm-client) started by the script on this node, the --slurm script submitted as an
# array of 4 shards, the merged summary compared with a local batch's. About 10 s; needs
# root and the daemons (skipped without them), so only with -Dlong_tests=true.
if get_option('long_tests')
  test('batch_slurm_daemons', find_program('bash'),
    args : [files('slurm_daemons.sh'), hoplite_exe.full_path(),
            meson.current_source_dir() / 'models' / 'charge.xml'],
    depends : hoplite_exe, suite : 'batch', timeout : 300)
endif
