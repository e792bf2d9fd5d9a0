components_src += files('pumps_lib.c')
