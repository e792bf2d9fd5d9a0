# The bash completion and the man page of the hoplite program, generated at build time from
# its option tables (tools/cli/docgen.c: hoplite --bash-completion, hoplite --man) and
# installed by meson install: share/bash-completion/completions/hoplite (the name
# bash-completion loads on demand) and share/man/man1/hoplite.1.
hoplite_completion = custom_target('hoplite-bash-completion',
  output : 'hoplite',
  command : [hoplite_exe, '--bash-completion'],
  capture : true,
  build_by_default : true,
  install : true,
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
hoplite_man = custom_target('hoplite-man',
  output : 'hoplite.1',
  command : [hoplite_exe, '--man'],
  capture : true,
  build_by_default : true,
  install : true,
  install_dir : get_option('mandir') / 'man1')
