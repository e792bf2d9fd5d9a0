/* hoplite tests — signal.articulation, the articulated-frame geometry of the forklift
 * example (forklift thesis section 3.2; docs/components/signal.articulation.md).
 *
 * The reference is the forward relation, equation 21, evaluated here:
 *   L1(th)^2 = l^2 + 2 r^2 (1 - cos th) - 2 l r sin th,   L2(th) = L1(-th).
 * Each test feeds constant extensions x = L1(th) - l into blocks, runs one step and compares
 * the block's inverse with the angle that produced the length. Each prints what it saw.
 */
#include <math.h>
#include <stdio.h>

#include "fixture.h"

static const double PI = 3.14159265358979323846;
static const double R = 0.2, LEN = 0.5; /* the example's r and l, m */

static double len1(double r, double l, double th)
{
    return sqrt(l * l + 2.0 * r * r * (1.0 - cos(th)) - 2.0 * l * r * sin(th));
}

/* Adds constant -> articulation pair number k with extension x and radius r. */
static void add_block(fx *f, int k, double x, double r)
{
    char cn[32], an[32], v[64], a[48], b[48];
    snprintf(cn, sizeof cn, "x%d", k);
    snprintf(an, sizeof an, "g%d", k);
    fx_addn(f, "signal.constant", cn);
    snprintf(v, sizeof v, "%.17g", x);
    fx_setn(f, cn, "y", v);
    fx_addn(f, "signal.articulation", an);
    snprintf(v, sizeof v, "%.17g", r);
    fx_setn(f, an, "r", v);
    snprintf(v, sizeof v, "%.17g", LEN);
    fx_setn(f, an, "l", v);
    snprintf(a, sizeof a, "%s.out", cn);
    snprintf(b, sizeof b, "%s.x", an);
    fx_con(f, a, b);
}

/* The blocks need one step: their init computes the outputs, the step logs them. */
static hl_status run_one_step(fx *f)
{
    fx_sim(f, 0.0, 1e-3, 1e-3, 2);
    return fx_run(f);
}

static double out(const fx *f, int k, const char *port)
{
    char n[48];
    snprintf(n, sizeof n, "g%d.%s", k, port);
    const double *v = fx_var(f, n);
    return v ? v[fx_n(f) - 1] : NAN;
}

/* theta from -50 to +50 degrees in 5 degree steps. */
static int test_inverse(void)
{
    enum { N = 21 };
    fx f;
    ENSURE(fx_open(&f, "inverse") == 0);
    for (int k = 0; k < N; k++) {
        double th = (-50.0 + 5.0 * k) * PI / 180.0;
        add_block(&f, k, len1(R, LEN, th) - LEN, R);
    }
    ENSURE_OK(run_one_step(&f), f.d);
    double worst_th = 0.0, worst_l2 = 0.0, worst_d = 0.0;
    for (int k = 0; k < N; k++) {
        double th = (-50.0 + 5.0 * k) * PI / 180.0, h = 1e-6;
        double dref = (len1(R, LEN, th + h) - len1(R, LEN, th - h)) / (2.0 * h);
        double eth = fabs(out(&f, k, "theta") - th);
        double el2 = fabs(out(&f, k, "L2") - len1(R, LEN, -th)) / len1(R, LEN, -th);
        double ed = fabs(out(&f, k, "dL1") - dref) / fabs(dref);
        ENSURE(eth <= 1e-12);
        ENSURE(el2 <= 1e-12);
        ENSURE(ed <= 1e-6);
        worst_th = fmax(worst_th, eth);
        worst_l2 = fmax(worst_l2, el2);
        worst_d = fmax(worst_d, ed);
    }
    fprintf(stderr,
            "inverse: 21 angles -50..50 deg: |theta error| <= %.3g rad, L2 rel %.3g, dL1 rel "
            "%.3g; L1(-50) = %.4f m, L1(+50) = %.4f m\n",
            worst_th, worst_l2, worst_d, len1(R, LEN, -50.0 * PI / 180.0),
            len1(R, LEN, 50.0 * PI / 180.0));
    fx_close(&f);
    return 0;
}

/* Volume per degree near zero angle: A*|dL1/dth| = A*r; 50 mm wider anchors: (r+0.05)/r. */
static int test_zero_slope(void)
{
    fx f;
    ENSURE(fx_open(&f, "zero_slope") == 0);
    add_block(&f, 0, 0.0, R);
    add_block(&f, 1, 1e-3, R);
    add_block(&f, 2, -1e-3, R);
    add_block(&f, 3, 1e-3, R + 0.05);
    add_block(&f, 4, -1e-3, R + 0.05);
    ENSURE_OK(run_one_step(&f), f.d);
    ENSURE(out(&f, 0, "theta") == 0.0);
    ENSURE_NEAR(out(&f, 0, "dL1"), -R, 1e-15);
    /* length change per degree between x = -1 mm and +1 mm */
    double per_deg = 2e-3 / fabs(out(&f, 1, "theta") - out(&f, 2, "theta")) * PI / 180.0;
    double per_deg_w = 2e-3 / fabs(out(&f, 3, "theta") - out(&f, 4, "theta")) * PI / 180.0;
    double ratio = per_deg_w / per_deg;
    ENSURE_REL(ratio, (R + 0.05) / R, 5e-3);
    fprintf(stderr,
            "zero_slope: dL1(0) = %.6g m/rad; %.4f mm/deg at r = %.2f m, %.4f mm/deg at "
            "r = %.2f m: ratio %.5f (expected %.5f)\n",
            out(&f, 0, "dL1"), 1e3 * per_deg, R, 1e3 * per_deg_w, R + 0.05, ratio,
            (R + 0.05) / R);
    fx_close(&f);
    return 0;
}

/* Beyond reach: finite output. */
static int test_clamp(void)
{
    fx f;
    ENSURE(fx_open(&f, "clamp") == 0);
    add_block(&f, 0, 1.0, R);
    add_block(&f, 1, -0.45, R);
    ENSURE_OK(run_one_step(&f), f.d);
    for (int k = 0; k < 2; k++) {
        ENSURE(isfinite(out(&f, k, "theta")));
        ENSURE(isfinite(out(&f, k, "L2")));
        ENSURE(isfinite(out(&f, k, "dL1")));
    }
    fprintf(stderr, "clamp: x = 1 m -> theta %.4f rad, x = -0.45 m -> theta %.4f rad\n",
            out(&f, 0, "theta"), out(&f, 1, "theta"));
    fx_close(&f);
    return 0;
}

static const tk_test tests[] = {
    {"inverse", test_inverse},
    {"zero_slope", test_zero_slope},
    {"clamp", test_clamp},
    {NULL, NULL},
};

int main(int argc, char **argv)
{
    return tk_main(argc, argv, tests);
}
