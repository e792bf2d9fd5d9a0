# components/hydraulic/valves: pressure and check valves, one file per type; valves_lib.c
# lists them. valves_tlm.h holds their shared formulas (header only).
components_src += files(
  'valves_lib.c',
  'check_valve.c',
  'pilot_check_valve.c',
  'shuttle_valve.c',
  'relief_valve.c',
  'pressure_compensator.c',
  'overcentre_valve.c',
  'counterbalance_valve.c',
)
