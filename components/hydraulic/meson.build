# components/hydraulic: one file per type; hydraulic_lib.c lists them. The shared restriction
# formulas are ../include/hoplite/tlm.h (public: plug-ins use them too).
components_src += files(
  'hydraulic_lib.c',
  'volume.c',
  'volume_multiport.c',
  'laminar_orifice.c',
  'turbulent_orifice.c',
  'pressure_source.c',
  'tank.c',
  'flow_source.c',
  'pressure_sensor.c',
  'flow_sensor.c',
)
# families, each in its own folder with its own <family>_lib.c table
subdir('pumps')
subdir('valves')
subdir('directional')
subdir('actuators')
