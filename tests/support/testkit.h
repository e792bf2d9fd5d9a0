/* hoplite tests — tiny assertion macros and model-building helpers.
 *
 * A test program holds several test functions; main() runs the one named by argv[1] (so
 * meson registers each as its own test) or all of them. ENSURE fails the current test and
 * returns from it. Use:
 *
 *   static int test_foo(void) { ENSURE(1 + 1 == 2); ENSURE_NEAR(x, 1.0, 1e-9); return 0; }
 *   static const tk_test tests[] = {{"foo", test_foo}, {NULL, NULL}};
 *   int main(int argc, char **argv) { return tk_main(argc, argv, tests); }
 */
#ifndef HOPLITE_TESTKIT_H
#define HOPLITE_TESTKIT_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <hoplite/hoplite.h>

typedef struct tk_test {
    const char *name;
    int (*fn)(void);
} tk_test;

#define ENSURE(cond)                                                                       \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            fprintf(stderr, "%s:%d: ENSURE(%s) failed\n", __FILE__, __LINE__, #cond);      \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

/* |a - b| <= tol */
#define ENSURE_NEAR(a, b, tol)                                                             \
    do {                                                                                   \
        double tk_a_ = (a), tk_b_ = (b), tk_t_ = (tol);                                    \
        if (!(fabs(tk_a_ - tk_b_) <= tk_t_)) {                                             \
            fprintf(stderr, "%s:%d: %s = %.17g, expected %.17g (tol %g)\n", __FILE__,      \
                    __LINE__, #a, tk_a_, tk_b_, tk_t_);                                    \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

/* |a/b - 1| <= rel */
#define ENSURE_REL(a, b, rel)                                                              \
    do {                                                                                   \
        double tk_a_ = (a), tk_b_ = (b), tk_r_ = (rel);                                    \
        if (!(fabs(tk_a_ - tk_b_) <= tk_r_ * fabs(tk_b_))) {                               \
            fprintf(stderr, "%s:%d: %s = %.17g, expected %.17g (rel %g)\n", __FILE__,      \
                    __LINE__, #a, tk_a_, tk_b_, tk_r_);                                    \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

/* Status check that prints the diag list on failure. */
#define ENSURE_OK(expr, diag)                                                              \
    do {                                                                                   \
        hl_status tk_s_ = (expr);                                                          \
        if (tk_s_ != HL_OK) {                                                              \
            fprintf(stderr, "%s:%d: %s -> %s\n", __FILE__, __LINE__, #expr,                \
                    hl_status_name(tk_s_));                                                \
            tk_print_diag(diag);                                                           \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

static inline void tk_print_diag(const hl_diag *d)
{
    if (!d)
        return;
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[1024];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        fprintf(stderr, "  %s\n", buf);
    }
}

/* 1 if any message in d contains `needle`. */
static inline int tk_diag_has(const hl_diag *d, const char *needle)
{
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        char buf[2048];
        hl_msg_format(hl_diag_get(d, i), buf, sizeof buf);
        if (strstr(buf, needle))
            return 1;
    }
    return 0;
}

static inline int tk_main(int argc, char **argv, const tk_test *tests)
{
    int failed = 0, ran = 0;
    for (const tk_test *t = tests; t->name; t++) {
        if (argc > 1 && strcmp(argv[1], t->name) != 0)
            continue;
        ran++;
        int r = t->fn();
        fprintf(stderr, "%s %s\n", r ? "FAIL" : "ok  ", t->name);
        failed += r != 0;
    }
    if (ran == 0) {
        fprintf(stderr, "no test named %s\n", argc > 1 ? argv[1] : "(none)");
        return 2;
    }
    return failed ? 1 : 0;
}

#endif
