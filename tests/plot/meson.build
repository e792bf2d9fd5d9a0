# tests/plot — the drawing layer, plots and reading results back (tools/draw, plot.c,
# results_read.c), and `hoplite plot` run as a user would (cli_plot.py).
test_plot = executable('test_plot', 'test_plot.c',
  include_directories : testkit_inc,
  dependencies : [hoplite_draw_dep, m_dep])
foreach t : ['ticks_125', 'constant_row', 'axes_and_labels', 'svg_one_path_per_trace',
             'png_deterministic', 'plot_errors', 'decimation', 'draw_primitives', 'font_missing',
             'read_json', 'read_csv']
  test('plot_' + t, test_plot, args : [t], suite : 'plot', timeout : 60)
endforeach

# The commands, run as a user would (exit codes, messages, files written or not).
plot_py = python3
foreach t : ['help', 'plot_png', 'plot_units', 'plot_measured_xy', 'plot_pixels',
             'plot_bad_input', 'render', 'pump_symbols',
             'plot_label_overlap']
  test('plot_cli_' + t, plot_py,
    args : [files('cli_plot.py'), hoplite_exe.full_path(),
            meson.project_source_root() / 'examples' / 'step-response' / 'model.xml',
            meson.project_source_root() / 'tests' / 'render' / 'models', t],
    depends : hoplite_exe, suite : 'plot', timeout : 120)
endforeach
