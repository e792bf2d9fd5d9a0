/* hoplite tests — bad input through the library (libhoplite.so, hoplite/job.h) gets the
 * same diagnostics as through the command line, returned to the caller and never printed.
 *
 * For each bad model (tests/cli/models/bad_*.xml, tests/netlist/models/bad_*.xml, a
 * Hopsan model that is not one, a bad --set), the job is made, loaded and checked in this
 * process with its standard output and error redirected to files; then `hoplite check`
 * runs the same model. The messages the library returned, formatted by hl_msg_format, must
 * be the lines the program printed on its standard error (file:line, component, text), in
 * the same order, with the same exit class; and the library must have written nothing.
 */
#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hoplite/job.h>

#include "testkit.h"

static char *slurp_fd(int fd)
{
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    lseek(fd, 0, SEEK_SET);
    for (ssize_t r; buf && (r = read(fd, buf + n, cap - n - 1)) > 0;) {
        n += (size_t)r;
        if (n + 1 == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                return NULL;
            }
            buf = nb;
        }
    }
    if (buf)
        buf[n] = '\0';
    return buf;
}

/* `hoplite check MODEL`, or with an override `hoplite run MODEL --set S -o /dev/null`: its
 * standard error and exit code. */
static char *cli_check(const char *model, const char *set, int *code)
{
    char tmpl[] = "/tmp/hoplite-apidiag-XXXXXX";
    int fd = mkstemp(tmpl);
    if (fd < 0)
        return NULL;
    unlink(tmpl);
    pid_t pid = fork();
    if (pid == 0) {
        dup2(fd, 2);
        int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        const char *exe = getenv("HOPLITE_EXE");
        if (set)
            execl(exe, exe, "run", model, "--set", set, "-o", "/dev/null", (char *)NULL);
        else
            execl(exe, exe, "check", model, (char *)NULL);
        _exit(127);
    }
    int ws = 0;
    waitpid(pid, &ws, 0);
    *code = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
    char *out = slurp_fd(fd);
    close(fd);
    return out;
}

/* The same through the library (load and check, or load and init with an override), with
 * fds 1 and 2 captured: the messages as the program
 * prints them, one per line; *printed gets what the library wrote itself (nothing). */
static char *api_check(const char *model, const char *set, int *code, char **printed)
{
    char tmpl[] = "/tmp/hoplite-apidiag-XXXXXX";
    int fd = mkstemp(tmpl);
    unlink(tmpl);
    fflush(stdout);
    fflush(stderr);
    int save1 = dup(1), save2 = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);

    hl_diag *d = hl_diag_create();
    hl_job_opts o = hl_job_opts_default();
    o.model = model;
    char src[512];
    snprintf(src, sizeof src, "--set %s", set ? set : "");
    hl_override ov = {NULL, set, hl_where_file(src, 0)};
    o.overrides = &ov;
    o.noverrides = set ? 1 : 0;
    hl_job *job = NULL;
    hl_model *m = NULL;
    hl_status s = hl_job_create(&o, d, &job);
    if (s == HL_OK)
        s = hl_job_load(job, NULL, 0, d, &m, NULL);
    if (s == HL_OK)
        s = set ? hl_job_init(job, m) : hl_job_check(job, m);

    fflush(stdout);
    fflush(stderr);
    dup2(save1, 1);
    dup2(save2, 2);
    close(save1);
    close(save2);
    *printed = slurp_fd(fd);
    close(fd);
    int ec = hl_status_exit_code(s);
    *code = s != HL_OK && ec == 0 ? 1 : ec;
    size_t cap = 1, n = 0;
    for (size_t i = 0; i < hl_diag_count(d); i++)
        cap += (size_t)hl_msg_format(hl_diag_get(d, i), NULL, 0) + 1;
    char *lines = malloc(cap);
    lines[0] = '\0';
    for (size_t i = 0; i < hl_diag_count(d); i++) {
        n += (size_t)hl_msg_format(hl_diag_get(d, i), lines + n, cap - n);
        lines[n++] = '\n';
        lines[n] = '\0';
    }
    if (m)
        hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return lines;
}

/* One model: same lines, same exit class, nothing printed; messages point at a file. */
static int same(const char *model, const char *set, size_t *with_line)
{
    int cli_code = -1, api_code = -1;
    char *printed = NULL;
    char *cli = cli_check(model, set, &cli_code);
    char *api = api_check(model, set, &api_code, &printed);
    int ok = cli && api && printed;
    if (ok && strcmp(cli, api) != 0) {
        fprintf(stderr, "%s: the program printed\n%s--- the library returned\n%s", model, cli,
                api);
        ok = 0;
    }
    if (ok && cli_code != api_code) {
        fprintf(stderr, "%s: exit %d from the program, class %d from the library\n", model,
                cli_code, api_code);
        ok = 0;
    }
    if (ok && (cli_code == 0 || !*api)) {
        fprintf(stderr, "%s: not a bad model (exit %d, messages '%s')\n", model, cli_code, api);
        ok = 0;
    }
    if (ok && *printed) {
        fprintf(stderr, "%s: the library printed '%s'\n", model, printed);
        ok = 0;
    }
    /* file:line of the netlist (or the --set) in the first message */
    if (ok) {
        const char *base = strrchr(model, '/') ? strrchr(model, '/') + 1 : model;
        const char *colon = strchr(api, ':');
        if (strstr(api, base) || strstr(api, "--set "))
            *with_line += colon && colon[1] >= '0' && colon[1] <= '9';
        else {
            fprintf(stderr, "%s: no message names the file: %s\n", model, api);
            ok = 0;
        }
    }
    free(cli);
    free(api);
    free(printed);
    return ok;
}

static int test_same_diagnostics(void)
{
    static const char *const dirs[] = {CLI_MODELS, NETLIST_MODELS};
    size_t n = 0, with_line = 0;
    for (int k = 0; k < 2; k++) {
        DIR *dd = opendir(dirs[k]);
        ENSURE(dd != NULL);
        for (struct dirent *e; (e = readdir(dd)) != NULL;) {
            if (strncmp(e->d_name, "bad_", 4) != 0)
                continue;
            char path[1024];
            snprintf(path, sizeof path, "%s/%s", dirs[k], e->d_name);
            ENSURE(same(path, NULL, &with_line));
            n++;
        }
        closedir(dd);
    }
    /* an override that does not apply, and a file that is not a Hopsan model */
    char path[1024];
    snprintf(path, sizeof path, "%s/flow_volume.xml", CLI_MODELS);
    ENSURE(same(path, "no_such_param=3", &with_line));
    ENSURE(same(path, "orifice.Kc=abc", &with_line));
    char hmf[] = "/tmp/hoplite-apidiag-XXXXXX.hmf";
    int fd = mkstemps(hmf, 4);
    ENSURE(fd >= 0);
    ENSURE(write(fd, "<model/>\n", 9) == 9);
    close(fd);
    ENSURE(same(hmf, NULL, &with_line));
    unlink(hmf);
    n += 3;
    fprintf(stderr, "%zu bad inputs: the same messages through the library as through the "
            "program (%zu with a line number), none printed\n", n, with_line);
    ENSURE(n > 20 && with_line > 15);
    return 0;
}

static const tk_test tests[] = {
    {"same_diagnostics", test_same_diagnostics},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
