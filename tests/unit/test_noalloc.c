/* hoplite test: stepping never allocates (ARCHITECTURE §2, "Memory").
 *
 * The test is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc, so every
 * allocation made by hoplite's own code (the kernel, the components and this test, all
 * linked statically) passes through the counters below. A model using sources, orifices,
 * volumes, a mass on a spring, sensors, signal blocks, a table, a subsystem with a finer
 * step and two threads is initialised; then the counters are armed and the model runs to
 * its end, logging samples on the way. Not a single allocation may happen.
 */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "fixture.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t s);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t s);
void *__wrap_realloc(void *p, size_t n);

static volatile int armed;
static volatile long allocations;

void *__wrap_malloc(size_t n)
{
    if (armed)
        allocations++;
    return __real_malloc(n);
}

void *__wrap_calloc(size_t n, size_t s)
{
    if (armed)
        allocations++;
    return __real_calloc(n, s);
}

void *__wrap_realloc(void *p, size_t n)
{
    if (armed)
        allocations++;
    return __real_realloc(p, n);
}

static int build(fx *f, const char *csv)
{
    hl_def_system *root = hl_model_root(f->m);
    /* hydraulics: step -> gain -> pressure source -> orifice -> volume -> orifice -> tank */
    fx_addn(f, "signal.step", "cmd");
    fx_setn(f, "cmd", "y_A", "50 bar");
    fx_setn(f, "cmd", "t_step", "0.01");
    fx_addn(f, "signal.gain", "amp");
    fx_setn(f, "amp", "k", "2");
    fx_addn(f, "hydraulic.pressure_source", "src");
    fx_addn(f, "hydraulic.laminar_orifice", "o1");
    fx_addn(f, "hydraulic.volume", "v1");
    fx_addn(f, "hydraulic.turbulent_orifice", "o2");
    fx_setn(f, "o2", "A", "1e-6");
    fx_addn(f, "hydraulic.tank", "tank");
    fx_addn(f, "hydraulic.pressure_sensor", "gauge");
    fx_con(f, "cmd.out", "amp.in");
    fx_con(f, "amp.out", "src.p");
    fx_con(f, "src.P1", "o1.P1");
    fx_con(f, "o1.P2", "v1.P1");
    fx_con(f, "v1.P2", "o2.P1");
    fx_con(f, "o2.P2", "tank.P1");
    fx_con(f, "gauge.P1", "o1.P2");
    /* mechanics: force from a table -> mass on a spring to a wall */
    fx_addn(f, "signal.table", "trace");
    fx_setn(f, "trace", "file", csv);
    fx_addn(f, "mechanic.force_source", "push");
    fx_addn(f, "mechanic.mass", "body");
    fx_setn(f, "body", "m", "10");
    fx_addn(f, "mechanic.spring", "spr");
    fx_setn(f, "spr", "k", "1e4");
    fx_addn(f, "mechanic.fixed_position", "wall");
    fx_addn(f, "mechanic.position_sensor", "pos");
    fx_addn(f, "signal.integrator", "integ");
    fx_addn(f, "signal.unit_delay", "z");
    fx_con(f, "trace.out", "push.F");
    fx_con(f, "push.P1", "body.P1");
    fx_con(f, "body.P2", "spr.P1");
    fx_con(f, "spr.P2", "wall.P1");
    fx_con(f, "pos.P1", "body.P2");
    fx_con(f, "pos.out", "integ.in");
    fx_con(f, "integ.out", "z.in");
    /* a subsystem with a 4x finer step: a flow source into a multiport volume */
    hl_def_comp *item = NULL;
    if (hl_def_add_subsystem(f->m, root, "sub", NULL, hl_where_none(), &item) != HL_OK)
        return 1;
    item->sub->step = 2.5e-5;
    hl_def_comp *c = NULL;
    hl_def_add_component(f->m, item->sub, "hydraulic.flow_source", "fs", hl_where_none(), &c);
    hl_def_set_param(f->m, c, "q", "1e-6", hl_where_none());
    hl_def_add_component(f->m, item->sub, "hydraulic.volume_multiport", "mv", hl_where_none(), &c);
    hl_def_add_connect(f->m, item->sub, "fs.P1", "mv.P1", hl_where_none());
    fx_sim(f, 0, 0.05, 1e-4, 101);
    return f->st != HL_OK;
}

static int test_no_allocation(void)
{
    char dir[] = "/tmp/hoplite_noalloc_XXXXXX";
    ENSURE(mkdtemp(dir));
    char csv[256];
    snprintf(csv, sizeof csv, "%s/force.csv", dir);
    FILE *fp = fopen(csv, "w");
    ENSURE(fp);
    fputs("time,F\n0,0\n0.02,100\n0.05,-50\n", fp);
    fclose(fp);
    for (int threads = 1; threads <= 2; threads++) {
        fx f;
        if (fx_open(&f, "noalloc"))
            return 1;
        ENSURE(build(&f, csv) == 0);
        hl_run_opts o = hl_run_opts_default();
        o.threads = threads;
        o.exact_threads = 1;
        ENSURE_OK(hl_model_init(f.m, &o), f.d);
        allocations = 0;
        armed = 1;
        hl_status s = hl_model_step(f.m, hl_model_steps_total(f.m));
        armed = 0;
        ENSURE_OK(s, f.d);
        ENSURE(hl_model_complete(f.m));
        ENSURE(hl_results_nsamples(f.m) == 101);
        fprintf(stderr, "%d thread(s): %ld steps, %zu components, %ld allocations while stepping\n",
                threads, hl_model_steps_done(f.m), hl_model_ncomponents(f.m), (long)allocations);
        ENSURE(allocations == 0);
        fx_close(&f);
    }
    /* the counter works: building a model allocates */
    armed = 1;
    allocations = 0;
    fx f;
    if (fx_open(&f, "counter"))
        return 1;
    armed = 0;
    ENSURE(allocations > 0);
    fx_close(&f);
    unlink(csv);
    rmdir(dir);
    return 0;
}

static const tk_test tests[] = {{"no_allocation", test_no_allocation}, {NULL, NULL}};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
