# The telehandler's co-simulation program (cosim.c, the paper's table 3): the hydraulics
# and the mechanism of model.xml as two models in one process, exchanging every 1 or 2 ms
# through the embedding calls (hoplite/embed.h). Public headers only: it links libhoplite,
# as an embedding program does.
telehandler_cosim = executable('telehandler_cosim', 'cosim.c',
  dependencies : [hoplite_dep, m_dep])
