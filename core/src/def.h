/* hoplite — the kernel's side of the definition tree (def.c). Private to core/src; the
 * public side is hoplite/model.h, "definition tree". */
#ifndef HOPLITE_DEF_H
#define HOPLITE_DEF_H

#include <hoplite/model.h>

/* Free a system definition and everything below it (subsystems included). */
void hl_def_system_free(hl_def_system *s);
/* Copy w.file and w.line into l; 0 when the file name could not be copied. */
int hl_loc_set(hl_loc *l, hl_where w);
/* A message location at l (file and line; no component or variable). */
hl_where hl_loc_where(const hl_loc *l);

#endif
