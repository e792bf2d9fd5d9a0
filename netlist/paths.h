/* hoplite netlist — lexical path helpers (internal to netlist/ and its tests).
 *
 * Paths are handled as text, the way Go's filepath.Clean does: "." components vanish,
 * "a/.." collapses, repeated slashes merge. Symbolic links are not followed, so "a/.." is
 * taken to be the starting folder even when `a` is a link; netlists name files below or
 * beside themselves, where this is exact. All results are malloc'd (caller frees) or NULL
 * when out of memory. POSIX separators only.
 */
#ifndef HOPLITE_NETLIST_PATHS_H
#define HOPLITE_NETLIST_PATHS_H

/* Clean `p` lexically: "./a//b/../c" -> "a/c", "/.." -> "/", "" -> ".". Leading ".." of a
 * relative path are kept ("../../x"). */
char *nl_path_clean(const char *p);

/* Resolve `rel` against the folder of the file `from_file`: an absolute `rel` is only
 * cleaned; else the result is clean(dirname(from_file) + "/" + rel). A NULL from_file (or
 * one without a slash) means the current directory. */
char *nl_path_resolve(const char *from_file, const char *rel);

/* The folder part of `file`, cleaned: "a/b.xml" -> "a", "b.xml" -> ".", "/b.xml" -> "/". */
char *nl_path_dir(const char *file);

/* `target` as a path relative to the folder `base_dir` (both as given, relative paths being
 * relative to the current directory). When the two share nothing but the file-system root,
 * the absolute form of `target` is returned instead (a path climbing to "/" is neither
 * shorter nor more portable). Returns NULL when out of memory or when the current directory
 * is needed and cannot be read. */
char *nl_path_relative(const char *target, const char *base_dir);

/* The last component without its extension: "a/servo.xml" -> "servo", "x" -> "x",
 * ".hidden" -> ".hidden". */
char *nl_path_stem(const char *p);

#endif
