# tests/robust: fault injection, kill-safe output, numerical faults and resource limits
# (docs/robustness.md). Each test function is its own meson test, suite 'robust'.
robust_args = [
  '-DMODELS_DIR="@0@"'.format(meson.current_source_dir() / 'models'),
  '-DEXAMPLES_DIR="@0@"'.format(meson.project_source_root() / 'examples'),
  '-DIMPORT_DIR="@0@"'.format(meson.project_source_root() / 'tests/import/models'),
]
test_fault_exe = executable('test_fault', 'test_fault.c',
  include_directories : testkit_inc, dependencies : [netlist_dep, components_dep, xml_dep],
  c_args : robust_args)
foreach t : ['fault_hook', 'fault_registry', 'fault_faults', 'fault_faults_sticky',
             'fault_step_response', 'fault_hmf']
  test(t, test_fault_exe, args : [t], suite : 'robust', timeout : 300)
endforeach

test_limits_exe = executable('test_limits', 'test_limits.c',
  include_directories : testkit_inc, dependencies : [components_dep, netlist_dep])
foreach t : ['limits_record', 'results_limit_default', 'results_limit_configured',
             'table_not_regular']
  test(t, test_limits_exe, args : [t], suite : 'robust')
endforeach

# Kill-safe output: 50 random SIGKILLs of `hoplite run` (and 20 of `hoplite import`), every
# output absent, old or complete (kill_run.py).
robust_py = python3
test('kill_run', robust_py,
  args : [meson.current_source_dir() / 'kill_run.py', hoplite_exe.full_path(),
          meson.current_source_dir() / 'models',
          meson.project_source_root() / 'tests/import/models', '50'],
  depends : hoplite_exe, suite : 'robust', timeout : 300)

# Limits set on the command line (--limit NAME=VALUE, --max-memory SIZE): each limit lowered
# below what a small real input needs fails with exit 3, the limit's value and the option
# that raises it, and no output; raised, the input goes; bad syntax is exit 2
# (limits_cli.py).
foreach t : ['file_size', 'xml_depth', 'attr_size', 'subsystem_depth', 'components',
             'elements', 'memory', 'samples', 'check_no_alloc', 'ref_size', 'plan_size',
             'plan_runs',
             'measured', 'usage']
  test('limits_cli_' + t, robust_py,
    args : [meson.current_source_dir() / 'limits_cli.py', hoplite_exe.full_path(),
            meson.project_source_root(), t],
    depends : hoplite_exe, suite : 'robust', timeout : 120)
endforeach

# Trust (docs/robustness.md, "Trust"): data and subsystem files outside the model's folder
# tree are refused unless --allow-paths; no message quotes a data file (trust_cli.py). The
# plug-in side is tests/plugins (cli_trust, cli_trust_check, cli_crash).
foreach t : ['data', 'subsystem', 'quote']
  test('trust_cli_' + t, robust_py,
    args : [meson.current_source_dir() / 'trust_cli.py', hoplite_exe.full_path(), t],
    depends : hoplite_exe, suite : 'robust', timeout : 120)
endforeach

# Results right or refused: time that cannot advance, a stop between steps, Inf at step 0,
# "\u0000" and overflow in a plan, diagnose's zero overlap and non-finite scales
# (edges_cli.py).
foreach t : ['time_stuck', 'not_whole', 'inf_step0', 'plan_json', 'diagnose']
  test('edges_cli_' + t, robust_py,
    args : [meson.current_source_dir() / 'edges_cli.py', hoplite_exe.full_path(),
            meson.project_source_root(), t],
    depends : hoplite_exe, suite : 'robust', timeout : 300)
endforeach
