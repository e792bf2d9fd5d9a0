# tests/netlist: the XML netlist reader and writer (docs/netlist.md). Each test function is
# its own meson test; the programs take the test name as argv[1]. Models live in models/.
netlist_test_args = ['-DMODELS_DIR="@0@"'.format(meson.current_source_dir() / 'models')]

netlist_read_exe = executable('test_netlist_read', 'test_netlist_read.c',
  include_directories : testkit_inc, dependencies : [netlist_dep],
  c_args : netlist_test_args)
foreach t : ['read_basic', 'read_subsystems', 'read_memory', 'read_null_diag',
             'read_doctype_plain',
             'err_malformed', 'err_unknown_element', 'err_unknown_attribute',
             'err_missing_attribute', 'err_unknown_type', 'err_unknown_param',
             'err_unknown_start_port', 'err_duplicate_name', 'err_bad_version',
             'err_sim_number', 'err_missing_subsystem_file', 'err_self_include',
             'err_many', 'err_misc']
  test('netlist_' + t, netlist_read_exe, args : [t], suite : 'netlist')
endforeach

netlist_safety_exe = executable('test_netlist_safety', 'test_netlist_safety.c',
  include_directories : testkit_inc, dependencies : [netlist_dep],
  c_args : netlist_test_args)
foreach t : ['billion_laughs', 'external_entity', 'external_dtd', 'undeclared_entity',
             'huge_attribute', 'deep_nesting', 'truncated', 'binary', 'empty',
             'missing_file', 'not_regular', 'file_size_limit', 'component_limit', 'include_bomb',
             'element_limit', 'subsystem_depth_limit', 'problem_cap', 'no_stderr']
  test('netlist_safety_' + t, netlist_safety_exe, args : [t], suite : 'netlist')
endforeach

netlist_roundtrip_exe = executable('test_netlist_roundtrip', 'test_netlist_roundtrip.c',
  include_directories : testkit_inc, dependencies : [netlist_dep, components_dep],
  c_args : netlist_test_args)
foreach t : ['roundtrip_tree', 'roundtrip_run', 'roundtrip_paths', 'write_numbers',
             'write_escaping', 'write_refuses', 'write_atomic', 'write_edited_subsystems']
  test('netlist_' + t, netlist_roundtrip_exe, args : [t], suite : 'netlist')
endforeach

# The model and registry documents in JSON (hoplite/netlist_json.h, hoplite studio's).
netlist_json_exe = executable('test_netlist_json', 'test_netlist_json.c',
  include_directories : testkit_inc, dependencies : [netlist_dep, components_dep, cjson_dep],
  c_args : netlist_test_args)
foreach t : ['json_roundtrip', 'json_edited', 'json_errors', 'json_registry']
  test('netlist_' + t, netlist_json_exe, args : [t], suite : 'netlist')
endforeach

# A model written over its own file in place (hl_netlist_write_over).
netlist_update_exe = executable('test_netlist_update', 'test_netlist_update.c',
  include_directories : testkit_inc, dependencies : [netlist_dep, components_dep, cjson_dep],
  c_args : netlist_test_args + ['-DEXAMPLES_DIR="@0@"'.format(meson.project_source_root() / 'examples')])
foreach t : ['update_one_param', 'update_edits', 'update_fallback']
  test('netlist_' + t, netlist_update_exe, args : [t], suite : 'netlist')
endforeach
