/* hoplite netlist — the search path of the plug-ins a netlist names (plugin_path.c;
 * internal to netlist/). */
#ifndef HOPLITE_NETLIST_PLUGIN_PATH_H
#define HOPLITE_NETLIST_PLUGIN_PATH_H

#include <stddef.h>

/* The file to load for a <plugin path> that resolved (against the netlist's folder) to
 * `resolved`: that file when it exists; else the first regular file of its name beside the
 * netlist `netlist`, in a folder of HOPLITE_PLUGIN_PATH (colon-separated), in the installed
 * plug-in folder (<libdir>/hoplite/plugins) or in the build tree (<build>/examples/plugins);
 * else `resolved` itself (the loader then says it cannot read it). `searched` (n bytes)
 * gets the folders looked in, comma-separated, for the message. malloc'd; NULL when out of
 * memory. */
char *nl_plugin_find(const char *resolved, const char *netlist, char *searched, size_t n);

#endif
