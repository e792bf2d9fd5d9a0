/* hoplite results — per-variable statistics (hoplite/results.h). */
#include <hoplite/results.h>

#include <math.h>

hl_var_stats hl_stats_compute(const double *v, size_t n)
{
    hl_var_stats st = {NAN, NAN, NAN, NAN, 0};
    if (n == 0 || !v)
        return st;
    st.final = v[n - 1];
    double sum = 0.0;
    size_t finite = 0;
    for (size_t i = 0; i < n; i++) {
        double x = v[i];
        if (!isfinite(x)) {
            st.nonfinite++;
            continue;
        }
        if (finite == 0 || x < st.min)
            st.min = x;
        if (finite == 0 || x > st.max)
            st.max = x;
        sum += x;
        finite++;
    }
    if (finite > 0)
        st.mean = sum / (double)finite;
    return st;
}
