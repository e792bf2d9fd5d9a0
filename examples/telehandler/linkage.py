#!/usr/bin/env python3
"""Kinematic search for the telehandler's forks linkage (shared/seeds/001 section 2.3,
figs. 4-7) and its levelling actuator: the geometry of model.xml.

  linkage.py [--search SECONDS] [--seed N]

Without --search it evaluates the geometry in GEOMETRY (the one model.xml uses) and prints
its figures; with --search it runs a seeded random-restart Nelder-Mead for that many
seconds from it and prints the best geometry found (paste it into GEOMETRY and model.xml).

The linkage, in the boom's frame (x along the boom from hinge B, origin at B):
  the forks four-bar D-F-H-G with the boom as its frame: rocker DEF hinged at D, carriage
  hinged at G (the boom tip), coupler FH (a rigid link, length l), and the forks actuator
  FA from C on the boom to E on the rocker. Rocker frame: origin D, E on its x axis at
  (r_E, 0), F at r_F (cos a_F, sin a_F). Carriage frame: origin G, H at r_H (cos a_H,
  sin a_H), the load 600 mm ahead of G (GK'', 2.3) at (0.6, -0.3), x level when the forks
  are level.
  The levelling actuator FLA joins chassis point P to boom point Q. The FLA's and FA's rod
  chambers are joined and their area ratio is the same (2.3), so an FLA stroke ds moves
  the FA by -k ds (k = FLA area / FA area): L_FA(alpha) = L_FA(alpha_0) - k (L_FLA(alpha)
  - L_FLA(alpha_0)) (eq. 7).
Figures (the ones check.py asserts on the simulated boom cycle):
  levelling error gamma(alpha) = forks' absolute angle - its start value (eq. 8) with the
  FA length that the FLA gives, over alpha in [ALPHA0, ALPHA1];
  forks lever ratio FLR = dy_load/dL_FA with the boom held, the four-bar closed (eq. 3)
  = 0.6 m / (dL_FA/dpsi) with the forks level (psi the carriage angle on the boom);
  the forks' swing: the carriage angles the FA stroke reaches, relative to the boom.
"""
import math
import random
import sys
import time

DEG = math.pi / 180.0
ALPHA0, ALPHA1 = -2.0 * DEG, 68.0 * DEG   # boom travel
G = (4.5, 0.0)                             # carriage hinge, boom frame
LOAD = (0.6, -0.3)                         # load, carriage frame (GK'' = 600 mm)
PSI_LO, PSI_HI = -100.0 * DEG, 40.0 * DEG  # the forks' swing on the boom (140 deg)
FLR_LO, FLR_HI = 4.62, 5.08                # fig. 7: 4.6 .. 5.1

NAMES = ["cx", "cy", "dx", "dy", "rE", "rF", "aF", "rH", "aH", "l",
         "px", "py", "qx", "qy", "k"]
# the geometry model.xml uses: found by a 240 s `--search --seed 2` (time-bounded, so not
# bit-reproducible) from a first guess that did not close the loop over the swing
GEOMETRY = dict(cx=2.8784, cy=-0.5906, dx=3.4136, dy=-0.5009, rE=0.4619, rF=0.5136,
                aF=-0.6642, rH=0.1784, aH=-1.0320, l=0.8243, px=0.2205, py=-0.1991,
                qx=1.7913, qy=0.2046, k=0.4471)
# the boom actuator TBA (not searched): chassis point and boom point, chosen for a stroke of
# about 1.08 m over the travel with a retracted length of 1.44 m
TBA = ((0.5, -0.9), (1.8, -0.2))
FLA_X0 = 0.03    # the FLA's start stroke at ALPHA0, m (off its retracted stop)
BRANCH_F = 1   # which of the two rocker positions closes the loop for a carriage angle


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


def psi_for_length(g, L, lo=PSI_LO, hi=PSI_HI):
    """Carriage angle for FA length L by bisection (L(psi) increasing over the swing)."""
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


def evaluate(g, n=71, exact=False):
    """Figures of geometry g and a penalty (0 when every requirement holds)."""
    pen = 0.0
    # the swing: L(psi) must exist, increase, keep the transmission angle >= 25 deg
    prev, worst_t = None, 0.0
    for i in range(57):
        psi = PSI_LO + (PSI_HI - PSI_LO) * i / 56.0
        L, ct = fa_of_psi(g, psi)
        worst_t = max(worst_t, abs(ct))
        if L is None:
            return None, 1e3 + 10.0 * i
        if prev is not None and L <= prev + 1e-4:
            pen += 10.0 * (prev + 1e-4 - L)
        prev = L
    pen += 5.0 * max(0.0, worst_t - math.cos(25.0 * DEG))
    L_lo, _ = fa_of_psi(g, PSI_LO)
    L_hi, _ = fa_of_psi(g, PSI_HI)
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
    lo, hi = min(flrs), max(flrs)
    pen += 20.0 * (max(0.0, FLR_LO - lo) + max(0.0, hi - FLR_HI))
    pen += 20.0 * max(0.0, 0.35 - (hi - lo))
    fla_stroke = max(fla_length(g, ALPHA0 + (ALPHA1 - ALPHA0) * i / 20.0) for i in range(21)) - F0
    pen += 5.0 * max(0.0, fla_stroke - 0.42)
    pen += 5.0 * max(0.0, stroke - 0.34) + 5.0 * max(0.0, 0.2 - stroke)
    fig = dict(flr_lo=lo, flr_hi=hi, err=max(abs(e) for e in errs) / DEG, stroke=stroke,
               fla_stroke=fla_stroke, L_lo=L_lo, L0=L0, F0=F0,
               trans=math.acos(min(1.0, worst_t)) / DEG)
    if exact:
        fig["gamma_max"] = max(abs(x) for x in gam) / DEG
    return fig, pen


def cost(x):
    g = dict(zip(NAMES, x))
    if not (0.05 < g["rE"] < 0.6 and 0.05 < g["rF"] < 0.6 and 0.05 < g["rH"] < 0.6
            and 0.15 < g["l"] < 1.2 and 0.2 < g["k"] < 0.8 and 2.0 < g["cx"] < 4.3
            and 3.4 < g["dx"] < 4.45):
        return 1e6
    fig, pen = evaluate(g, n=36)
    if fig is None:
        return 1e4 + pen
    return fig["err"] + 10.0 * pen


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
    print("geometry: " + ", ".join("%s=%.4f" % (k, g[k]) for k in NAMES))
    print("boom %.0f..%.0f deg: FLR %.3f..%.3f, levelling error (exact) max %.3f deg "
          "(estimate %.3f); FA stroke for the %.0f deg swing %.4f m (retracted %.4f m), "
          "FA at the start %.4f m; FLA stroke over the travel %.4f m; worst transmission "
          "angle %.1f deg; penalty %.3g"
          % (ALPHA0 / DEG, ALPHA1 / DEG, fig["flr_lo"], fig["flr_hi"], fig["gamma_max"],
             fig["err"], (PSI_HI - PSI_LO) / DEG, fig["stroke"], fig["L_lo"], fig["L0"],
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
    print("  FA: L0 = %.6f m (carriage at %.0f deg on the boom), stroke %.6f m"
          % (fig["L_lo"], PSI_LO / DEG, fig["stroke"]))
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


def main():
    args = sys.argv[1:]
    secs = float(args[args.index("--search") + 1]) if "--search" in args else 0.0
    seed = int(args[args.index("--seed") + 1]) if "--seed" in args else 1
    best = [GEOMETRY[k] for k in NAMES]
    if secs > 0.0:
        rnd = random.Random(seed)
        bv = cost(best)
        t_end = time.time() + secs
        scale = [0.3, 0.15, 0.2, 0.15, 0.08, 0.08, 0.8, 0.08, 0.8, 0.15,
                 0.05, 0.05, 0.15, 0.05, 0.05]
        while time.time() < t_end:
            start = [b + rnd.gauss(0.0, s) for b, s in zip(best, scale)] if rnd.random() < 0.7 \
                else [GEOMETRY[k] + rnd.gauss(0.0, 2.0 * s) for k, s in zip(NAMES, scale)]
            x, v = nelder_mead(cost, start, [s * 0.5 for s in scale], 1500)
            if v < bv:
                best, bv = x, v
                sys.stderr.write("%.1f s: cost %.4f: %s\n" % (
                    secs - (t_end - time.time()), v, ", ".join("%s=%.4f" % kv for kv in zip(NAMES, x))))
    report(dict(zip(NAMES, best)))
    model_values(dict(zip(NAMES, best)))


if __name__ == "__main__":
    main()
