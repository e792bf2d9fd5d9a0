# tests/fuzz: libFuzzer targets (docs/robustness.md, "Fuzzing").
#
# Each target file defines LLVMFuzzerTestOneInput. It is built twice:
#   - always, as a replay program (fuzz_replay.c gives main) that meson tests run on the
#     kept crash inputs of regressions/<target>/ and on the target's seed files, so every
#     crash once found stays a regression test of the normal (and sanitizer) build;
#   - with -Dfuzz=true (clang; tests/fuzz/run.sh sets the build up), as a libFuzzer
#     program fuzz_<target>, linked with -fsanitize=fuzzer (the libraries get coverage
#     instrumentation from the top-level meson.build).
fuzz_common = files('fuzz_common.c')
fuzz_targets = {
  'netlist' : {'deps' : [netlist_dep, components_dep], 'extra' : [],
               'seeds' : [meson.project_source_root() / 'tests/netlist/models',
                          meson.project_source_root() / 'tests/netlist/models/sub',
                          meson.project_source_root() / 'examples/step-response']},
  'netlist_files' : {'deps' : [netlist_dep, components_dep], 'extra' : [],
                     'seeds' : [meson.current_source_dir() / 'seeds/netlist_files',
                                meson.project_source_root() / 'tests/netlist/models']},
  'model_json' : {'deps' : [netlist_dep, components_dep], 'extra' : [],
                  'seeds' : [meson.current_source_dir() / 'seeds/model_json']},
  'hmf' : {'deps' : [netlist_dep, components_dep], 'extra' : [],
           'seeds' : [meson.project_source_root() / 'tests/import/models']},
  'hvc' : {'deps' : [netlist_dep, components_dep], 'extra' : [],
           'seeds' : [meson.project_source_root() / 'tests/import/models']},
  'signal_csv' : {'deps' : [components_dep], 'extra' : [],
                  'seeds' : [meson.current_source_dir() / 'seeds/signal_csv']},
  'expr' : {'deps' : [components_dep], 'extra' : [],
            'seeds' : [meson.current_source_dir() / 'seeds/expr']},
  'batch_plan' : {'deps' : [hoplite_batch_dep, components_dep], 'extra' : [],
                  'seeds' : [meson.project_source_root() / 'examples/step-response',
                             meson.current_source_dir() / 'seeds/batch_plan']},
  'measured' : {'deps' : [hoplite_diagnose_dep, netlist_dep, components_dep], 'extra' : [],
                'seeds' : [meson.current_source_dir() / 'seeds/measured',
                           meson.current_source_dir() / 'seeds/signal_csv',
                           meson.project_source_root() / 'examples/forklift-steering/scenarios']},
}
fuzz_inc = include_directories('.')

foreach name, t : fuzz_targets
  replay = executable('fuzz_replay_' + name,
    ['fuzz_' + name + '.c', 'fuzz_replay.c', fuzz_common, t['extra']],
    include_directories : [fuzz_inc, testkit_inc], dependencies : t['deps'])
  test('fuzz_regressions_' + name, replay,
    args : [meson.current_source_dir() / 'regressions' / name] + t['seeds'],
    suite : 'fuzz')
  if get_option('fuzz')
    executable('fuzz_' + name, ['fuzz_' + name + '.c', fuzz_common, t['extra']],
      include_directories : [fuzz_inc, testkit_inc], dependencies : t['deps'],
      c_args : ['-fsanitize=fuzzer'], link_args : ['-fsanitize=fuzzer'])
  endif
endforeach
