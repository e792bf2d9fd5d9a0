# components/signal: one file per type; signal_lib.c lists them (hl_signal_types).
components_src += files(
  'signal_lib.c',
  'constant.c',
  'step.c',
  'ramp.c',
  'sine.c',
  'square.c',
  'pulse.c',
  'gain.c',
  'add.c',
  'subtract.c',
  'multiply.c',
  'divide.c',
  'integrator.c',
  'unit_delay.c',
  'time.c',
  'table.c',
)
