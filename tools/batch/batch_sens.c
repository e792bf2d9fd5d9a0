/* hoplite batch — sensitivity analysis: the points of Sobol (Saltelli) and Morris sweeps
 * and their indices (hoplite/batch_plan.h). Nothing here prints. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hoplite/alloc.h>
#include <hoplite/batch_plan.h>

double *hl_sens_sobol_points(size_t k, size_t n, uint64_t seed)
{
    double *u = hl_malloc((k + 2) * n * k * sizeof *u + 1);
    if (!u)
        return NULL;
    hl_plan_rng r;
    hl_plan_rng_seed(&r, seed);
    double *a = u, *b = u + n * k;
    for (size_t j = 0; j < n; j++) {
        for (size_t i = 0; i < k; i++)
            a[j * k + i] = hl_plan_rng_uniform(&r);
        for (size_t i = 0; i < k; i++)
            b[j * k + i] = hl_plan_rng_uniform(&r);
    }
    for (size_t i = 0; i < k; i++) {
        double *ab = u + (2 + i) * n * k;
        memcpy(ab, a, n * k * sizeof *ab);
        for (size_t j = 0; j < n; j++)
            ab[j * k + i] = b[j * k + i];
    }
    return u;
}

int hl_sens_sobol(size_t k, size_t n, const double *y, double *s1, double *st)
{
    for (size_t i = 0; i < k; i++)
        s1[i] = st[i] = NAN;
    for (size_t j = 0; j < (k + 2) * n; j++)
        if (!isfinite(y[j]))
            return 0;
    if (n < 2)
        return 0;
    const double *fa = y, *fb = y + n;
    /* the variance over A and B together, about their mean (two passes) */
    double mean = 0.0;
    for (size_t j = 0; j < 2 * n; j++)
        mean += y[j];
    mean /= (double)(2 * n);
    double var = 0.0;
    for (size_t j = 0; j < 2 * n; j++)
        var += (y[j] - mean) * (y[j] - mean);
    var /= (double)(2 * n - 1);
    if (!(var > 0.0))
        return 0;
    for (size_t i = 0; i < k; i++) {
        const double *fab = y + (2 + i) * n;
        double v1 = 0.0, vt = 0.0;
        for (size_t j = 0; j < n; j++) {
            v1 += fb[j] * (fab[j] - fa[j]);
            vt += (fa[j] - fab[j]) * (fa[j] - fab[j]);
        }
        s1[i] = v1 / (double)n / var;
        st[i] = vt / (double)(2 * n) / var;
    }
    return 1;
}

double *hl_sens_morris_points(size_t k, size_t r, int p, uint64_t seed)
{
    if (p < 2 || p % 2 != 0)
        return NULL;
    double *u = hl_malloc(r * (k + 1) * k * sizeof *u + 1);
    size_t *order = hl_malloc(k * sizeof *order + 1);
    if (!u || !order) {
        free(u);
        free(order);
        return NULL;
    }
    double delta = (double)p / (2.0 * (double)(p - 1));
    hl_plan_rng rng;
    hl_plan_rng_seed(&rng, seed);
    for (size_t t = 0; t < r; t++) {
        double *x = u + t * (k + 1) * k;
        /* the base point: a level per parameter, in plan order */
        for (size_t i = 0; i < k; i++) {
            size_t l = (size_t)(hl_plan_rng_uniform(&rng) * (double)p);
            x[i] = (double)(l < (size_t)p ? l : (size_t)p - 1) / (double)(p - 1);
        }
        /* the order of the moves: a Fisher-Yates permutation */
        for (size_t i = 0; i < k; i++)
            order[i] = i;
        for (size_t i = k; i > 1; i--) {
            size_t pick = (size_t)(hl_plan_rng_uniform(&rng) * (double)i);
            size_t tmp = order[i - 1];
            order[i - 1] = order[pick];
            order[pick] = tmp;
        }
        for (size_t m = 0; m < k; m++) {
            double *prev = x + m * k, *next = prev + k;
            memcpy(next, prev, k * sizeof *next);
            size_t i = order[m];
            next[i] = prev[i] < 0.5 ? prev[i] + delta : prev[i] - delta;
        }
    }
    free(order);
    return u;
}

int hl_sens_morris(size_t k, size_t r, const double *u, const double *y, double *mu,
                   double *mustar, double *sigma)
{
    for (size_t i = 0; i < k; i++)
        mu[i] = mustar[i] = sigma[i] = NAN;
    for (size_t j = 0; j < r * (k + 1); j++)
        if (!isfinite(y[j]))
            return 0;
    double *sum = hl_calloc(3 * k + 1, sizeof *sum);
    size_t *cnt = hl_calloc(k + 1, sizeof *cnt);
    if (!sum || !cnt) {
        free(sum);
        free(cnt);
        return 0;
    }
    double *sabs = sum + k, *ssq = sum + 2 * k;
    for (size_t t = 0; t < r; t++)
        for (size_t m = 0; m < k; m++) {
            size_t row = t * (k + 1) + m;
            const double *a = u + row * k, *b = a + k;
            /* the one coordinate that moved */
            for (size_t i = 0; i < k; i++) {
                double dx = b[i] - a[i];
                if (dx == 0.0)
                    continue;
                double ee = (y[row + 1] - y[row]) / dx;
                sum[i] += ee;
                sabs[i] += fabs(ee);
                ssq[i] += ee * ee;
                cnt[i]++;
            }
        }
    for (size_t i = 0; i < k; i++) {
        if (cnt[i] == 0)
            continue;
        double n = (double)cnt[i];
        mu[i] = sum[i] / n;
        mustar[i] = sabs[i] / n;
        sigma[i] = cnt[i] > 1 ? sqrt(fmax(0.0, (ssq[i] - n * mu[i] * mu[i]) / (n - 1.0))) : 0.0;
    }
    free(sum);
    free(cnt);
    return 1;
}
