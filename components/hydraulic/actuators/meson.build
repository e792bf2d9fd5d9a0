components_src += files('actuators_lib.c')
