/* hoplite netlist — the Hopsan model (.hmf) importer (docs/import.md).
 *
 * hl_hmf_read() reads a Hopsan model file into a hoplite model definition, the same tree
 * the XML netlist reader builds (model.h), so that it runs, is checked and is written out
 * (hl_netlist_write) like any netlist. Every Hopsan type goes through the one mapping table
 * of netlist/hmf_map.c; a type with no hoplite counterpart is an error naming it and the
 * file. Reading is as safe as the netlist reader's: no network, no entities, bounded size.
 *
 * Names. Hopsan component names are kept as written when they hold only letters, digits
 * and '_' and start with a letter (after any leading '_'). Others are mangled reversibly
 * (hl_hmf_mangle), '-' being the escape: every byte other than a letter, digit or '_'
 * becomes "-xx" (two lower-case hex digits; '-' itself is "-2d", a space "-20"), and a name
 * that then starts with a digit or '-', possibly after underscores, gets one more leading
 * '_' ("4_3_Valve" -> "_4_3_Valve", "_4x" -> "__4x"). hl_hmf_unmangle() undoes it.
 *
 * Hopsan-style variable names ("Comp#Port#Var", "Sub$Comp#Port#Var", aliases) resolve to
 * hoplite full names through hl_hmf_resolve(), using the side table hl_hmf_info that the
 * importer fills (which Hopsan type each component came from, the subsystems, the aliases).
 */
#ifndef HOPLITE_NETLIST_HMF_H
#define HOPLITE_NETLIST_HMF_H

#include <hoplite/api.h>
#include <hoplite/limits.h>
#include <hoplite/model.h>

/* One row of the mapping table (netlist/hmf_map.c). */
typedef struct hl_hmf_rename {
    const char *hopsan;  /* Hopsan name (port, or parameter without "#Value") */
    const char *hoplite; /* hoplite name */
    double scale;        /* parameters: hoplite value = scale * Hopsan value; 0 means 1 */
} hl_hmf_rename;

typedef struct hl_hmf_type {
    const char *hopsan;           /* Hopsan typename ("HydraulicVolume") */
    const char *hoplite;          /* hoplite type ("hydraulic.volume"); NULL: a type with no
                                     physics that is dropped (see `note`) */
    const hl_hmf_rename *ports;   /* Hopsan port -> hoplite port, {NULL} terminated; a port
                                     not listed keeps its name */
    const hl_hmf_rename *params;  /* Hopsan parameter -> hoplite parameter, {NULL}
                                     terminated; a parameter not listed keeps its name */
    const char *const *ignored;   /* Hopsan parameters and ports that hoplite does not have
                                     and that change nothing in the results, NULL terminated
                                     (may be NULL) */
    const char *note;             /* one line for docs/import.md, may be NULL */
    const char *const *set;       /* hoplite parameters this Hopsan type fixes, as
                                     "name=value" (NULL terminated; may be NULL) */
    const char *const *spread;    /* a Hopsan multi-port spread over single hoplite ports:
                                     {Hopsan port, hoplite port for its 1st connection, for
                                     its 2nd, ..., NULL}; more connections are an error.
                                     May be NULL */
} hl_hmf_type;

/* The table: every Hopsan type hoplite imports, NULL-terminated by a row with hopsan NULL. */
HL_API extern const hl_hmf_type hl_hmf_types[];
/* Row of a Hopsan typename, or NULL. */
HL_API const hl_hmf_type *hl_hmf_type_find(const char *hopsan_type);
/* Hopsan node variable name ("Pressure") -> hoplite variable ("p") in `domain`
 * ("hydraulic", "mechanic", "rotational"), or NULL. */
HL_API const char *hl_hmf_var_name(const char *domain, const char *hopsan_var);
/* The reverse: hoplite variable ("p") in `domain` -> Hopsan's name ("Pressure"), or NULL. */
HL_API const char *hl_hmf_var_hopsan(const char *domain, const char *var);
/* The SI unit a Hopsan variable name implies ("Pressure" -> "Pa", "Flow" -> "m^3/s",
 * "Position" -> "m", "Velocity" -> "m/s", "Force" -> "N"); NULL for "Value" (a signal: its
 * port's unit) and names Hopsan's nodes do not have. */
HL_API const char *hl_hmf_var_unit(const char *hopsan_var);
/* Whether a Hopsan start-value variable carries no state hoplite keeps (Temperature,
 * HeatFlow) or is a TLM internal that Hopsan 2.x itself ignores as a start value
 * (WaveVariable, CharImpedance, EquivalentMass). */
HL_API int hl_hmf_var_ignored(const char *hopsan_var);

/* Side data of an import, for Hopsan-style names. */
typedef struct hl_hmf_info hl_hmf_info;
HL_API void hl_hmf_info_free(hl_hmf_info *info);
/* Components the importer dropped because their type has no physics (SignalSink). */
HL_API size_t hl_hmf_info_ndropped(const hl_hmf_info *info);
HL_API const char *hl_hmf_info_dropped(const hl_hmf_info *info, size_t i); /* hoplite full name */

/* Read a Hopsan model file. On success *out is the model (its source file is `path`,
 * messages go to d, which must outlive the model) and *info (if info is not NULL) the side
 * table (free with hl_hmf_info_free). On failure both are NULL and d holds every problem
 * found, each with the file (and line), status of the first returned: HL_ERR_IO (missing or
 * unreadable file, missing external subsystem file), HL_ERR_PARSE (malformed XML, not a
 * Hopsan model, malformed number), HL_ERR_UNKNOWN_TYPE (a Hopsan type with no hoplite
 * counterpart), HL_ERR_UNKNOWN_NAME (a parameter or port the mapping does not know),
 * HL_ERR_CONNECT (a connection to a missing component or port), HL_ERR_EXPR (a parameter
 * expression naming an unknown system parameter). */
HL_API hl_status hl_hmf_read(const hl_registry *reg, const char *path, hl_diag *d, hl_model **out,
                             hl_hmf_info **info);
/* The same with limits (NULL: the defaults): the importer honours max_file_bytes (each
 * file) and max_subsystem_depth (external subsystem files within each other); exceeding one
 * is HL_ERR_LIMIT naming the option that raises it. */
HL_API hl_status hl_hmf_read_with_limits(const hl_registry *reg, const char *path,
                                         const hl_netlist_limits *limits, hl_diag *d,
                                         hl_model **out, hl_hmf_info **info);

/* Resolve a Hopsan variable name to a hoplite full variable name (malloc'd in *out):
 * "Volume#P1#Pressure" -> "Volume.P1.p", "Servo1$Gain#out#Value" -> "Servo1.Gain.out",
 * "2_2_Valve#xv#Value" -> "_2_2_Valve.xv". A first "$" field that names no subsystem is
 * ignored (Hopsan's legacy top-level system prefix); a name without '#' is an alias of the
 * system it is in. HL_ERR_UNKNOWN_NAME with a message in d when it does not resolve. */
HL_API hl_status hl_hmf_resolve(const hl_hmf_info *info, const char *hopsan_name, char **out,
                                hl_diag *d);

/* The reverse of hl_hmf_resolve: a hoplite full variable name of an imported model
 * ("_4_3_Servo_Valve.PA.p", "Servo1.Gain.out", "Volume.P1[1].p") -> Hopsan's
 * ("4_3_Servo_Valve#PA#Pressure", "Servo1$Gain#out#Value", "Volume#P1#Pressure"),
 * malloc'd in *out. HL_ERR_UNKNOWN_NAME with a message in d when the variable is not one of
 * an imported component's ports (a component an effect inserted, a kernel variable). */
HL_API hl_status hl_hmf_hopsan_name(const hl_hmf_info *info, const char *name, char **out,
                                    hl_diag *d);

/* The reversible name mangling above; malloc'd results, NULL when out of memory (or, for
 * unmangle, when `name` is not a mangled name: a bad escape). */
HL_API char *hl_hmf_mangle(const char *hopsan_name);
HL_API char *hl_hmf_unmangle(const char *name);

/* Whether `path` names a Hopsan model by its extension (".hmf", any case). */
HL_API int hl_hmf_is_hmf_path(const char *path);

#endif
