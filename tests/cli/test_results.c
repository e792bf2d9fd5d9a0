/* Tests of the CLI's result helpers (tools/results.h): exact number formatting for JSON,
 * per-variable statistics, and atomic output files. The writers themselves are tested
 * end to end through the executable (test_cli.c). */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <float.h>
#include <limits.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hoplite/results.h>
#include "testkit.h"

/* splitmix64: a fixed sequence of 64-bit patterns. */
static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* Every finite double, from random bit patterns over the whole range (subnormals
 * included) and from the kind of values simulations produce, reads back exactly; cJSON's
 * own printer is measured on the same values for comparison. */
static int test_json_number_roundtrip(void)
{
    uint64_t seed = 12345;
    long n = 0, cjson_lossy = 0;
    char buf[40];
    for (long i = 0; i < 400000; i++) {
        double x = i % 2 ? from_bits(next_u64(&seed))
                         : ldexp((double)(next_u64(&seed) >> 11), -53) *
                               pow(10.0, (double)(int)(next_u64(&seed) % 24) - 12.0);
        if (!isfinite(x))
            continue;
        n++;
        hl_json_number(x, buf, sizeof buf);
        char *end = NULL;
        double y = strtod(buf, &end);
        if (y != x || *end != '\0' || strlen(buf) > 24) {
            fprintf(stderr, "%.17g printed as %s\n", x, buf);
            return 1;
        }
        /* The text is valid JSON for cJSON's parser too, with the same value. */
        if (i % 64 == 0) {
            cJSON *j = cJSON_Parse(buf);
            ENSURE(j && cJSON_IsNumber(j) && j->valuedouble == x);
            cJSON_Delete(j);
            cJSON *c = cJSON_CreateNumber(x);
            char *t = cJSON_PrintUnformatted(c);
            ENSURE(t);
            cjson_lossy += strtod(t, NULL) != x;
            cJSON_free(t);
            cJSON_Delete(c);
        }
    }
    fprintf(stderr, "%ld doubles exact; cJSON's printer lost %ld of %ld sampled\n", n,
            cjson_lossy, 400000L / 64);
    static const double special[] = {0.0,     -0.0,    1.0,     -1.0,          0.1,
                                     1.0 / 3, 1e-10,   2e-10,   100000.0,      1e300,
                                     DBL_MAX, DBL_MIN, -DBL_MAX, 4.9406564584124654e-324};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) {
        hl_json_number(special[i], buf, sizeof buf);
        ENSURE(strtod(buf, NULL) == special[i]);
        ENSURE(signbit(strtod(buf, NULL)) == signbit(special[i]));
    }
    /* The shortest form is used where it is exact. */
    ENSURE(strcmp(hl_json_number(0.1, buf, sizeof buf), "0.1") == 0);
    ENSURE(strcmp(hl_json_number(1e-10, buf, sizeof buf), "1e-10") == 0);
    ENSURE(strcmp(hl_json_number(100000.0, buf, sizeof buf), "100000") == 0);
    ENSURE(strcmp(hl_json_number(0.1 + 0.2, buf, sizeof buf), "0.30000000000000004") == 0);
    return 0;
}

static int test_json_number_nonfinite(void)
{
    char buf[40];
    ENSURE(strcmp(hl_json_number(NAN, buf, sizeof buf), "null") == 0);
    ENSURE(strcmp(hl_json_number(HUGE_VAL, buf, sizeof buf), "null") == 0);
    ENSURE(strcmp(hl_json_number(-HUGE_VAL, buf, sizeof buf), "null") == 0);
    return 0;
}

static int test_stats(void)
{
    const double v[] = {1.0, NAN, 3.0, -2.0, HUGE_VAL};
    hl_var_stats s = hl_stats_compute(v, 5);
    ENSURE(s.min == -2.0);
    ENSURE(s.max == 3.0);
    ENSURE_NEAR(s.mean, 2.0 / 3.0, 1e-15);
    ENSURE(isinf(s.final) && s.final > 0);
    ENSURE(s.nonfinite == 2);

    const double w[] = {5.0, 4.0, 7.0};
    s = hl_stats_compute(w, 3);
    ENSURE(s.min == 4.0 && s.max == 7.0 && s.final == 7.0 && s.mean == 16.0 / 3.0);
    ENSURE(s.nonfinite == 0);

    s = hl_stats_compute(w, 0);
    ENSURE(isnan(s.min) && isnan(s.max) && isnan(s.final) && isnan(s.mean));

    const double x[] = {NAN, NAN};
    s = hl_stats_compute(x, 2);
    ENSURE(isnan(s.min) && isnan(s.max) && isnan(s.mean) && isnan(s.final));
    ENSURE(s.nonfinite == 2);
    return 0;
}

/* ----------------------------------------------------------- atomic files ---- */

typedef struct tmpdir {
    char path[PATH_MAX];
} tmpdir;

static int make_dir(tmpdir *t)
{
    const char *base = getenv("TMPDIR");
    snprintf(t->path, sizeof t->path, "%s/hoplite-results-XXXXXX", base && *base ? base : "/tmp");
    return mkdtemp(t->path) != NULL;
}

static int count_entries(const char *dir)
{
    int n = 0;
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = calloc(1, 4096);
    if (buf)
        (void)fread(buf, 1, 4095, f);
    fclose(f);
    return buf;
}

static int test_out_commit(void)
{
    tmpdir t;
    ENSURE(make_dir(&t));
    char path[PATH_MAX + 32], tmp[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/out.json", t.path);
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    hl_diag *d = hl_diag_create();
    hl_out_file o;
    ENSURE_OK(hl_out_open(&o, path, NULL, d), d);
    fputs("new content\n", o.f);
    /* While writing, only the temporary file exists, next to the final one. */
    ENSURE(access(path, F_OK) != 0);
    ENSURE(access(tmp, F_OK) == 0);
    ENSURE_OK(hl_out_commit(&o, d), d);
    ENSURE(access(tmp, F_OK) != 0);
    char *text = read_all(path);
    ENSURE(text && strcmp(text, "new content\n") == 0);
    free(text);
    ENSURE(count_entries(t.path) == 1);
    ENSURE(o.f == NULL && o.path == NULL && o.tmp == NULL);
    unlink(path);
    rmdir(t.path);
    hl_diag_destroy(d);
    return 0;
}

static int test_out_abort_keeps_old(void)
{
    tmpdir t;
    ENSURE(make_dir(&t));
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/out.csv", t.path);
    FILE *f = fopen(path, "w");
    ENSURE(f);
    fputs("old\n", f);
    fclose(f);
    hl_diag *d = hl_diag_create();
    hl_out_file o;
    ENSURE_OK(hl_out_open(&o, path, NULL, d), d);
    fputs("half a fil", o.f);
    hl_out_abort(&o);
    char *text = read_all(path);
    ENSURE(text && strcmp(text, "old\n") == 0);
    free(text);
    ENSURE(count_entries(t.path) == 1);
    /* Aborting a released struct is harmless. */
    hl_out_abort(&o);
    unlink(path);
    rmdir(t.path);
    hl_diag_destroy(d);
    return 0;
}

static int test_out_unwritable(void)
{
    tmpdir t;
    ENSURE(make_dir(&t));
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/missing/out.json", t.path);
    hl_diag *d = hl_diag_create();
    hl_out_file o;
    ENSURE(hl_out_open(&o, path, NULL, d) == HL_ERR_WRITE);
    ENSURE(hl_diag_errors(d) == 1);
    ENSURE(tk_diag_has(d, "missing/out.json"));
    ENSURE(o.f == NULL);
    ENSURE(count_entries(t.path) == 0);
    rmdir(t.path);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"json_number_roundtrip", test_json_number_roundtrip},
    {"json_number_nonfinite", test_json_number_nonfinite},
    {"stats", test_stats},
    {"out_commit", test_out_commit},
    {"out_abort_keeps_old", test_out_abort_keeps_old},
    {"out_unwritable", test_out_unwritable},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
