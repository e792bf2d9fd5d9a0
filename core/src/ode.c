/* hoplite — the continuous-state service on SUNDIALS CVODE (include/hoplite/ode.h).
 *
 * One object = one SUNContext + one CVODE memory + one serial N_Vector + one dense matrix
 * and its direct linear solver, all made in hl_ode_create(). CVODE's own messages go to
 * an error handler that copies the text into the object (no printing: library code never
 * prints); hl_ode_advance() then reports it through hl_comp_fail() with the component,
 * the time and CVODE's return-flag name.
 *
 * Stepping: CVodeSetStopTime(t_end) before each CVode(t_end, CV_NORMAL) call, so the
 * integrator never evaluates the right-hand side beyond the step whose held inputs it was
 * given (interpolating back from past t_end would let the next step's inputs act late).
 * CVODE keeps its Nordsieck history and step size across calls; the held inputs change a
 * little each step, which BDF treats as a slightly non-smooth right-hand side. A jump that
 * it must not smooth over is announced by the component with hl_ode_reset().
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <hoplite/ode.h>

#include <hoplite/alloc.h>
#include <hoplite/hoplite.h>

struct hl_ode {
    hl_comp *comp;
    int n;
    hl_ode_rhs_fn rhs;
    void *user;
    SUNContext ctx;
    void *cv;
    N_Vector y;
    N_Vector atol_v; /* NULL when one scalar atol is used */
    SUNMatrix A;
    SUNLinearSolver LS;
    double t;           /* time the state y belongs to, s */
    long nrhs;          /* rhs evaluations (counted here: includes the DQ Jacobian's) */
    int rhs_failed;     /* the user's rhs returned < 0 during the last call */
    char msg[256];      /* CVODE's last error message, filled by the handler */
};

hl_ode_def hl_ode_def_default(void)
{
    hl_ode_def d;
    memset(&d, 0, sizeof d);
    d.rtol = 1e-6;
    d.atol = 1e-8;
    d.h_max = 0.0;
    d.max_steps = 5000;
    return d;
}

static int ode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
    hl_ode *o = ud;
    o->nrhs++;
    int r = o->rhs((double)t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), o->user);
    if (r < 0)
        o->rhs_failed = 1;
    return r;
}

/* CVODE's error handler: keep the text, print nothing. Runs on the caller's thread. */
static void ode_err(int code, const char *module, const char *function, char *msg, void *ud)
{
    hl_ode *o = ud;
    (void)code;
    snprintf(o->msg, sizeof o->msg, "%s in %s: %s", module ? module : "CVODE",
             function ? function : "?", msg ? msg : "");
}

void hl_ode_destroy(hl_ode *o)
{
    if (!o)
        return;
    if (o->cv)
        CVodeFree(&o->cv);
    if (o->LS)
        SUNLinSolFree(o->LS);
    if (o->A)
        SUNMatDestroy(o->A);
    if (o->atol_v)
        N_VDestroy(o->atol_v);
    if (o->y)
        N_VDestroy(o->y);
    if (o->ctx)
        SUNContext_Free(&o->ctx);
    free(o);
}

/* CVODE's name of a return flag ("CV_TOO_MUCH_WORK") copied into buf: the string that
 * CVodeGetReturnFlagName() returns is malloc'd and belongs to the caller. */
static const char *flag_name(long flag, char *buf, size_t n)
{
    char *name = CVodeGetReturnFlagName(flag);
    snprintf(buf, n, "%s", name ? name : "?");
    free(name);
    return buf;
}

/* Fail creation: message, free, status. */
static hl_status create_fail(hl_ode *o, hl_comp *c, hl_status s, const char *what, int flag)
{
    char nm[64];
    if (flag != 0 && o && o->cv)
        (void)hl_comp_fail(c, s, NULL, "continuous-state service: %s failed (%s)%s%s", what,
                           flag_name(flag, nm, sizeof nm), o->msg[0] ? ": " : "", o->msg);
    else
        (void)hl_comp_fail(c, s, NULL, "continuous-state service: %s failed", what);
    hl_ode_destroy(o);
    return s;
}

hl_status hl_ode_create(hl_comp *c, const hl_ode_def *def, double t0, const double *y0,
                        hl_ode **out)
{
    *out = NULL;
    if (!def || def->n < 1 || !def->rhs || !y0)
        return hl_comp_fail(c, HL_ERR_INTERNAL, NULL,
                            "continuous-state service: needs n >= 1 states, a right-hand "
                            "side and a start state");
    if (!(def->rtol > 0.0) || !(def->atol > 0.0) || def->max_steps < 1 || def->h_max < 0.0)
        return hl_comp_fail(c, HL_ERR_RANGE, NULL,
                            "continuous-state service: tolerances must be > 0 (rtol = %g, "
                            "atol = %g), max_steps >= 1, h_max >= 0",
                            def->rtol, def->atol);
    for (int i = 0; i < def->n; i++)
        if (!isfinite(y0[i]))
            return hl_comp_fail(c, HL_ERR_INIT, NULL,
                                "continuous-state service: start state %d is %g", i, y0[i]);
    hl_ode *o = hl_calloc(1, sizeof *o);
    if (!o)
        return hl_comp_fail(c, HL_ERR_NOMEM, NULL, "continuous-state service: out of memory");
    o->comp = c;
    o->n = def->n;
    o->rhs = def->rhs;
    o->user = def->user;
    o->t = t0;
    sunindextype n = (sunindextype)def->n;
    if (SUNContext_Create(NULL, &o->ctx) != 0 || !o->ctx)
        return create_fail(o, c, HL_ERR_NOMEM, "SUNContext_Create", 0);
    o->y = N_VNew_Serial(n, o->ctx);
    if (!o->y)
        return create_fail(o, c, HL_ERR_NOMEM, "N_VNew_Serial", 0);
    memcpy(N_VGetArrayPointer(o->y), y0, (size_t)def->n * sizeof(double));
    o->cv = CVodeCreate(CV_BDF, o->ctx);
    if (!o->cv)
        return create_fail(o, c, HL_ERR_NOMEM, "CVodeCreate", 0);
    int f = CVodeSetErrHandlerFn(o->cv, ode_err, o);
    if (f != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeSetErrHandlerFn", f);
    if ((f = CVodeInit(o->cv, ode_rhs, (sunrealtype)t0, o->y)) != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeInit", f);
    if ((f = CVodeSetUserData(o->cv, o)) != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeSetUserData", f);
    if (def->atol_v) {
        o->atol_v = N_VNew_Serial(n, o->ctx);
        if (!o->atol_v)
            return create_fail(o, c, HL_ERR_NOMEM, "N_VNew_Serial", 0);
        for (int i = 0; i < def->n; i++)
            if (!(def->atol_v[i] > 0.0))
                return create_fail(o, c, HL_ERR_RANGE, "absolute tolerance > 0 check", 0);
        memcpy(N_VGetArrayPointer(o->atol_v), def->atol_v, (size_t)def->n * sizeof(double));
        f = CVodeSVtolerances(o->cv, (sunrealtype)def->rtol, o->atol_v);
    } else {
        f = CVodeSStolerances(o->cv, (sunrealtype)def->rtol, (sunrealtype)def->atol);
    }
    if (f != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "setting the tolerances", f);
    o->A = SUNDenseMatrix(n, n, o->ctx);
    if (!o->A)
        return create_fail(o, c, HL_ERR_NOMEM, "SUNDenseMatrix", 0);
    o->LS = SUNLinSol_Dense(o->y, o->A, o->ctx);
    if (!o->LS)
        return create_fail(o, c, HL_ERR_NOMEM, "SUNLinSol_Dense", 0);
    if ((f = CVodeSetLinearSolver(o->cv, o->LS, o->A)) != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeSetLinearSolver", f);
    if ((f = CVodeSetMaxNumSteps(o->cv, def->max_steps)) != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeSetMaxNumSteps", f);
    if (def->h_max > 0.0 && (f = CVodeSetMaxStep(o->cv, (sunrealtype)def->h_max)) != CV_SUCCESS)
        return create_fail(o, c, HL_ERR_INIT, "CVodeSetMaxStep", f);
    *out = o;
    return HL_OK;
}

hl_status hl_ode_advance(hl_ode *o, double t_end, double *y)
{
    if (!(t_end > o->t))
        return hl_comp_fail(o->comp, HL_ERR_INTERNAL, NULL,
                            "continuous-state service: asked to integrate from t = %.9g s "
                            "to t = %.9g s (not forwards)",
                            o->t, t_end);
    o->msg[0] = '\0';
    o->rhs_failed = 0;
    int f = CVodeSetStopTime(o->cv, (sunrealtype)t_end);
    sunrealtype tret = (sunrealtype)o->t;
    if (f == CV_SUCCESS)
        f = CVode(o->cv, (sunrealtype)t_end, o->y, &tret, CV_NORMAL);
    if (f < 0) {
        hl_status s = f == CV_MEM_NULL || f == CV_ILL_INPUT ? HL_ERR_INTERNAL : HL_ERR_NUMERIC;
        char nm[64];
        return hl_comp_fail(o->comp, s, NULL,
                            "continuous-state service: CVODE failed integrating from t = "
                            "%.9g s to t = %.9g s (%s)%s%s%s",
                            o->t, t_end, flag_name(f, nm, sizeof nm),
                            o->rhs_failed ? "; the component's right-hand side failed" : "",
                            o->msg[0] ? ": " : "", o->msg);
    }
    o->t = t_end;
    const double *yv = N_VGetArrayPointer(o->y);
    for (int i = 0; i < o->n; i++) {
        if (!isfinite(yv[i]))
            return hl_comp_fail(o->comp, HL_ERR_NUMERIC, NULL,
                                "continuous-state service: state %d is %g at t = %.9g s", i,
                                yv[i], t_end);
        y[i] = yv[i];
    }
    return HL_OK;
}

hl_status hl_ode_reset(hl_ode *o, double t, const double *y)
{
    memcpy(N_VGetArrayPointer(o->y), y, (size_t)o->n * sizeof(double));
    o->msg[0] = '\0';
    int f = CVodeReInit(o->cv, (sunrealtype)t, o->y);
    if (f != CV_SUCCESS) {
        char nm[64];
        return hl_comp_fail(o->comp, HL_ERR_INTERNAL, NULL,
                            "continuous-state service: restart at t = %.9g s failed (%s)%s%s",
                            t, flag_name(f, nm, sizeof nm), o->msg[0] ? ": " : "", o->msg);
    }
    o->t = t;
    return HL_OK;
}

double hl_ode_time(const hl_ode *o)
{
    return o->t;
}

const double *hl_ode_state(const hl_ode *o)
{
    return N_VGetArrayPointer(o->y);
}

long hl_ode_nsteps(const hl_ode *o)
{
    long ns = 0;
    if (CVodeGetNumSteps(o->cv, &ns) != CV_SUCCESS)
        return -1;
    return ns;
}

long hl_ode_nrhs(const hl_ode *o)
{
    return o->nrhs;
}
