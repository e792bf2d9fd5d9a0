# components/hydraulic/directional: directional valves, one file per type. directional.h
# holds the shared spool and multi-path formulas, valve43_core.h the 4/3 valve that
# valve_43 and valve_43_ls share (headers only).
components_src += files(
  'directional_lib.c',
  'valve_43.c',
  'valve_43_ls.c',
  'valve_22.c',
  'valve_32.c',
  'valve_42.c',
)
