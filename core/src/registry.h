/* hoplite — the kernel's side of the type registry (registry.c). Private to core/src; the
 * public side is hoplite/registry.h. */
#ifndef HOPLITE_REGISTRY_IMPL_H
#define HOPLITE_REGISTRY_IMPL_H

#include <stddef.h>

#include <hoplite/registry.h>

#include "units.h"

/* The unit system every model of this registry evaluates its values in. */
const hl_units *hl_registry_units(const hl_registry *r);

/* The plug-in loader's side (plugin.c). Every entry carries the sequence number of its
 * registration, so that the loader can undo (rollback) or relabel (claim) exactly what one
 * plug-in's registration function added, whatever origin it passed. */
unsigned long hl_registry_mark(const hl_registry *r);
/* Remove every type registered since `mark`. */
void hl_registry_rollback(hl_registry *r, unsigned long mark);
/* Set the origin of every type registered since `mark` to `origin`, and give those types
 * out guarded from now on (hl_plugin_running names them while they run). */
hl_status hl_registry_claim(hl_registry *r, unsigned long mark, const char *origin);
/* Keep an opened plug-in library until hl_registry_destroy, which calls close(handle)
 * after dropping the type tables (last kept first); `path` is copied. */
hl_status hl_registry_keep_plugin(hl_registry *r, void *handle, void (*close)(void *),
                                  const char *path);
/* Note what the thread runs of a plug-in (hl_plugin_running); phase NULL: nothing. */
void hl_plugin_enter(const char *component, const char *plugin, const char *phase);
/* Whether r already holds this library handle (the same file, by whatever path). */
int hl_registry_has_plugin(const hl_registry *r, const void *handle);

/* The closest of names to `name` by edit distance, or NULL when none is close (for "did
 * you mean" in messages). */
const char *hl_suggest_among(const char *name, const char *const *names, size_t n);

#endif
