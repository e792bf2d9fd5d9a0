components_src += files('directional_lib.c')
