# components/mechanic (translational): one file per type; mechanic_lib.c lists them.
components_src += files(
  'mechanic_lib.c',
  'mass.c',
  'spring.c',
  'force_source.c',
  'fixed_position.c',
  'position_sensor.c',
  'velocity_sensor.c',
  'force_sensor.c',
  'mass_friction.c',
  'free_length_wall.c',
  'lever.c',
  'velocity_transformer.c',
  'planar_mechanism.c',
)
