# components/hydraulic/pumps: pumps, the gas accumulator and the Q-type pressure source.
# pump_tlm.h holds the shared pump law and the efficiency table (header only).
components_src += files(
  'pumps_lib.c',
  'accumulator.c',
  'fixed_pump.c',
  'variable_pump.c',
  'ls_pump.c',
  'pressure_source_q.c',
)
