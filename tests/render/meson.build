# tests/render — block diagrams (tools/render.c) from the netlists in models/, and
# `hoplite render` run as a user would (tests/plot/cli_plot.py).
test_render = executable('test_render', 'test_render.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_draw_dep, m_dep, cjson_dep])
render_env = environment()
render_env.set('HOPLITE_RENDER_MODELS', meson.current_source_dir() / 'models')
render_env.set('HOPLITE_VALIDATION_DIR',
  meson.project_source_root() / '..' / 'shared' / 'hopsan-validation')
foreach t : ['positions_from_hints', 'hmf_positions', 'auto_layout_no_overlap', 'fit_size',
             'svg_names_and_wires', 'subsystem_inside', 'rotate_flip']
  test('render_' + t, test_render, args : [t], env : render_env, suite : 'render',
    timeout : 60)
endforeach
