# components/hydraulic/actuators: cylinders, lines, multi-port sources. Shared headers:
# bulk_modulus.h (beta_e over pressure, also used by ../volume.c and ../volume_multiport.c)
# and cyl_chamber.h (the C-type cylinder chamber and end stops).
components_src += files(
  'actuators_lib.c',
  'cylinder.c',
  'cylinder_single.c',
  'cylinder_q.c',
  'piston_mload.c',
  'line.c',
  'hose.c',
  'multi_pressure_source.c',
  'multi_tank.c',
)
