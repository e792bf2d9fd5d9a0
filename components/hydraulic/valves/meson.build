components_src += files('valves_lib.c')
