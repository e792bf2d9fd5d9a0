#!/usr/bin/python3
"""Kinematic search for the telehandler's forks linkage (shared/seeds/001 section 2.3,
figs. 4-7) and its levelling actuator: the geometry of model.xml.

  linkage.py [--search RESTARTS [--seed N] [--constrain-ratio]] | --table

Without --search it evaluates the geometry in GEOMETRY (the one model.xml uses) and prints
its figures and the values model.xml needs; with --search it runs a seeded random-restart
Nelder-Mead (RESTARTS restarts of 1500 iterations each, so the same seed gives the same
geometry) from START and prints the best geometry found (paste it into GEOMETRY and
model.xml). --constrain-ratio adds the paper's lever ratio 4.6..5.1 as a third target (the
search that found RATIO_GEOMETRY, kept only to show that the three figures together were
not met). --table prints the Markdown table of README.md for START, GEOMETRY and
RATIO_GEOMETRY.

The paper gives no dimensions of the linkage (its figures 4 and 5 are lost in the text).
The search takes two of its kinematic figures as TARGETS and reports the third as a RESULT:
  target, fig. 6: with the boom held (horizontal, assumed) and the load vertical, the load
    is overrunning while the forks actuator retracts from fully extended up to 45 % of its
    stroke, then resistant (the forks lever ratio changes sign there);
  target, fig. 7: the levelling error over the boom's travel is at most 1.4 deg (the
    paper's analytic value, eq. 8: the linkage alone, without compressibility);
  result, fig. 7: the forks lever ratio FLR over the boom's travel with the forks level
    (paper: 4.6 .. 5.1), not constrained by the search;
and, as a secondary goal among the geometries that meet the targets (there are many), the
least change from the geometry of the earlier search (START below) and a good worst-case
transmission angle of the four-bar (choices, not figures of the paper).

The linkage, in the boom's frame (x along the boom from hinge B, origin at B):
  the forks four-bar D-F-H-G with the boom as its frame: rocker DEF hinged at D, carriage
  hinged at G (the boom tip), coupler FH (a rigid link, length l), and the forks actuator
  FA from C on the boom to E on the rocker. Rocker frame: origin D, E on its x axis at
  (r_E, 0), F at r_F (cos a_F, sin a_F). Carriage frame: origin G, H at r_H (cos a_H,
  sin a_H), the load 600 mm ahead of G (GK'', 2.3) at (0.6, -0.3), x level when the forks
  are level. The carriage swings over 140 deg on the boom (2.1), from psi_hi - 140 deg to
  psi_hi (psi_hi searched); the FA is fully extended at psi_hi.
  The levelling actuator FLA joins chassis point P to boom point Q. The FLA's and FA's rod
  chambers are joined and their area ratio is the same (2.3), so an FLA stroke ds moves
  the FA by -k ds (k = FLA area / FA area): L_FA(alpha) = L_FA(alpha_0) - k (L_FLA(alpha)
  - L_FLA(alpha_0)) (eq. 7).
Figures (the ones check.py asserts on the simulated boom cycle):
  levelling error gamma(alpha) = forks' absolute angle - its start value (eq. 8) with the
  FA length that the FLA gives, over alpha in [ALPHA0, ALPHA1];
  forks lever ratio FLR = dy_load/dL_FA with the boom held, the four-bar closed (eq. 3);
  overrunning fraction: where FLR changes sign, as a fraction of the FA stroke measured
  from fully extended.
"""
import math
import random
import sys

DEG = math.pi / 180.0
ALPHA0, ALPHA1 = -2.0 * DEG, 68.0 * DEG   # boom travel
G = (4.5, 0.0)                             # carriage hinge, boom frame
LOAD = (0.6, -0.3)                         # load, carriage frame (GK'' = 600 mm)
SWING = 140.0 * DEG                        # the forks' swing on the boom (2.1: about 140 deg)
ALPHA_FIG6 = 0.0 * DEG                     # boom tilt of fig. 6 (assumed: horizontal)
ERR_TARGET = 1.4                           # fig. 7: levelling error at most 1.4 deg
OVERRUN_TARGET = 0.45                      # fig. 6: overrunning up to 45 % of the stroke

NAMES = ["cx", "cy", "dx", "dy", "rE", "rF", "aF", "rH", "aH", "l",
         "px", "py", "qx", "qy", "k", "psi_hi"]
# where the search starts: the geometry of the earlier search, which took the lever ratio
# 4.6..5.1 as a constraint and the least levelling error as its goal (0.45 deg, overrunning
# up to 79 % of the stroke, with the swing assumed at -100..40 deg)
START = dict(cx=2.8784, cy=-0.5906, dx=3.4136, dy=-0.5009, rE=0.4619, rF=0.5136,
             aF=-0.6642, rH=0.1784, aH=-1.0320, l=0.8243, px=0.2205, py=-0.1991,
             qx=1.7913, qy=0.2046, k=0.4471, psi_hi=0.6981)
# the geometry model.xml uses: `linkage.py --search 100 --seed 1` from START, rounded to
# 0.1 mm and 1e-4 rad
GEOMETRY = dict(cx=3.0757, cy=-0.3292, dx=3.4585, dy=-0.3794, rE=0.4948, rF=0.5195,
                aF=-0.2448, rH=0.2449, aH=-0.6587, l=0.8352, px=0.2506, py=-0.0913,
                qx=1.9053, qy=0.1757, k=0.4660, psi_hi=0.1829)
# `linkage.py --search 100 --seed 1 --constrain-ratio` from START, rounded the same way
RATIO_GEOMETRY = dict(cx=3.1034, cy=-0.6915, dx=3.4768, dy=-0.6196, rE=0.4329, rF=0.5709,
                      aF=-1.5166, rH=0.1899, aH=-0.4988, l=0.7934, px=0.2068, py=-0.2432,
                      qx=1.7942, qy=0.1808, k=0.4135, psi_hi=0.4375)
FLR_PAPER = (4.6, 5.1)                     # fig. 7, the lever ratio over the boom travel
# the boom actuator TBA (not searched): chassis point and boom point, chosen for a stroke of
# about 1.08 m over the travel with a retracted length of 1.44 m
TBA = ((0.5, -0.9), (1.8, -0.2))
FLA_X0 = 0.03    # the FLA's start stroke at ALPHA0, m (off its retracted stop)
BRANCH_F = 1   # which of the two rocker positions closes the loop for a carriage angle


# the search's step sizes per variable (m, rad, 1), also the units of the distance to START
SCALE = [0.3, 0.15, 0.2, 0.15, 0.08, 0.08, 0.8, 0.08, 0.8, 0.15, 0.05, 0.05, 0.15, 0.05, 0.05,
         0.3]


def swing(g):
    """The carriage angles on the boom that the FA stroke spans: (lowest, highest)."""
    return g["psi_hi"] - SWING, g["psi_hi"]


def rot(a, p):
    c, s = math.cos(a), math.sin(a)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def rocker_for(g, psi):
    """Rocker angle beta (boom frame) that closes the four-bar at carriage angle psi, or
    None; also the cosine of the transmission angle at F."""
    h = rot(psi, (g["rH"] * math.cos(g["aH"]), g["rH"] * math.sin(g["aH"])))
    H = (G[0] + h[0], G[1] + h[1])
    ex, ey = H[0] - g["dx"], H[1] - g["dy"]
    e = math.hypot(ex, ey)
    cs = (e * e + g["rF"] ** 2 - g["l"] ** 2) / (2.0 * e * g["rF"])
    if abs(cs) >= 1.0:
        return None, 1.0
    ang_F = math.atan2(ey, ex) + BRANCH_F * math.acos(cs)   # direction D -> F
    beta = ang_F - g["aF"]
    F = (g["dx"] + g["rF"] * math.cos(ang_F), g["dy"] + g["rF"] * math.sin(ang_F))
    # transmission: angle between the coupler F->H and the carriage arm G->H
    u = (H[0] - F[0], H[1] - F[1])
    cos_t = (u[0] * h[0] + u[1] * h[1]) / (math.hypot(*u) * math.hypot(*h))
    return beta, cos_t


def fa_length(g, beta):
    E = (g["dx"] + g["rE"] * math.cos(beta), g["dy"] + g["rE"] * math.sin(beta))
    return math.hypot(E[0] - g["cx"], E[1] - g["cy"])


def fa_of_psi(g, psi):
    beta, ct = rocker_for(g, psi)
    return (None, ct) if beta is None else (fa_length(g, beta), ct)


def fla_length(g, alpha):
    q = rot(alpha, (g["qx"], g["qy"]))
    return math.hypot(q[0] - g["px"], q[1] - g["py"])


def flr(g, alpha, psi, h=1e-5):
    """dy_load/dL_FA at boom angle alpha and carriage angle psi (boom held)."""
    la, _ = fa_of_psi(g, psi - h)
    lb, _ = fa_of_psi(g, psi + h)
    if la is None or lb is None or lb == la:
        return None
    a = alpha + psi
    dy = LOAD[0] * math.cos(a) - LOAD[1] * math.sin(a)
    return dy * 2.0 * h / (lb - la)


def psi_for_length(g, L):
    """Carriage angle for FA length L by bisection (L(psi) increasing over the swing)."""
    lo, hi = swing(g)
    fl, _ = fa_of_psi(g, lo)
    fh, _ = fa_of_psi(g, hi)
    if fl is None or fh is None or not fl <= L <= fh:
        return None
    for _ in range(60):
        m = 0.5 * (lo + hi)
        fm, _ = fa_of_psi(g, m)
        if fm is None:
            return None
        if fm < L:
            lo = m
        else:
            hi = m
    return 0.5 * (lo + hi)


def overrun_fraction(g, alpha):
    """Where the load turns from overrunning to resistant while the FA retracts from fully
    extended at boom angle alpha (the load's moment about G changes sign: its centre of
    mass passes below G), as a fraction of the FA stroke; None when it does not."""
    lo, hi = swing(g)
    def moment(psi):  # x of the load relative to G (world): the sign of its moment
        a = alpha + psi
        return LOAD[0] * math.cos(a) - LOAD[1] * math.sin(a)
    n = 280
    prev = moment(hi)
    for i in range(1, n + 1):
        p1 = hi - (hi - lo) * i / n
        m1 = moment(p1)
        if prev * m1 <= 0.0:
            a, b = p1, p1 + (hi - lo) / n
            for _ in range(60):
                c = 0.5 * (a + b)
                if moment(c) * m1 <= 0.0:
                    a = c
                else:
                    b = c
            L_hi, _ = fa_of_psi(g, hi)
            L_lo, _ = fa_of_psi(g, lo)
            L_z, _ = fa_of_psi(g, 0.5 * (a + b))
            if None in (L_hi, L_lo, L_z):
                return None
            return (L_hi - L_z) / (L_hi - L_lo)
        prev = m1
    return None


def evaluate(g, n=71, exact=False):
    """Figures of geometry g and a penalty (0 when every requirement holds)."""
    pen = 0.0
    lo_psi, hi_psi = swing(g)
    # the swing: L(psi) must exist, increase, keep the transmission angle >= 25 deg
    prev, worst_t = None, 0.0
    for i in range(57):
        psi = lo_psi + (hi_psi - lo_psi) * i / 56.0
        L, ct = fa_of_psi(g, psi)
        worst_t = max(worst_t, abs(ct))
        if L is None:
            return None, 1e3 + 10.0 * i
        if prev is not None and L <= prev + 1e-4:
            pen += 10.0 * (prev + 1e-4 - L)
        prev = L
    pen += 5.0 * max(0.0, worst_t - math.cos(25.0 * DEG))
    # the forks level over the whole boom travel must lie within the swing
    pen += 5.0 * (max(0.0, -ALPHA0 + 2.0 * DEG - hi_psi) + max(0.0, lo_psi + ALPHA1 + 2.0 * DEG))
    L_lo, _ = fa_of_psi(g, lo_psi)
    L_hi, _ = fa_of_psi(g, hi_psi)
    stroke = L_hi - L_lo
    # the boom travel with the forks level (psi = -alpha): FLR and the FLA's tracking
    L0, _ = fa_of_psi(g, -ALPHA0)
    F0 = fla_length(g, ALPHA0)
    flrs, errs, gam = [], [], []
    for i in range(n):
        a = ALPHA0 + (ALPHA1 - ALPHA0) * i / (n - 1)
        r = flr(g, a, -a)
        if r is None:
            return None, 1e3
        flrs.append(r)
        L_need, _ = fa_of_psi(g, -a)
        if L_need is None:
            return None, 1e3
        L_got = L0 - g["k"] * (fla_length(g, a) - F0)
        errs.append((L_got - L_need) * r / LOAD[0])   # small-error estimate of gamma, rad
        if exact:
            psi = psi_for_length(g, L_got)
            gam.append(float("nan") if psi is None else a + psi)  # forks level at 0
    fla_stroke = max(fla_length(g, ALPHA0 + (ALPHA1 - ALPHA0) * i / 20.0) for i in range(21)) - F0
    pen += 5.0 * max(0.0, fla_stroke - 0.42)
    pen += 5.0 * max(0.0, stroke - 0.34) + 5.0 * max(0.0, 0.2 - stroke)
    frac = overrun_fraction(g, ALPHA_FIG6)
    if frac is None:
        return None, 1e3
    fig = dict(flr_lo=min(flrs), flr_hi=max(flrs), err=max(abs(e) for e in errs) / DEG,
               stroke=stroke, fla_stroke=fla_stroke, L_lo=L_lo, L0=L0, F0=F0,
               trans=math.acos(min(1.0, worst_t)) / DEG, overrun=frac)
    if exact:
        fig["gamma_max"] = max(abs(x) for x in gam) / DEG
    return fig, pen


def target_cost(x):
    """The two targets (within about 0.05 deg and 1 % of the stroke), the requirements and,
    slightly, the worst transmission angle."""
    g = dict(zip(NAMES, x))
    if not (0.05 < g["rE"] < 0.6 and 0.05 < g["rF"] < 0.6 and 0.05 < g["rH"] < 0.6
            and 0.15 < g["l"] < 1.2 and 0.2 < g["k"] < 0.8 and 2.0 < g["cx"] < 4.3
            and 3.4 < g["dx"] < 4.45 and -0.8 < g["cy"] < 0.1 and -0.8 < g["dy"] < 0.1):
        # the points C and D within 0.8 m of the boom's axis (its section and brackets)
        return 1e6
    fig, pen = evaluate(g, n=36)
    if fig is None:
        return 1e4 + pen
    return (((fig["err"] - ERR_TARGET) / 0.05) ** 2 + ((fig["overrun"] - OVERRUN_TARGET) / 0.01) ** 2
            + 1e4 * pen - 0.01 * fig["trans"])


def cost(x):
    """target_cost plus the distance from START in units of the search's step sizes."""
    near = sum(((a - b) / s) ** 2 for a, b, s in zip(x, [START[k] for k in NAMES], SCALE))
    return target_cost(x) + 0.1 * near


def ratio_cost(x):
    """cost with the paper's lever ratio as a third target (--constrain-ratio)."""
    fig, _ = evaluate(dict(zip(NAMES, x)), n=36)
    if fig is None:
        return cost(x)
    miss = max(0.0, FLR_PAPER[0] - fig["flr_lo"]) + max(0.0, fig["flr_hi"] - FLR_PAPER[1])
    return cost(x) + 4e4 * miss ** 2


def nelder_mead(f, x0, step, iters):
    n = len(x0)
    pts = [list(x0)] + [[x0[j] + (step[j] if j == i else 0.0) for j in range(n)]
                        for i in range(n)]
    val = [f(p) for p in pts]
    for _ in range(iters):
        order = sorted(range(n + 1), key=lambda i: val[i])
        pts, val = [pts[i] for i in order], [val[i] for i in order]
        c = [sum(p[j] for p in pts[:-1]) / n for j in range(n)]
        xr = [c[j] + (c[j] - pts[-1][j]) for j in range(n)]
        fr = f(xr)
        if fr < val[0]:
            xe = [c[j] + 2.0 * (c[j] - pts[-1][j]) for j in range(n)]
            fe = f(xe)
            pts[-1], val[-1] = (xe, fe) if fe < fr else (xr, fr)
        elif fr < val[-2]:
            pts[-1], val[-1] = xr, fr
        else:
            xc = [c[j] + 0.5 * (pts[-1][j] - c[j]) for j in range(n)]
            fc = f(xc)
            if fc < val[-1]:
                pts[-1], val[-1] = xc, fc
            else:
                for i in range(1, n + 1):
                    pts[i] = [pts[0][j] + 0.5 * (pts[i][j] - pts[0][j]) for j in range(n)]
                    val[i] = f(pts[i])
    i = min(range(n + 1), key=lambda k: val[k])
    return pts[i], val[i]


def report(g):
    fig, pen = evaluate(g, n=141, exact=True)
    if fig is None:
        print("geometry does not close over the swing (penalty %.3g)" % pen)
        return
    lo, hi = swing(g)
    print("geometry: " + ", ".join("%s=%.4f" % (k, g[k]) for k in NAMES))
    print("boom %.0f..%.0f deg, forks level: levelling error (exact) max %.3f deg (estimate "
          "%.3f; target %.1f); FLR %.3f..%.3f (result; paper 4.6..5.1)"
          % (ALPHA0 / DEG, ALPHA1 / DEG, fig["gamma_max"], fig["err"], ERR_TARGET,
             fig["flr_lo"], fig["flr_hi"]))
    print("boom at %.0f deg: the load overruns up to %.1f %% of the FA stroke from fully "
          "extended (target %.0f %%)" % (ALPHA_FIG6 / DEG, 100.0 * fig["overrun"],
                                          100.0 * OVERRUN_TARGET))
    print("swing %.1f..%.1f deg on the boom: FA stroke %.4f m (retracted %.4f m), FA at the "
          "start %.4f m; FLA stroke over the travel %.4f m; worst transmission angle %.1f deg;"
          " penalty %.3g" % (lo / DEG, hi / DEG, fig["stroke"], fig["L_lo"], fig["L0"],
                              fig["fla_stroke"], fig["trans"], pen))


def tba_length(alpha):
    q = rot(alpha, TBA[1])
    return math.hypot(q[0] - TBA[0][0], q[1] - TBA[0][1])


def model_values(g):
    """The values model.xml needs: lengths, strokes, start angles (SI, rad)."""
    fig, _ = evaluate(g)
    aF = g["aF"]
    print("model.xml values:")
    print("  rocker: E = (%.4f, 0), F = (%.6f, %.6f) in its frame; centre of mass "
          "(%.4f, %.4f)" % (g["rE"], g["rF"] * math.cos(aF), g["rF"] * math.sin(aF),
                            (g["rE"] + g["rF"] * math.cos(aF)) / 3.0,
                            g["rF"] * math.sin(aF) / 3.0))
    print("  carriage: H = (%.6f, %.6f)" % (g["rH"] * math.cos(g["aH"]),
                                             g["rH"] * math.sin(g["aH"])))
    print("  FA: L0 = %.6f m (carriage at %.1f deg on the boom), stroke %.6f m"
          % (fig["L_lo"], swing(g)[0] / DEG, fig["stroke"]))
    fla0 = fla_length(g, ALPHA0) - FLA_X0
    print("  FLA: L0 = %.6f m; TBA: L0 = %.6f m, stroke %.6f m"
          % (fla0, tba_length(ALPHA0), tba_length(ALPHA1) - tba_length(ALPHA0)))
    for a in (ALPHA0, 20.0 * DEG):
        beta, _ = rocker_for(g, -a)
        L, _ = fa_of_psi(g, -a)
        print("  boom at %.0f deg, forks level: rocker phi0 %.6f rad (absolute), x0_tba = "
              "%.6f m, x0_fla = %.6f m, x0_fa = %.6f m"
              % (a / DEG, beta + a, -(tba_length(a) - tba_length(ALPHA0)),
                 -(fla_length(g, a) - fla0), -(L - fig["L_lo"])))


def table():
    print("| geometry | levelling error, analytic [deg] | overrunning up to [% of the FA "
          "stroke] | lever ratio over the boom travel | FA stroke [m] | worst transmission "
          "angle [deg] |")
    print("|---|---|---|---|---|---|")
    for name, g in (("the earlier search's (START)", START), ("model.xml's (GEOMETRY)", GEOMETRY),
                    ("with the ratio constrained (RATIO_GEOMETRY)", RATIO_GEOMETRY)):
        fig, _ = evaluate(g, n=141, exact=True)
        print("| %s | %.2f | %.1f | %.2f..%.2f | %.4f | %.1f |"
              % (name, fig["gamma_max"], 100.0 * fig["overrun"], fig["flr_lo"], fig["flr_hi"],
                 fig["stroke"], fig["trans"]))


def main():
    args = sys.argv[1:]
    if "--table" in args:
        table()
        return
    restarts = int(args[args.index("--search") + 1]) if "--search" in args else 0
    seed = int(args[args.index("--seed") + 1]) if "--seed" in args else 1
    f = ratio_cost if "--constrain-ratio" in args else cost
    best = [(START if restarts > 0 else GEOMETRY)[k] for k in NAMES]
    if restarts > 0:
        rnd = random.Random(seed)
        bv = f(best)
        scale = SCALE
        for r in range(restarts):
            start = [b + rnd.gauss(0.0, s) for b, s in zip(best, scale)] if rnd.random() < 0.7 \
                else [START[k] + rnd.gauss(0.0, 2.0 * s) for k, s in zip(NAMES, scale)]
            x, v = nelder_mead(f, start, [s * 0.5 for s in scale], 1500)
            if v < bv:
                best, bv = x, v
                sys.stderr.write("restart %d: cost %.4f: %s\n" % (
                    r, v, ", ".join("%s=%.4f" % kv for kv in zip(NAMES, x))))
    report(dict(zip(NAMES, best)))
    model_values(dict(zip(NAMES, best)))


if __name__ == "__main__":
    main()
