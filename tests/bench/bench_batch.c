/* Benchmark: `hoplite batch` throughput. A random sweep of N runs (default 200) of a small
 * model (tests/batch/models/charge.xml: five components, 1000 steps of 0.1 ms, 101 samples)
 * is run with --jobs 1 and then with --jobs 2, each into a fresh output folder; prints the
 * runs per second of each and the speed-up. --reps R repeats the pair R times (alternating
 * 1 and 2 jobs, so that a change in the machine's load hits both alike) and reports the
 * median times. --own-settings keeps the model's own <simulation> settings (for
 * examples/step-response: 0.6 s, 601 samples) instead of 0.1 s and 101 samples. The figures include everything a batch does:
 * checking the plan, forking the workers, loading the model in each, writing each run's
 * results and record, and rewriting summary.json.
 *
 *   bench_batch HOPLITE_EXE MODEL.xml [--runs N] [--reps R] [--own-settings]
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run `exe batch plan -o out --jobs J`, messages to errlog; returns the exit code. */
static int run_batch(const char *exe, const char *plan, const char *out, const char *jobs,
                     const char *errlog)
{
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fd = open(errlog, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0 || dup2(fd, 2) < 0)
            _exit(126);
        execl(exe, exe, "batch", plan, "-o", out, "--jobs", jobs, (char *)NULL);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void show_file(const char *path)
{
    FILE *f = fopen(path, "r");
    char line[1024];
    while (f && fgets(line, sizeof line, f))
        fputs(line, stderr);
    if (f)
        fclose(f);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_batch HOPLITE_EXE MODEL.xml [--runs N]\n");
        return 2;
    }
    const char *exe = argv[1];
    /* The plan lives in a temporary folder: name the model absolutely. */
    char *model = realpath(argv[2], NULL);
    if (!model) {
        fprintf(stderr, "bench_batch: %s: %s\n", argv[2], strerror(errno));
        return 2;
    }
    long runs = 200, reps = 1;
    int own = 0;
    for (int i = 3; i < argc; i++)
        if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
            runs = strtol(argv[++i], NULL, 10);
        else if (strcmp(argv[i], "--reps") == 0 && i + 1 < argc)
            reps = strtol(argv[++i], NULL, 10);
        else if (strcmp(argv[i], "--own-settings") == 0)
            own = 1;
    if (runs < 1 || reps < 1 || reps > 99) {
        fprintf(stderr, "bench_batch: --runs must be >= 1, --reps from 1 to 99\n");
        return 2;
    }
    const char *tmp = getenv("TMPDIR");
    char dir[512];
    snprintf(dir, sizeof dir, "%s/hoplite-bench-batch-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    if (!mkdtemp(dir)) {
        perror("bench_batch: mkdtemp");
        return 1;
    }
    char plan[600], errlog[600];
    snprintf(plan, sizeof plan, "%s/plan.json", dir);
    snprintf(errlog, sizeof errlog, "%s/stderr.txt", dir);
    FILE *f = fopen(plan, "w");
    if (!f) {
        perror("bench_batch: plan");
        return 1;
    }
    fprintf(f,
            "{\"model\": \"%s\",%s\n"
            " \"sweeps\": [{\"name\": \"r\", \"samples\": %ld, \"seed\": 1, \"random\": {\n"
            "   \"kc\": {\"min\": 1e-11, \"max\": 4e-11},\n"
            "   \"volume\": {\"min\": 0.5, \"max\": 2, \"unit\": \"L\"}}}],\n"
            " \"metrics\": [{\"var\": \"gauge.out\", \"stat\": \"max\"}]}\n",
            model, own ? "" : " \"settings\": {\"stop\": 0.1, \"samples\": 101},", runs);
    if (fclose(f) != 0) {
        perror("bench_batch: plan");
        return 1;
    }
    static const char *const jobs[2] = {"1", "2"};
    double rate[2] = {0, 0}, times[2][99];
    int failed = 0;
    for (long r = 0; r < reps && !failed; r++)
        for (int k = 0; k < 2; k++) {
            char out[600], cmd[700];
            snprintf(out, sizeof out, "%s/jobs%s", dir, jobs[k]);
            snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
            if (system(cmd) != 0)
                fprintf(stderr, "bench_batch: could not remove %s\n", out);
            double t0 = now_s();
            int code = run_batch(exe, plan, out, jobs[k], errlog);
            times[k][r] = now_s() - t0;
            if (code != 0) {
                fprintf(stderr, "bench_batch: --jobs %s exited with %d:\n", jobs[k], code);
                show_file(errlog);
                failed = 1;
                break;
            }
        }
    for (int k = 0; k < 2 && !failed; k++) {
        qsort(times[k], (size_t)reps, sizeof times[k][0], cmp_double);
        double el = reps % 2 ? times[k][reps / 2]
                             : 0.5 * (times[k][reps / 2 - 1] + times[k][reps / 2]);
        rate[k] = (double)runs / el;
        printf("batch of %ld runs, --jobs %s: %.3f s, %.1f runs/s (median of %ld)\n", runs,
               jobs[k], el, rate[k], reps);
    }
    if (!failed)
        printf("speed-up --jobs 2 / --jobs 1: %.2f\n", rate[1] / rate[0]);
    /* Leave no output behind: the folders hold runs x (results + record) files. */
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "bench_batch: could not remove %s\n", dir);
    free(model);
    return failed;
}
