# Tests of the library's component families, one folder each.
subdir('pumps')
subdir('valves')
subdir('directional')
subdir('actuators')
subdir('mechanic')
subdir('signal')
