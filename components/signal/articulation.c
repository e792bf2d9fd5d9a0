/* signal.articulation — cylinder length <-> steering angle of an articulated frame (S).
 *
 * Geometry (forklift thesis, section 3.2, figures 15-16 and its equations 21-22; the
 * extracted text lost the formulas, so they are derived here from the words "Pythagorean
 * theorem and Pythagorean identity" and the two named dimensions):
 *   pivot O at the origin, x forwards, y to the left; steering angle theta > 0 turns the
 *   front carriage to the right (clockwise seen from above), rad.
 *   Cylinder 1 (right): rear anchor B1 = (-l, -r), front anchor F1 = (-r sin th, -r cos th)
 *   (the point (0, -r) of the front carriage turned by -theta).
 *   Cylinder 2 (left) is the mirror image: B2 = (-l, r), F2 = (r sin th, r cos th).
 *   r is the radius of the cylinder motion (the lateral offset of the anchors), l the
 *   cylinder length at theta = 0 ("fixed length").
 *     L1(th)^2 = (l - r sin th)^2 + r^2 (1 - cos th)^2 = l^2 + 2 r^2 (1 - cos th) - 2 l r sin th
 *     L2(th)   = L1(-th)
 *   Inverse (equation 22): l sin th + r cos th = (l^2 + 2 r^2 - L1^2)/(2 r); with
 *   R = sqrt(l^2 + r^2) and phi = atan2(r, l):
 *     th = asin((l^2 + 2 r^2 - L1^2)/(2 r R)) - phi
 *   (the branch th + phi in [-pi/2, pi/2], which holds the whole range of a real frame).
 *   dL1/dth = (r^2 sin th - l r cos th)/L1, = -r at th = 0: near straight ahead the
 *   volume per radian of a cylinder of area A is A*r.
 * Input x is cylinder 1's extension from its length at theta = 0 (L1 = l + x, m). An
 * argument of asin beyond +-1 (a length the frame cannot reach) is held at +-1: the
 * cylinder's end stops keep a real model inside.
 * Check: tests/forklift/test_articulation.c.
 */
#include <math.h>

#include <hoplite/component.h>

#include "signal_types.h"

enum { X, THETA, L1, L2, DL1 };
enum { PAR_R, PAR_L };

static const hl_port_def ports[] = {
    [X] = {"x", HL_DOMAIN_SIGNAL, HL_DIR_IN, 0, "m",
           "extension of cylinder 1 from its length at zero steering angle"},
    [THETA] = {"theta", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "rad",
               "steering angle, > 0 front carriage turned right (cylinder 1 shorter)"},
    [L1] = {"L1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "length of cylinder 1 (right), l + x"},
    [L2] = {"L2", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m", "length of cylinder 2 (left) at theta"},
    [DL1] = {"dL1", HL_DOMAIN_SIGNAL, HL_DIR_OUT, 0, "m/rad",
             "dL1/dtheta at theta; -r at theta = 0"},
};
_Static_assert(HL_COUNT(ports) == DL1 + 1, "ports[]: one row per port index");

static const hl_param_def params[] = {
    [PAR_R] = {"r", "m", 0.2, 1e-6, HUGE_VAL, 0,
               "radius of the cylinder motion (lateral anchor offset)", NULL},
    [PAR_L] = {"l", "m", 0.5, 1e-6, HUGE_VAL, 0, "cylinder length at zero steering angle", NULL},
};
_Static_assert(HL_COUNT(params) == PAR_L + 1, "params[]: one row per parameter index");

static hl_status articulation_step(hl_comp *c, double t)
{
    (void)t;
    const double r = c->par[PAR_R], l = c->par[PAR_L];
    const double len1 = l + hl_in(c, X);
    double s = (l * l + 2.0 * r * r - len1 * len1) / (2.0 * r * sqrt(l * l + r * r));
    s = s > 1.0 ? 1.0 : s < -1.0 ? -1.0 : s;
    const double th = asin(s) - atan2(r, l);
    const double sn = sin(th), cs = cos(th);
    const double common = l * l + 2.0 * r * r * (1.0 - cs);
    const double l1 = sqrt(fmax(common - 2.0 * l * r * sn, 0.0));
    hl_out(c, THETA, th);
    hl_out(c, L1, l1);
    hl_out(c, L2, sqrt(common + 2.0 * l * r * sn));
    hl_out(c, DL1, l1 > 0.0 ? (r * r * sn - l * r * cs) / l1 : 0.0);
    return HL_OK;
}

static hl_status articulation_init(hl_comp *c)
{
    return articulation_step(c, 0.0);
}

const hl_type hl_type_signal_articulation = {
    .name = "signal.articulation",
    .kind = HL_KIND_S,
    .summary = "articulated-frame geometry: steering angle and cylinder lengths from cylinder 1's "
               "extension",
    .ports = ports,
    .nports = HL_COUNT(ports),
    .params = params,
    .nparams = HL_COUNT(params),
    .state_size = 0,
    .init = articulation_init,
    .step = articulation_step,
    .equations = "L1 = l + x; theta = asin((l^2 + 2r^2 - L1^2)/(2r*sqrt(l^2 + r^2))) - atan2(r, l); "
                 "L2 = sqrt(l^2 + 2r^2(1 - cos theta) + 2lr sin theta); "
                 "dL1 = (r^2 sin theta - l r cos theta)/L1  [forklift thesis section 3.2, eq. 21-22]",
};
