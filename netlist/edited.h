/* hoplite netlist — whether a file subsystem still is what its file holds (internal to
 * netlist/): the writer writes such a subsystem as a reference to its file, and the JSON
 * document (json.c) says "edited" for the others. */
#ifndef HOPLITE_NETLIST_EDITED_H
#define HOPLITE_NETLIST_EDITED_H

#include <hoplite/model.h>

/* 1 when s, or a system inside it, was changed after it was read from its file
 * (hl_def_system.edited): the file no longer holds what the model runs. */
int nl_changed_since_read(const hl_def_system *s);

#endif
