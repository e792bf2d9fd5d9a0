/* hoplite tests — separate models on separate threads at the same time, through the
 * library (libhoplite.so, hoplite/job.h): each thread has its own job (registry, unit
 * system) and model, and the results must be bit-identical to the same models run one
 * after the other. The models are chosen to touch what is shared in the process: a netlist
 * with units (UDUNITS-2, serialised by the kernel's lock), the telehandler's planar
 * mechanism (SUNDIALS CVODE, a SUNContext per model), a Hopsan model (libxml2, initialised
 * once) with a kernel thread pool of its own. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/job.h>

#include "testkit.h"

typedef struct job_case {
    const char *model;
    double stop;      /* s, 0: the model's own */
    int threads;      /* the model's kernel threads */
    int reps;         /* runs in a row */
    unsigned long long hash[4];
    int ok;
    char error[512];
} job_case;

static void *run_case(void *arg)
{
    job_case *c = arg;
    hl_diag *d = hl_diag_create();
    hl_job_opts o = hl_job_opts_default();
    o.model = c->model;
    o.has_stop = c->stop > 0;
    o.stop = c->stop;
    o.run.threads = c->threads;
    o.run.exact_threads = c->threads > 1;
    hl_job *job = NULL;
    c->ok = d && hl_job_create(&o, d, &job) == HL_OK;
    for (int r = 0; c->ok && r < c->reps; r++) {
        hl_model *m = NULL;
        c->ok = hl_job_load(job, NULL, 0, d, &m, NULL) == HL_OK && hl_job_init(job, m) == HL_OK &&
                hl_job_run(m, NULL, NULL) == HL_OK && hl_model_complete(m);
        if (c->ok)
            c->hash[r] = hl_results_hash(m);
        hl_model_destroy(m);
    }
    if (!c->ok && d && hl_diag_count(d))
        hl_msg_format(hl_diag_get(d, hl_diag_count(d) - 1), c->error, sizeof c->error);
    hl_job_destroy(job);
    hl_diag_destroy(d);
    return NULL;
}

static int test_two_models_at_once(void)
{
    job_case serial[3] = {
        {EXAMPLES_DIR "/step-response/model.xml", 0, 1, 3, {0}, 0, ""},
        {EXAMPLES_DIR "/telehandler/model.xml", 1.0, 1, 2, {0}, 0, ""},
        {SHARED_DIR "/position-servo/model.hmf", 0, 2, 2, {0}, 0, ""},
    };
    job_case par[3];
    memcpy(par, serial, sizeof par);
    for (int i = 0; i < 3; i++) {
        run_case(&serial[i]);
        if (!serial[i].ok)
            fprintf(stderr, "%s: %s\n", serial[i].model, serial[i].error);
        ENSURE(serial[i].ok);
        for (int r = 1; r < serial[i].reps; r++)
            ENSURE(serial[i].hash[r] == serial[i].hash[0]);
    }
    /* the same three at once, twice over (different interleavings) */
    for (int round = 0; round < 2; round++) {
        pthread_t th[3];
        for (int i = 0; i < 3; i++) {
            memset(par[i].hash, 0, sizeof par[i].hash);
            ENSURE(pthread_create(&th[i], NULL, run_case, &par[i]) == 0);
        }
        for (int i = 0; i < 3; i++)
            pthread_join(th[i], NULL);
        for (int i = 0; i < 3; i++) {
            if (!par[i].ok)
                fprintf(stderr, "%s: %s\n", par[i].model, par[i].error);
            ENSURE(par[i].ok);
            for (int r = 0; r < par[i].reps; r++)
                if (par[i].hash[r] != serial[i].hash[0]) {
                    fprintf(stderr, "%s: run %d on a thread %016llx, alone %016llx\n",
                            par[i].model, r, par[i].hash[r], serial[i].hash[0]);
                    return 1;
                }
        }
    }
    for (int i = 0; i < 3; i++)
        fprintf(stderr, "%s: %d runs on a thread, each %016llx as alone\n", serial[i].model,
                2 * serial[i].reps, serial[i].hash[0]);
    return 0;
}

static const tk_test tests[] = {
    {"two_models_at_once", test_two_models_at_once},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
