/* hoplite tests — the job layer's run (hoplite/job.h, hl_job_run), through libhoplite:
 * stepping in chunks gives the results of one hl_model_run bit for bit, the progress
 * function is called every chunk (of about 10 ms of the model's time), and asking it to
 * stop keeps the samples so far, marked incomplete; a netlist's text loads as its file does,
 * and one load's settings, overrides and logs (hl_job_load_with) replace the job's. */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <hoplite/files.h>

#include <hoplite/job.h>

#include "testkit.h"

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct watch {
    long calls;
    long last_done;
    double last_cpu, worst_cpu; /* s of CPU time between two calls, the largest */
    int monotonic;
    long stop_after; /* calls; 0: never stop */
} watch;

static int on_progress(void *ctx, const hl_progress *p)
{
    watch *w = ctx;
    double now = cpu_seconds();
    if (w->calls > 0 && now - w->last_cpu > w->worst_cpu)
        w->worst_cpu = now - w->last_cpu;
    w->last_cpu = now;
    w->monotonic &= p->steps_done > w->last_done && p->steps_done <= p->steps_total;
    w->last_done = p->steps_done;
    w->calls++;
    return w->stop_after > 0 && w->calls >= w->stop_after;
}

static hl_job *job_for(const char *model, hl_diag *d)
{
    hl_job_opts o = hl_job_opts_default();
    o.model = model;
    hl_job *j = NULL;
    return hl_job_create(&o, d, &j) == HL_OK ? j : NULL;
}

static int same_results(const char *model)
{
    hl_diag *d = hl_diag_create();
    hl_job *job = job_for(model, d);
    ENSURE(job != NULL);
    hl_model *a = NULL, *b = NULL;
    ENSURE_OK(hl_job_load(job, NULL, 0, d, &a, NULL), d);
    ENSURE_OK(hl_job_init(job, a), d);
    ENSURE_OK(hl_model_run(a), d);
    ENSURE_OK(hl_job_load(job, NULL, 0, d, &b, NULL), d);
    ENSURE_OK(hl_job_init(job, b), d);
    watch w = {0, 0, cpu_seconds(), 0.0, 1, 0};
    ENSURE_OK(hl_job_run(b, on_progress, &w), d);
    ENSURE(hl_model_complete(a) && hl_model_complete(b));
    ENSURE(hl_results_hash(a) == hl_results_hash(b));
    ENSURE(w.calls >= 2 && w.monotonic && w.last_done == hl_model_steps_total(b));
    /* a chunk is about 10 ms of wall time: far under 50 ms of CPU between two calls */
    ENSURE(w.worst_cpu < 0.05);
    fprintf(stderr, "%s: %ld steps in %ld chunks, at most %.1f ms of CPU between two "
            "calls; results as one hl_model_run\n",
            model, hl_model_steps_total(b), w.calls, 1e3 * w.worst_cpu);
    hl_model_destroy(a);
    hl_model_destroy(b);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return 0;
}

static int test_chunks_identical(void)
{
    ENSURE(same_results(EXAMPLES_DIR "/step-response/model.xml") == 0);
    ENSURE(same_results(SHARED_DIR "/position-servo/model.hmf") == 0);
    ENSURE(same_results(SHARED_DIR "/load-sensing-system/model.hmf") == 0);
    return 0;
}

static int test_stop(void)
{
    hl_diag *d = hl_diag_create();
    hl_job *job = job_for(SHARED_DIR "/load-sensing-system/model.hmf", d);
    ENSURE(job != NULL);
    hl_model *m = NULL;
    ENSURE_OK(hl_job_load(job, NULL, 0, d, &m, NULL), d);
    ENSURE_OK(hl_job_init(job, m), d);
    watch w = {0, 0, cpu_seconds(), 0.0, 1, 3};
    ENSURE(hl_job_run(m, on_progress, &w) == HL_ERR_STOPPED);
    ENSURE(w.calls == 3 && !hl_model_complete(m));
    ENSURE(hl_model_steps_done(m) > 0 && hl_model_steps_done(m) < hl_model_steps_total(m));
    ENSURE(hl_results_nsamples(m) > 0 && hl_results_nsamples(m) < hl_results_nslots(m));
    ENSURE(tk_diag_has(d, "the run was stopped after"));
    /* the model is finished: no more stepping */
    ENSURE(hl_job_run(m, NULL, NULL) != HL_OK);
    hl_model_destroy(m);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return 0;
}

/* The step response from its text gives the results of the file; hl_job_load_with's
 * settings, overrides and logs replace the job's for that load only. */
static int test_load_with(void)
{
    const char *path = EXAMPLES_DIR "/step-response/model.xml";
    char *text = NULL;
    size_t len = 0;
    hl_file_error err;
    ENSURE(hl_file_read(path, 1u << 20, &text, &len, &err) == HL_OK);
    hl_diag *d = hl_diag_create();
    hl_job *file_job = job_for(path, d);
    hl_job_opts o = hl_job_opts_default();
    o.model = "step-response text";
    o.model_text = text;
    o.model_text_len = len;
    o.has_stop = 1;
    o.stop = 0.3;
    hl_job *text_job = NULL;
    ENSURE_OK(hl_job_create(&o, d, &text_job), d);
    free(text); /* the job keeps its copy */

    hl_job_load_opts lo = hl_job_load_opts_default();
    lo.has_stop = 1;
    lo.stop = 0.6; /* the file's own: replaces the text job's 0.3 */
    hl_model *a = NULL, *b = NULL, *c = NULL;
    ENSURE_OK(hl_job_load(file_job, NULL, 0, d, &a, NULL), d);
    ENSURE_OK(hl_job_load_with(text_job, &lo, d, &b, NULL), d);
    ENSURE_OK(hl_job_init(file_job, a), d);
    ENSURE_OK(hl_job_init(text_job, b), d);
    ENSURE_OK(hl_job_run(a, NULL, NULL), d);
    ENSURE_OK(hl_job_run(b, NULL, NULL), d);
    ENSURE(hl_results_nsamples(a) == 601 && hl_results_hash(a) == hl_results_hash(b));

    /* another load of the same job: the job's stop again, and this load's own changes */
    hl_override ov = {"kc", "2e-11", hl_where_file("test", 0)};
    const char *logs[] = {"gauge.out"};
    lo = hl_job_load_opts_default();
    lo.overrides = &ov;
    lo.noverrides = 1;
    lo.has_samples = 1;
    lo.samples = 31;
    lo.logs = logs;
    lo.nlogs = 1;
    ENSURE_OK(hl_job_load_with(text_job, &lo, d, &c, NULL), d);
    ENSURE_OK(hl_job_init(text_job, c), d);
    ENSURE_OK(hl_job_run(c, NULL, NULL), d);
    ENSURE(hl_model_settings_c(c)->stop == 0.3 && hl_results_nsamples(c) == 31);
    ENSURE(hl_results_nvars(c) == 1 && strcmp(hl_results_name(c, 0), "gauge.out") == 0);
    long k = -1;
    for (size_t i = 0; i < hl_model_nparams(c); i++)
        if (strcmp(hl_model_param_name(c, i), "orifice.Kc") == 0)
            k = (long)i;
    ENSURE(k >= 0 && hl_model_param_value(c, (size_t)k) == 2e-11);
    /* a bad netlist text: the messages name the text */
    hl_model_destroy(a);
    hl_model_destroy(b);
    hl_model_destroy(c);
    hl_job_destroy(text_job);
    o = hl_job_opts_default();
    o.model = "my text";
    o.model_text = "<model name='x'><component type='no.such' name='a'/></model>";
    o.model_text_len = strlen(o.model_text);
    ENSURE_OK(hl_job_create(&o, d, &text_job), d);
    hl_diag_clear(d);
    ENSURE(hl_job_load(text_job, NULL, 0, d, &a, NULL) == HL_ERR_UNKNOWN_TYPE && a == NULL);
    ENSURE(hl_diag_count(d) > 0 && strcmp(hl_diag_get(d, 0)->file, "my text") == 0 &&
           hl_diag_get(d, 0)->line == 1);
    hl_job_destroy(text_job);
    hl_job_destroy(file_job);
    hl_diag_destroy(d);
    return 0;
}

static const tk_test tests[] = {
    {"load_with", test_load_with},
    {"chunks_identical", test_chunks_identical},
    {"stop", test_stop},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
