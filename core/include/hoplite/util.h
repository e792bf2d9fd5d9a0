/* hoplite — small helpers shared by the library and the command line: "did you mean"
 * suggestions (edit distance) and the clock. */
#ifndef HOPLITE_UTIL_H
#define HOPLITE_UTIL_H

#include <stddef.h>

#include "api.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The Levenshtein distance between a and b (insertions, deletions, substitutions), or
 * cap + 1 when it is more than cap. Cost grows with len(a) * len(b) but stops as soon as
 * every partial distance exceeds cap, so a long hostile string costs little; a b longer
 * than 255 bytes is never within cap (cap + 1). */
HL_API size_t hl_edit_distance(const char *a, const char *b, size_t cap);

/* The candidate closest to `name` among names[0..n) whose distance is at most
 * max_dist(name, candidate) (NULL: the rule of hl_suggest_default), the first of equals;
 * a multi-port form of the name ("a.P1[1].p" for "a.P1.p") comes before any other;
 * NULL when none is that close. */
typedef size_t (*hl_suggest_rule)(const char *name, const char *candidate);
HL_API const char *hl_suggest(const char *name, const char *const *names, size_t n,
                              hl_suggest_rule max_dist);
/* The default rule: 2 edits for a name shorter than 6 bytes, else a third of its length. */
HL_API size_t hl_suggest_default(const char *name, const char *candidate);

/* Strict numbers, in the "C" locale's syntax: the whole string must be the number (leading
 * or trailing blanks refused); hl_parse_double refuses NaN, Inf and overflow, hl_parse_long
 * overflow. Return 1 on success, 0 otherwise (*out untouched). */
HL_API int hl_parse_double(const char *s, double *out);
HL_API int hl_parse_long(const char *s, long *out);

/* Seconds of the monotonic clock (CLOCK_MONOTONIC), for wall times and timeouts. */
HL_API double hl_clock_seconds(void);

#ifdef __cplusplus
}
#endif
#endif
