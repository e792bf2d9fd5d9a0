# tools — the `hoplite` command line program (ARCHITECTURE §4, docs/cli.md).
# One file per subcommand; the result writers and atomic output files are a small library
# of their own so that tests/cli can test them directly.
hoplite_results_lib = static_library('hoplite_results',
  files('results_common.c', 'results_json.c', 'results_csv.c'),
  dependencies : [core_dep, cjson_dep])
hoplite_results_dep = declare_dependency(link_with : hoplite_results_lib,
  include_directories : include_directories('.'), dependencies : [core_dep, cjson_dep])

hoplite_exe = executable('hoplite',
  files(
    'main.c',
    'cli.c',
    'cmd_run.c',
    'cmd_check.c',
    'cmd_components.c',
    'cmd_import.c',
    'cmd_validate.c',
  ),
  dependencies : [netlist_dep, components_dep, cjson_dep, hoplite_results_dep],
  install : true)
