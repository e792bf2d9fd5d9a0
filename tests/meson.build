# Each folder registers its own tests. Test programs take the test name as argv[1].
testkit_inc = include_directories('support')
subdir('unit')
subdir('components')
subdir('signal')
subdir('netlist')
subdir('cli')
subdir('bench')
subdir('examples')
