/* hoplite netlist — lexical path helpers (see paths.h). */
#include "paths.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/alloc.h>

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

/* A path split into components; `comp[i]` points into `buf` (NUL-separated copy). */
typedef struct {
    char *buf;
    char **comp;
    size_t n;
    int absolute;
} split_path;

static void split_free(split_path *s)
{
    free(s->buf);
    free(s->comp);
    s->buf = NULL;
    s->comp = NULL;
    s->n = 0;
}

/* Split and clean in one go: the component list never holds "." or an empty name, and a
 * ".." follows only other ".." (or starts a relative path). Returns 0 when out of memory. */
static int split_clean(const char *p, split_path *out)
{
    size_t len = strlen(p);
    out->buf = hl_malloc(len + 1);
    out->comp = hl_malloc((len / 2 + 2) * sizeof *out->comp);
    out->n = 0;
    out->absolute = p[0] == '/';
    if (!out->buf || !out->comp) {
        split_free(out);
        return 0;
    }
    memcpy(out->buf, p, len + 1);
    char *save = NULL;
    for (char *tok = strtok_r(out->buf, "/", &save); tok; tok = strtok_r(NULL, "/", &save)) {
        if (strcmp(tok, ".") == 0)
            continue;
        if (strcmp(tok, "..") == 0) {
            if (out->n > 0 && strcmp(out->comp[out->n - 1], "..") != 0) {
                out->n--;
                continue;
            }
            if (out->absolute)
                continue; /* "/.." is "/" */
        }
        out->comp[out->n++] = tok;
    }
    return 1;
}

/* Join n components (with a leading "/" when absolute); "." when there are none. */
static char *join_parts(int absolute, const char *const *comp, size_t n)
{
    size_t len = 2;
    for (size_t i = 0; i < n; i++)
        len += strlen(comp[i]) + 1;
    char *r = hl_malloc(len);
    if (!r)
        return NULL;
    char *w = r;
    if (absolute)
        *w++ = '/';
    for (size_t i = 0; i < n; i++) {
        if (i > 0)
            *w++ = '/';
        size_t k = strlen(comp[i]);
        memcpy(w, comp[i], k);
        w += k;
    }
    if (w == r)
        *w++ = '.';
    *w = '\0';
    return r;
}

char *nl_path_clean(const char *p)
{
    split_path s;
    if (!split_clean(p, &s))
        return NULL;
    char *r = join_parts(s.absolute, (const char *const *)s.comp, s.n);
    split_free(&s);
    return r;
}

char *nl_path_dir(const char *file)
{
    split_path s;
    if (!split_clean(file, &s))
        return NULL;
    /* The last component is the file itself, unless the cleaned path climbs (".."), in
     * which case it names a folder and the "file" is unknown: keep it as the folder. */
    size_t n = s.n;
    if (n > 0 && strcmp(s.comp[n - 1], "..") != 0)
        n--;
    char *r = join_parts(s.absolute, (const char *const *)s.comp, n);
    split_free(&s);
    return r;
}

char *nl_path_resolve(const char *from_file, const char *rel)
{
    if (rel[0] == '/' || !from_file || !strchr(from_file, '/'))
        return nl_path_clean(rel);
    char *dir = nl_path_dir(from_file);
    if (!dir)
        return NULL;
    size_t a = strlen(dir), b = strlen(rel);
    char *joined = hl_malloc(a + b + 2);
    if (!joined) {
        free(dir);
        return NULL;
    }
    memcpy(joined, dir, a);
    joined[a] = '/';
    memcpy(joined + a + 1, rel, b + 1);
    free(dir);
    char *r = nl_path_clean(joined);
    free(joined);
    return r;
}

/* Make a cleaned absolute copy of p, prefixing the current directory when relative. */
static char *absolute_of(const char *p)
{
    if (p[0] == '/')
        return nl_path_clean(p);
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd))
        return NULL;
    size_t a = strlen(cwd), b = strlen(p);
    char *joined = hl_malloc(a + b + 2);
    if (!joined)
        return NULL;
    memcpy(joined, cwd, a);
    joined[a] = '/';
    memcpy(joined + a + 1, p, b + 1);
    char *r = nl_path_clean(joined);
    free(joined);
    return r;
}

static int has_dotdot(const split_path *s)
{
    return s->n > 0 && strcmp(s->comp[0], "..") == 0;
}

char *nl_path_relative(const char *target, const char *base_dir)
{
    split_path t, b;
    if (!split_clean(target, &t))
        return NULL;
    if (!split_clean(base_dir, &b)) {
        split_free(&t);
        return NULL;
    }
    /* Going up out of a base that itself starts with ".." needs the names of the folders
     * climbed out of, which only the absolute form knows; so does mixing an absolute and a
     * relative path. */
    if (t.absolute != b.absolute || has_dotdot(&b)) {
        split_free(&t);
        split_free(&b);
        char *at = absolute_of(target), *ab = absolute_of(base_dir);
        char *r = NULL;
        if (at && ab)
            r = nl_path_relative(at, ab);
        free(at);
        free(ab);
        return r;
    }
    size_t common = 0;
    while (common < t.n && common < b.n && strcmp(t.comp[common], b.comp[common]) == 0)
        common++;
    char *r;
    if (t.absolute && common == 0 && b.n > 0) {
        r = join_parts(1, (const char *const *)t.comp, t.n);
    } else {
        size_t up = b.n - common, rest = t.n - common;
        const char **parts = hl_malloc((up + rest + 1) * sizeof *parts);
        r = NULL;
        if (parts) {
            for (size_t i = 0; i < up; i++)
                parts[i] = "..";
            for (size_t i = 0; i < rest; i++)
                parts[up + i] = t.comp[common + i];
            r = join_parts(0, parts, up + rest);
            free(parts);
        }
    }
    split_free(&t);
    split_free(&b);
    return r;
}

char *nl_path_stem(const char *p)
{
    const char *base = strrchr(p, '/');
    base = base ? base + 1 : p;
    const char *dot = strrchr(base, '.');
    size_t n = (dot && dot != base) ? (size_t)(dot - base) : strlen(base);
    char *r = hl_malloc(n + 1);
    if (!r)
        return NULL;
    memcpy(r, base, n);
    r[n] = '\0';
    return r;
}
