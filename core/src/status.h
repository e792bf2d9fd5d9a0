/* hoplite — the kernel's side of the message list (status.c). Private to core/src; the
 * public side is hoplite/status.h. */
#ifndef HOPLITE_STATUS_IMPL_H
#define HOPLITE_STATUS_IMPL_H

#include <stdarg.h>

#include <hoplite/status.h>

/* hl_diag_add with a va_list (for hl_comp_fail and hl_comp_warn). */
hl_status hl_diag_addv_internal(hl_diag *d, hl_status s, hl_level lvl, hl_where w,
                                const char *fmt, va_list ap);

#endif
