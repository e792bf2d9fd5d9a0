#!/usr/bin/python3
"""Run the forklift steering example's scenarios and variants with hoplite and compute every
figure of the thesis it can from the results (README.md has the table).

  forklift.py run HOPLITE OUTDIR [--jobs N] [--plugin SO]
      every run of PLAN into OUTDIR/<run>.json, the wall time of each and of all, then
      every group of figures (exit 1 if a check fails)
  forklift.py check HOPLITE GROUP [--plugin SO] [--jobs N]
      only the runs GROUP needs, in a temporary folder, then its figures (the meson tests)
  forklift.py table HOPLITE - [--plugin SO] [--jobs N]
      every run and group, then the Markdown table of README.md on standard output
  forklift.py moved HOPLITE - [--plugin SO] [--jobs N]
      every run twice, with the model's valve characteristic and with the linear valve
      (n_v = 1, h_v = 0: the default before), then the table of the figures that moved
  forklift.py list
      the runs and the groups

A run is model.xml with one scenario trace (scenarios/<scenario>.csv, played by the
signal.table blocks in_*) and the variant's parameters, set with --set. Each figure is an
input or a fit (a regression check, named so) or a prediction (checked against the thesis
with a tolerance and its reason; the disagreements are recorded in EXPECT_DISAGREE).
"""
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
MODEL = os.path.join(HERE, "model.xml")
TABLES = ["in_y3", "in_y4", "in_y7", "in_y31", "in_fn", "in_p_fn", "in_fric"]
BAR = 1e5
LPM = 1e-3 / 60.0  # m^3/s per L/min
SPEED = ["charge_speed.k=0"]  # pump off: the accumulator alone feeds the valve
LINEAR = ["n_v=1", "h_v=0"]   # the valve linear past the dead band, no hysteresis
WIRE = ["wire=1"]             # Y3, Y4 from the wire-guidance controller (closed loop)
NOWAKE = ["wg_wk_r.k=0", "wg_wk_l.k=0"]   # the controller without its wake-up peaks

# run name: (scenario, stop time in s, --set overrides)
PLAN = {
    "test1": ("test1", 34.0, []),
    "test1_noff": ("test1", 34.0, ["cbv.k_ff=0"]),
    "test4": ("test4", 24.0, ["p_acc0=140 bar"]),
    "test4_double": ("test4", 24.0, ["p_acc0=140 bar", "double=1"]),
    "test6": ("test6", 40.0, ["p_acc0=230 bar"]),
    "test6_leak": ("test6", 40.0, ["p_acc0=230 bar", "ov_p=-0.002 mm"]),
    "test6_double": ("test6", 40.0, ["p_acc0=230 bar", "double=1"]),
    "test6_linear": ("test6", 40.0, ["p_acc0=230 bar"] + LINEAR),
    "test7": ("test7", 40.0, ["p_acc0=230 bar"] + WIRE),
    "test7_linear": ("test7", 40.0, ["p_acc0=230 bar"] + WIRE + LINEAR),
    "test7_cdb": ("test7", 40.0, ["p_acc0=230 bar", "c_db=0.08"] + WIRE),
    "test7_wide": ("test7", 40.0, ["p_acc0=230 bar", "r_cyl=0.25 m"] + WIRE),
    "test7_nowake": ("test7", 40.0, ["p_acc0=230 bar"] + WIRE + NOWAKE),
    "test7_nowake_linear": ("test7", 40.0, ["p_acc0=230 bar"] + WIRE + NOWAKE + LINEAR),
    "test11": ("test11", 8.0, []),
    "functions": ("functions", 11.0, ["p_acc0=232 bar"]),
    "valve_char": ("valve_char", 10.0, ["p_acc0=230 bar"]),
    "valve_char_linear": ("valve_char", 10.0, ["p_acc0=230 bar"] + LINEAR),
    "speed_220": ("speed", 2.5, ["p_acc0=240 bar"] + SPEED),
    "speed_140": ("speed", 2.5, ["p_acc0=160 bar"] + SPEED),
    "speed_nocomp_220": ("speed", 2.5, ["p_acc0=240 bar", "p_comp=1000 bar"] + SPEED),
    "speed_nocomp_140": ("speed", 2.5, ["p_acc0=160 bar", "p_comp=1000 bar"] + SPEED),
    "speed_wide": ("speed", 2.5, ["p_acc0=240 bar", "r_cyl=0.25 m"] + SPEED),
}


def hoplite_cmd(hoplite, name, out, plugin, extra=()):
    scenario, stop, sets = PLAN[name]
    sets = list(sets) + list(extra)
    cmd = [hoplite, "run", MODEL, "-o", out, "--stop", repr(stop)]
    for t in TABLES:
        cmd += ["--set", f"{t}.file=scenarios/{scenario}.csv"]
    for s in sets:
        cmd += ["--set", s]
    if plugin:
        cmd += ["--plugin", plugin]
    return cmd


def run_all(hoplite, outdir, names, plugin=None, jobs=1, extra=()):
    """Runs `names` into outdir, each with the --sets `extra` added last; returns {name: wall
    seconds}. Raises on a failed run."""
    def one(name):
        out = os.path.join(outdir, name + ".json")
        t0 = time.monotonic()
        p = subprocess.run(hoplite_cmd(hoplite, name, out, plugin, extra), capture_output=True,
                           text=True)
        if p.returncode != 0:
            raise RuntimeError(f"run {name} failed ({p.returncode}):\n{p.stderr}")
        return name, time.monotonic() - t0
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as ex:
        return dict(ex.map(one, names))


class Res:
    """One results file: time, variables by name, parameters by name (SI)."""

    def __init__(self, path):
        with open(path) as f:
            r = json.load(f)
        if not r["simulation"]["complete"]:
            raise RuntimeError(f"{path}: the run did not complete")
        self.t = r["time"]
        self.v = {k: v["values"] for k, v in r["variables"].items()}
        self.par = {k: v["value"] for k, v in r["parameters"].items() if "value" in v}

    def __getitem__(self, name):
        return self.v[name]

    def at(self, t):
        """Index of the first sample at or after t."""
        for i, ti in enumerate(self.t):
            if ti >= t:
                return i
        return len(self.t) - 1

    def win(self, name, t0, t1):
        return [y for ti, y in zip(self.t, self.v[name]) if t0 <= ti <= t1]


def mean(xs):
    return sum(xs) / len(xs)


def slope(xs, ys):
    mx, my = mean(xs), mean(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def integral_abs(r, name):
    y, t = r[name], r.t
    return sum(0.5 * (abs(y[i]) + abs(y[i + 1])) * (t[i + 1] - t[i]) for i in range(len(t) - 1))


def report(ok, text):
    print(("ok    " if ok else "FAIL  ") + text)
    return ok


# ---------------------------------------------------------------------------- figures ---
# Every figure of the thesis the example computes. kind: "input" (taken from the thesis or
# assumed: a regression check), "fit: ..." (a parameter was chosen to reproduce it, named:
# a regression check, not a finding), "prediction" (no input was chosen from it: checked
# against the thesis with the tolerance and reason given; where hoplite disagrees, the
# check asserts the recorded verdict, EXPECT_DISAGREE, so that a change is noticed).

EXPECT_DISAGREE = {"V4", "V7", "D2", "A3", "Z3", "Z4", "Z5", "Z7"}
ROWS = []
FAILED = []
VERDICT = {}   # fid -> the check's outcome (True: agrees / holds)


def figure(fid, where, what, thesis, hoplite, kind, ok, note=""):
    pred = kind == "prediction"
    if pred:
        good = ok != (fid in EXPECT_DISAGREE)
        label = ("agrees" if ok else "disagrees") + (
            " (as recorded)" if good else " (README records the opposite: update it)")
    else:
        good = ok
        label = "regression check " + ("holds" if ok else "FAILS")
    report(good, f"{fid:3s} {kind.split(':')[0]:10s} {what}: thesis {thesis}, hoplite "
                 f"{hoplite}; {label}" + (f" [{note}]" if note else ""))
    if not good:
        FAILED.append(fid)
    VERDICT[fid] = ok
    ROWS.append((fid, where, what, thesis, hoplite,
                 kind if not pred else "prediction, " + ("agrees" if ok else "**disagrees**")))
    return good


def cycles(r):
    c = r["logic.out"]
    ons = [i for i in range(1, len(c)) if c[i - 1] < 0.5 <= c[i]]
    offs = [i for i in range(1, len(c)) if c[i] < 0.5 <= c[i - 1]]
    return ons, offs


def group_supply(R):
    """3.1, 4.2, 7.2.4: pump logic, pump speeds, the pump that cannot keep up."""
    r = R["test1"]
    p = r["acc.P1.p"]
    ons, offs = cycles(r)
    on_p, off_p = [p[i] / BAR for i in ons], [p[i] / BAR for i in offs]
    figure("P1", "3.1, App. 1", "pump logic: charges below, stops at", "130 bar, 230 bar",
           f"starts {min(on_p):.1f}..{max(on_p):.1f} bar, stops {min(off_p):.1f}.."
           f"{max(off_p):.1f} bar", "input",
           all(abs(x - 130) <= 1.5 for x in on_p) and all(abs(x - 230) <= 1.5 for x in off_p),
           "the plug-in's thresholds, within 1.5 bar (one step's charge)")
    full = sum(1 for i in ons if any(j > i for j in offs))
    figure("P2", "4.2.1, fig. 20", "test 1 reloads the accumulator several times",
           "several, 230..130 bar", f"{full} full cycles in {r.t[-1]:.0f} s", "prediction",
           full >= 2, "at least two")
    f = R["functions"]
    speeds = []
    for k in range(1, 6):
        t0 = 1.0 + 2.0 * (k - 1)
        speeds.append(mean(f.win("motor.out", t0 + 0.5, t0 + 1.4)) * 60 / (2 * math.pi))
    want = [1050, 870, 500, 1560, 1870]
    figure("P3", "4.2.3", "pump speeds: horizontal, rotation fast, slow, both, initial lift",
           "1050, 870, 500, 1560, 1870 rpm", ", ".join(f"{x:.0f}" for x in speeds) + " rpm",
           "input", all(abs(a - b) <= 2 for a, b in zip(speeds, want)))
    n_ch = r.par["n_charge"] * 60 / (2 * math.pi)
    figure("P4", "4.2.3, 7.2.4", "charging: 1560 rpm, 12.3 L/min without losses",
           "1560 rpm, 12.3 L/min", f"{n_ch:.0f} rpm, {r.par['D_pump'] * n_ch / 60 / LPM:.2f} L/min",
           "input", abs(n_ch - 1560) < 0.5 and abs(r.par["D_pump"] * n_ch / 60 / LPM - 12.3) < 0.01)
    t = R["test11"]
    idx = max_signal_samples(t)
    qp = mean([t["pump.P2.q"][i] / LPM for i in idx])
    tt = [t.t[i] for i in idx]
    pa = [t["acc.P1.p"][i] / BAR for i in idx]
    on = all(t["logic.out"][i] > 0.5 for i in idx)
    figure("P5", "7.2.4", "maximum signal: the pump runs and cannot keep up", "accumulator falls",
           f"pump {'on' if on else 'OFF'}, {qp:.2f} L/min; accumulator {slope(tt, pa):+.2f} bar/s",
           "prediction", on and slope(tt, pa) < 0)
    s = R["test7"]
    before = mean(s.win("pump.P2.p", 8.0, 8.9)) / BAR
    during = mean(s.win("pump.P2.p", 9.5, 11.9)) / BAR
    figure("P6", "4.2.2, fig. 23", "test 7: the pump pressure rises during the empty lift",
           "raised 9..12 s", f"{before:.1f} -> {during:.1f} bar", "prediction",
           during > before + 20.0, "at least 20 bar (the lift circuit: 60 bar, assumed)")


def max_signal_samples(r):
    return [i for i, ti in enumerate(r.t) if ti >= 4.0 and r["in_y4.out"][i] > 0.99
            and abs(r["geom.theta"][i]) < math.radians(20)]


def group_valve(R):
    """5.1, 5.2, 7.1.2, 7.2.2, 7.2.4: the constant-flow valve and the signals."""
    t = R["test11"]
    idx = max_signal_samples(t)
    q = mean([t.par["A_1"] * abs(t["artic.P2.v"][i]) / LPM for i in idx])
    figure("V1", "7.2.4", "maximum signal: flow to the cylinders", "12.13 L/min (60 %)",
           f"{q:.2f} L/min ({100 * q / 20:.0f} %)", "fit: the maximum signal opens 12.13/20 of the stroke (k_max)",
           abs(q / 12.13 - 1) <= 0.05)
    dp = mean([(t["valve.PP.p"][i] - t["valve.PB.p"][i]) / BAR for i in idx])
    figure("V2", "7.2.4, 2.2", "constant-flow valve: the drop over the valve", "12 bar",
           f"{dp:.1f} bar", "input", abs(dp - 12) < 2.0,
           "the compensator's spring (p_comp = 12 - 3 bar, its regulation's offset)")
    ratios = {}
    for tag in ("", "nocomp_"):
        v_hi, _ = speed_at(R[f"speed_{tag}220"], 220 * BAR)
        v_lo, _ = speed_at(R[f"speed_{tag}140"], 140 * BAR)
        ratios[tag] = v_hi / v_lo - 1
    figure("V3", "7.1.2, 2.2", "steering speed at 220 against 140 bar: with the compensator, "
           "without", "independent; faster while refilling",
           f"{100 * ratios['']:+.1f} %, {100 * ratios['nocomp_']:+.1f} %", "prediction",
           abs(ratios[""]) < 0.05 and ratios["nocomp_"] > 0.10,
           "within 5 % with it, more than 10 % without")
    rise = {}
    for run in ("test6_leak", "test6"):
        r = R[run]
        rise[run] = [(r[n][r.at(40.0)] - r[n][r.at(32.0)]) / BAR for n in ("valve.PB.p", "valve.PA.p")]
    a, b = rise["test6_leak"]
    figure("V4", "5.1.3, fig. 29", "leakage P-A/P-B: both pressures rise equally at zero signal",
           "equal rise", f"cylinder 1 {a:+.1f}, cylinder 2 {b:+.1f} bar in 8 s (zero-lap valve "
           f"{max(abs(x) for x in rise['test6']):.2f} bar)", "prediction",
           min(a, b) > 5.0 and abs(a - b) <= 0.2 * 0.5 * (a + b),
           "within 20 % of each other: the pistons stop at slightly different positions")
    r = R["test6"]
    # while the latch holds a command at 0 (the opposite coil's pulse), the spool closes from
    # the side it was open on; past zero it would be on the pulse's side (c * x > 0)
    held_i = [i for i, (c, x) in enumerate(zip(r["spool_cmd.out"], r["pb_clip.out"]))
              if c != 0 and x == 0]
    held = len(held_i)
    opp = max((abs(r["valve.xv"][i]) for i in held_i
               if r["spool_cmd.out"][i] * r["valve.xv"][i] > 0), default=0.0)
    figure("V5", "5.1.2", "push-back: the opposite coil returns the spool to the centre",
           "back to zero", f"spool on the other side while pushed back: at most {1e6 * opp:.2f} um "
           f"({held} samples held at 0)", "input", held > 0 and opp < 1e-6 * r.par["x_vmax"],
           "modelled: the latch pb_latch holds the command at 0")
    thesis = piston_travel(R["test6"])
    lin = piston_travel(R["test6_linear"])
    p = R["test6"].par
    figure("V6", "7.2.2", "steep characteristic next to the dead band: small control margin",
           "small margin", f"the same wire-guidance signals move the pistons {1e3 * thesis:.1f} mm "
           f"(the thesis' shape: exponent {p['n_v']:g}, hysteresis {p['h_v']:g}) against "
           f"{1e3 * lin:.1f} mm (linear)", "prediction", thesis > 1.5 * lin,
           "at least 1.5 times: the exponent and the hysteresis are assumed")
    on, off = R["test1"], R["test1_noff"]
    def back(r):
        moving = [i for i, q in enumerate(r["cbv.P2.q"]) if q > 4 * LPM]
        return mean([r["cbv.P1.p"][i] / BAR for i in moving]) - r.par["p_cbv"] / BAR
    b_on, b_off = back(on), back(off)
    share = (b_on - b_off) / b_on
    figure("V7", "5.2, fig. 30", "counterbalance valve: its flow force sets the back pressure",
           "the main effect", f"back pressure above the setting while steering {b_on:.2f} bar, "
           f"{b_off:.2f} bar without the flow force: {100 * share:.0f} % of it", "prediction",
           share > 0.5, "more than half of the rise above the setting")
    r = R["test1"]
    dt, settle = r.t[1] - r.t[0], 2 * r.par["t_fall"]
    inside, run = [], 0
    for i, (a, b) in enumerate(zip(r["in_y3.out"], r["in_y4.out"])):
        run = run + 1 if abs(a - b) < r.par["db"] else 0   # inside the band, for 2 t_fall
        if run * dt >= settle:
            inside.append(i)
    x_in = max(abs(r["valve.xv"][i]) for i in inside)
    figure("S1", "5.1, fig. 25", "valve signal Y3 - Y4 with a dead band", "closed inside",
           f"largest spool opening {1e6 * x_in:.3g} um with the signal inside the band",
           "input", x_in == 0.0, "after 2 t_fall inside the band")


def char_opening(p, u, rising):
    """The spool opening (fraction of x_vmax) of model.xml's signal chain in steady state:
    the hysteresis (u -+ h_v/2 on a rising/falling signal), the dead band, s^n_v, k_max."""
    uh = u - p["h_v"] / 2 if rising else u + p["h_v"] / 2
    s = max(abs(uh) - p["db"], 0.0) / (1 - p["db"])
    return p["k_max"] * s ** p["n_v"]


def group_characteristic(R):
    """5.1.1, 7.2.2, figs. 27 and 43: the valve's characteristic from slow ramps of Y3."""
    ok, txt = True, []
    for run in ("valve_char", "valve_char_linear"):
        r = R[run]
        p = r.par
        u = [a - b for a, b in zip(r["in_y3.out"], r["in_y4.out"])]
        x = [v / p["x_vmax"] for v in r["valve.xv"]]
        up = [i for i, t in enumerate(r.t) if 0.5 < t < 2.5]
        down = [i for i, t in enumerate(r.t) if 2.5 < t < 4.5]
        u_open = u[next(i for i in up if x[i] > 0)]
        u_close = u[[i for i in down if x[i] > 0][-1]]
        # the opening against the chain's formula at u = 0.3, 0.5, 0.8 on both branches
        err = 0.0
        for lvl in (0.3, 0.5, 0.8):
            for idx, rising in ((up, True), (down, False)):
                i = min(idx, key=lambda k: abs(u[k] - lvl))
                err = max(err, abs(x[i] - char_opening(p, u[i], rising)))
        ok &= (abs(u_open - (p["db"] + p["h_v"] / 2)) < 0.005 and
               abs(u_close - (p["db"] - p["h_v"] / 2)) < 0.005 and err < 0.005)
        i5 = min(up, key=lambda k: abs(u[k] - 0.5))
        txt.append(f"{'linear' if p['n_v'] == 1 else 'thesis'}: opens at {u_open:.3f} rising, "
                   f"closes at {u_close:.3f} falling, {100 * x[i5]:.1f} % of the stroke at 0.5 "
                   f"rising (formula {100 * char_opening(p, u[i5], True):.1f} %)")
    figure("V8", "5.1.1, figs. 27, 43", "valve characteristic: dead band, exponent, hysteresis "
           "(thesis' shape against the linear valve)", "shape only (the curves are lost)",
           "; ".join(txt), "input", ok,
           "the chain's formula within 0.5 % of the stroke, the edges within 0.005")


def piston_travel(r):
    return piston_travel_from(r, r.t[0])


def piston_travel_from(r, t0):
    x = r["artic.P2.x"][r.at(t0):]
    return sum(abs(b - a) for a, b in zip(x, x[1:]))


def speed_at(r, target):
    """Mean piston speed within 0.1 s of the time the accumulator falls to target."""
    i = next(i for i, ti in enumerate(r.t) if ti >= 0.45 and r["acc.P1.p"][i] <= target)
    t0 = r.t[i]
    return mean([abs(x) for x in r.win("artic.P2.v", t0 - 0.1, t0 + 0.1)]), t0


def volume_per_degree(r):
    """A_1 * dx/dtheta (L/deg) by least squares over theta in [0.25, 3] deg."""
    th = [math.degrees(x) for x in r["geom.theta"]]
    idx = [i for i, x in enumerate(th) if 0.25 <= x <= 3.0]
    x = [r["artic.P2.x"][i] for i in idx]
    return abs(slope([th[i] for i in idx], x)) * r.par["A_1"] * 1e3


def dl1(r_cyl, l, th):
    """|dL1/dtheta| of equation 21 (m/rad)."""
    L1 = math.sqrt(l * l + 2 * r_cyl * r_cyl * (1 - math.cos(th)) - 2 * l * r_cyl * math.sin(th))
    return abs(r_cyl * r_cyl * math.sin(th) - l * r_cyl * math.cos(th)) / L1


def group_mechanics(R):
    """3.2, 5.3, 7.2.1: the articulation."""
    r = R["test1"]
    th = [math.degrees(x) for x in r["geom.theta"]]
    figure("M1", "3.2", "steering angle range (assumed +-45 deg)", "-", f"{min(th):.1f}.."
           f"{max(th):.1f} deg", "input", abs(min(th) + 45) < 0.5 and abs(max(th) - 45) < 0.5,
           "the articulation's stops at cylinder 1's extensions at +-45 deg")
    hi = [max(a, b) / BAR for a, b, t_ in zip(r["valve.PA.p"], r["valve.PB.p"], th) if 38 <= abs(t_) <= 44
          and r["artic.P2.v"][th.index(t_)] != 0]
    lo = [max(a, b) / BAR for a, b, t_ in zip(r["valve.PA.p"], r["valve.PB.p"], th) if 5 <= abs(t_) <= 20]
    figure("M2", "5.3", "the cylinder pressure rises towards full angle", "rises",
           f"median {sorted(lo)[len(lo) // 2]:.0f} bar at 5..20 deg, {sorted(hi)[len(hi) // 2]:.0f} "
           f"bar at 38..44 deg", "fit: the friction feedback f_end (x 1.6 at 45 deg)",
           sorted(hi)[len(hi) // 2] > sorted(lo)[len(lo) // 2])
    base, wide = volume_per_degree(R["speed_220"]), volume_per_degree(R["speed_wide"])
    figure("M3", "7.2.1", "cylinders 50 mm wider: volume per degree near zero angle", "+25 %",
           f"{1e3 * base:.3f} -> {1e3 * wide:.3f} cm^3/deg, {100 * (wide / base - 1):+.1f} %",
           "fit: r = 200 mm", abs(wide / base - 1.25) <= 0.02)
    p = r.par
    pct = [100 * (dl1(p["r_cyl"] + 0.05, p["l_cyl"], math.radians(a)) /
                  dl1(p["r_cyl"], p["l_cyl"], math.radians(a)) - 1) for a in (-45, 0, 45)]
    figure("M4", "7.2.1, fig. 42", "the change over the whole angle is not constant",
           "not constant", f"{pct[0]:+.1f} % at -45 deg, {pct[1]:+.1f} % at 0, {pct[2]:+.1f} % "
           "at +45 deg (equation 21)", "prediction", max(pct) - min(pct) > 2.0,
           "more than 2 points of difference over the angle")


def valve_volumes(r):
    large = 0.5 * (integral_abs(r, "valve.PA.q") + integral_abs(r, "valve.PB.q"))
    small = 0.5 * (integral_abs(r, "valve_s.PA.q") + integral_abs(r, "valve_s.PB.q"))
    return large, small


def trace_diff(a, b):
    xa, xb = a["artic.P2.x"], b["artic.P2.x"]
    rng = max(xa) - min(xa)
    rms = math.sqrt(mean([(p - q) ** 2 for p, q in zip(xa, xb)]))
    return rms, rng


def group_double(R):
    """7.2.3: double valves behind one compensator."""
    lg, sm = valve_volumes(R["test6_double"])
    figure("D1", "7.2.3, fig. 50", "wire guidance: all flow through the small valve", "all",
           f"small {1e6 * sm:.1f} cm^3, large {1e6 * lg:.2f} cm^3",
           "fit: the split u_split above the wire guidance's wake-up peak", sm > 0 and lg <= 0.01 * sm)
    r4 = R["test4_double"]
    sat = r4.par["u_split"] * r4.par["q_valve"] / LPM   # the small valve's flow, saturated
    dt = r4.t[1] - r4.t[0]
    held, run = [], 0
    # the command past the split for t_rise or more: the small valve's spool is at its stop
    for i, c in enumerate(r4["pb_clip.out"]):
        run = run + 1 if abs(c) > r4.par["x_split"] else 0
        if run * dt >= r4.par["t_rise"]:
            held.append(i)
    qs = sorted(max(abs(r4["valve_s.PA.q"][i]), abs(r4["valve_s.PB.q"][i])) / LPM for i in held)
    q10, q90 = qs[len(qs) // 10], qs[9 * len(qs) // 10]
    lg4, sm4 = valve_volumes(r4)
    figure("D2", "7.2.3, fig. 48", "free manoeuvring: the large valve active, the small one's "
           "flow constant while the signal is large", "constant small-valve flow",
           f"large {1e3 * lg4:.2f} L, small {1e3 * sm4:.2f} L; small valve {q10:.2f}..{q90:.2f} "
           f"L/min (10th..90th percentile) while the command is large, saturated at {sat:.2f}",
           "prediction", lg4 > sm4 and abs(q10 / sat - 1) < 0.05 and abs(q90 / sat - 1) < 0.05,
           "within 5 % of its saturation flow (reversals excluded by the percentiles)")
    ok, txt = True, []
    for single, double in (("test4", "test4_double"), ("test6", "test6_double")):
        rms, rng = trace_diff(R[single], R[double])
        ok &= rms <= 0.05 * rng
        txt.append(f"{1e3 * rms:.2f} mm rms over {1e3 * rng:.1f} mm ({single})")
    figure("D3", "7.2.3, figs. 49, 51", "the two-valve model follows the piston as the "
           "one-valve model", "as good", ", ".join(txt), "prediction", ok,
           "rms difference within 5 % of the range")


def group_accumulator(R):
    """2.5, 7.2.4: oil used in wire guidance and the sizing formula of section 2.5."""
    r = R["test6"]
    p0, kap = r.par["p0_acc"], r.par["kappa_acc"]
    p1, p2, V0 = r.par["p_low"], r.par["p_high"], r.par["V_acc"]
    figure("A1", "7.2.4, 2.5", "accumulator: volume, precharge, polytropic exponent",
           "1.4 L, 67 bar, 1.5", f"{1e3 * V0:.1f} L, {p0 / BAR:.0f} bar, {kap:g}", "input",
           abs(V0 - 1.4e-3) < 1e-9 and abs(p0 - 67 * BAR) < 1 and kap == 1.5)
    travel = piston_travel(r)
    lin = piston_travel(R["test6_linear"])
    dur = r.t[-1] - r.t[0]
    figure("A2", "7.2.4", "wire guidance: piston travel in 40 s", "17.5 mm",
           f"{1e3 * lin:.1f} mm with the linear valve, {1e3 * travel:.1f} mm with the thesis' "
           "shape (the same signals)", "fit: the spool times, chosen on the linear valve with "
           "its travel in view (README)", abs(lin / 0.0175 - 1) <= 0.25,
           "within 25 %: the wire-guidance signals (figs. 24, 28) are lost, ours are assumed")
    share = (p0 / p1) ** (1 / kap) - (p0 / p2) ** (1 / kap)
    need = travel * r.par["A_1"] * 60.0 / dur / share
    starts = len(cycles(r)[0])
    figure("A3", "7.2.4", "the 1.4 L accumulator is generous for 60 s in the aisle", "generous",
           f"{1e3 * need:.2f} L needed (usable fraction {share:.4f}); {starts} pump starts in "
           f"{dur:.0f} s", "prediction", need < 0.5 * V0 and starts == 0,
           "less than half of it, and no reload in the 40 s")


def group_interference(R):
    """7.2.5: the lift pressure of the rated load (a calculation; the runs lift empty)."""
    p = 1500 * 9.81 / (math.pi * 0.045 ** 2 / 4) / BAR
    figure("I1", "7.2.5", "lifting 1500 kg on a 45 mm piston", "185 bar",
           f"{p:.1f} bar directly, {2 * p:.1f} bar through a 2:1 chain", "fit: the 2:1 chain "
           "(the forks move twice the piston) assumed to explain it", abs(2 * p - 185) < 1.0)


def corrections(r, t0):
    """The loop's corrections starting after t0: (direction +1 right / -1 left, pivot-angle
    change in rad from the start to 0.2 s after the end or to the next start, if sooner,
    duration in s)."""
    spans = []
    for name, d in (("wg_on_r.out", 1), ("wg_on_l.out", -1)):
        on = r[name]
        i = 1
        while i < len(on):
            if on[i] > 0.5 >= on[i - 1]:
                j = i
                while j < len(on) and on[j] > 0.5:
                    j += 1
                spans.append((i, j, d))
                i = j
            i += 1
    spans.sort()
    th = r["geom.theta"]
    out = []
    for k, (i, j, d) in enumerate(spans):
        if r.t[i] < t0:
            continue
        end = r.at(r.t[min(j, len(r.t) - 1)] + 0.2)
        if k + 1 < len(spans):
            end = min(end, spans[k + 1][0])
        out.append((d, th[end] - th[i], r.t[min(j, len(r.t) - 1)] - r.t[i]))
    return out


def zigzag(r, t0=10.0):
    """The steady wire guidance after the capture of the wire (t > t0): pivot-angle sign
    changes, peak-to-peak in the two halves, lateral rms, corrections' median step and the
    share of corrections followed by one in the other direction."""
    i0 = r.at(t0)
    th = [math.degrees(x) for x in r["geom.theta"][i0:]]
    yf = r["veh_yf.out"][i0:]
    half = len(th) // 2
    c = corrections(r, t0)
    steps = sorted(abs(math.degrees(x[1])) for x in c)
    durs = sorted(x[2] for x in c)
    return {
        "signs": sum(1 for a, b in zip(th, th[1:]) if a * b < 0),
        "p2p1": max(th[:half]) - min(th[:half]), "p2p2": max(th[half:]) - min(th[half:]),
        "y_rms": math.sqrt(mean([y * y for y in yf])),
        "n": len(c), "step": steps[len(steps) // 2] if steps else 0.0,
        "dur": durs[len(durs) // 2] if durs else 0.0,
        "travel": piston_travel_from(r, t0),
        "alt": mean([1.0 if a[0] != b[0] else 0.0 for a, b in zip(c, c[1:])]) if len(c) > 1 else 0.0,
    }


def group_zigzag(R):
    """7.1.1, 7.2.1, 7.2.2, test 7, fig. 41: wire guidance in closed loop."""
    r = R["test7"]
    p = r.par
    # the vehicle blocks against the linearised kinematics integrated here from the logged
    # pivot angle (trapezoid over the log's samples)
    th, t = r["geom.theta"], r.t
    L, v = p["L_f"] + p["L_r"], p["v_truck"]
    psi, yf = [0.0], [p["y0_wire"]]
    integ = 0.0
    for k in range(1, len(t)):
        integ += 0.5 * (th[k] + th[k - 1]) * (t[k] - t[k - 1])
        psi.append(v / L * integ + p["L_r"] / L * th[k])
        yf.append(yf[-1] + 0.5 * v * (psi[k] + psi[k - 1]) * (t[k] - t[k - 1]))
    yr = [a - L * b + p["L_r"] * c for a, b, c in zip(yf, psi, th)]
    def dev(a, b):
        return max(abs(x - y) for x, y in zip(a, b)) / (max(b) - min(b))
    d = max(dev(psi, r["veh_psi.out"]), dev(yf, r["veh_yf.out"]), dev(yr, r["veh_yr.out"]))
    # linearisation: sin x ~ x and cos x ~ 1 in the heading rate and the positions
    thm = max(abs(x) for x in th)
    psm = max(abs(x) for x in r["veh_psi.out"])
    lin_err = max(thm ** 2 / 6 + p["L_f"] / L * thm ** 2 / 2, psm ** 2 / 6)
    figure("Z1", "7.1.1", "wire guidance in closed loop: the vehicle's lateral kinematics "
           "(linearised Corke-Ridley model, README)", "-",
           f"blocks against the script's integration: {100 * d:.2f} % of the range; |theta| "
           f"<= {math.degrees(thm):.2f} deg, |psi_f| <= {math.degrees(psm):.2f} deg: "
           f"linearisation error {100 * lin_err:.3f} %", "input", d < 0.01 and lin_err < 0.01,
           "within 1 % (the log's samples against the run's 0.1 ms steps); small angles")
    z = {k: zigzag(R[k]) for k in ("test7", "test7_linear", "test7_cdb", "test7_wide",
                                   "test7_nowake", "test7_nowake_linear")}
    a = z["test7"]
    figure("Z2", "7.1.1, fig. 41", "test 7: tendencies to zigzag, the forklift steering back "
           "and forth along the wire", "zigzag",
           f"the pivot angle changes sign {a['signs']} times in 10..40 s, peak to peak "
           f"{a['p2p1']:.2f} deg (10..25 s), {a['p2p2']:.2f} deg (25..40 s); lateral rms "
           f"{1e3 * a['y_rms']:.1f} mm; piston travel {1e3 * a['travel']:.1f} mm in the 30 s",
           "prediction", a["signs"] >= 6 and a["p2p2"] >= 0.5 * a["p2p1"],
           "at least 6 sign changes in 30 s, not dying out (the second half's peak to peak "
           "at least half the first's)")
    tw = r.par["t_w"]
    figure("Z3", "5.1.2, fig. 28", "a small wire-guidance correction: the wake-up peak, then "
           "the plateau, then the push-back", "peak, plateau, push-back",
           f"median correction {1e3 * a['dur']:.0f} ms, the wake-up alone lasts "
           f"{1e3 * tw:.0f} ms ({a['n']} corrections in 30 s)", "prediction",
           a["dur"] > 1.5 * tw, "longer than 1.5 times the wake-up: a plateau follows it")

    def steep_vs_linear(fid, where, what, a, b):
        figure(fid, where, what, "too large",
               f"median pivot step per correction {a['step']:.3f} against {b['step']:.3f} "
               f"deg; {100 * a['alt']:.0f} % against {100 * b['alt']:.0f} % of corrections "
               f"followed by one the other way ({a['n']}, {b['n']} corrections); peak to peak "
               f"{a['p2p2']:.2f} against {b['p2p2']:.2f} deg", "prediction",
               a["step"] >= 1.5 * b["step"] and a["alt"] > b["alt"],
               "a step at least 1.5 times the linear valve's (the exponent and hysteresis are "
               "assumed), and more alternation")
    steep_vs_linear("Z4", "7.2.2", "ON/OFF corrections near the dead band: the smallest "
                    "correction too large, back and forth (the thesis' characteristic against "
                    "the linear valve)", a, z["test7_linear"])
    c = z["test7_cdb"]
    figure("Z5", "7.1.1", "the zigzag corrected by adjusting the dead-band compensation "
           "(0.02 lower)", "corrected",
           f"median pivot step {c['step']:.3f} against {a['step']:.3f} deg, alternation "
           f"{100 * c['alt']:.0f} % against {100 * a['alt']:.0f} %, lateral rms "
           f"{1e3 * c['y_rms']:.1f} against {1e3 * a['y_rms']:.1f} mm", "prediction",
           c["step"] < a["step"] and c["alt"] < a["alt"] and c["y_rms"] <= 2 * a["y_rms"],
           "both lower, and still on the wire (lateral rms at most twice)")
    w = z["test7_wide"]
    figure("Z6", "7.2.1, 7.3.1", "cylinders 50 mm wider: better control margins in wire "
           "guidance", "better margins",
           f"median pivot step {w['step']:.3f} against {a['step']:.3f} deg, alternation "
           f"{100 * w['alt']:.0f} % against {100 * a['alt']:.0f} %, lateral rms "
           f"{1e3 * w['y_rms']:.1f} against {1e3 * a['y_rms']:.1f} mm", "prediction",
           w["step"] < a["step"] and w["y_rms"] <= 2 * a["y_rms"],
           "a smaller step, still on the wire (lateral rms at most twice)")
    steep_vs_linear("Z7", "7.2.2", "as Z4, the controller without its wake-up peak (ours is "
                    "assumed)", z["test7_nowake"], z["test7_nowake_linear"])


GROUPS = {
    "supply": (group_supply, ["test1", "functions", "test11", "test7"]),
    "valve": (group_valve, ["test11", "speed_220", "speed_140", "speed_nocomp_220",
                            "speed_nocomp_140", "test6", "test6_leak", "test6_linear", "test1",
                            "test1_noff"]),
    "characteristic": (group_characteristic, ["valve_char", "valve_char_linear"]),
    "mechanics": (group_mechanics, ["test1", "speed_220", "speed_wide"]),
    "double_valves": (group_double, ["test4", "test4_double", "test6", "test6_double"]),
    "accumulator": (group_accumulator, ["test6", "test6_linear"]),
    "interference": (group_interference, []),
    "zigzag": (group_zigzag, ["test7", "test7_linear", "test7_cdb", "test7_wide",
                              "test7_nowake", "test7_nowake_linear"]),
}


def evaluate(outdir, names):
    ROWS.clear()
    FAILED.clear()
    VERDICT.clear()
    for g in names:
        fn, runs = GROUPS[g]
        fn({n: Res(os.path.join(outdir, n + ".json")) for n in runs})
    return not FAILED


def markdown():
    order = "PVSMDAIZ"
    rows = sorted(ROWS, key=lambda r: (order.index(r[0][0]), int(r[0][1:])))
    out = ["| id | thesis | figure | thesis' value | hoplite | kind |",
           "|---|---|---|---|---|---|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def moved(now, before):
    """The Markdown table of the figures whose hoplite value differs between two evaluations
    (ROWS and VERDICT of each): the linear valve (before) and the thesis' shape (now)."""
    def verdict(kind, ok):
        if kind.startswith("prediction"):
            return "agrees" if ok else "disagrees"
        return "holds" if ok else "fails"
    b_rows = {r[0]: r for r in before[0]}
    out = ["| id | figure | linear valve | thesis' characteristic | check |",
           "|---|---|---|---|---|"]
    for r in sorted(now[0], key=lambda r: ("PVSMDAIZ".index(r[0][0]), int(r[0][1:]))):
        b = b_rows.get(r[0])
        if b is None or b[4] == r[4]:
            continue
        out.append(f"| {r[0]} | {r[2]} | {b[4]} | {r[4]} | {verdict(r[5], before[1][r[0]])} "
                   f"-> {verdict(r[5], now[1][r[0]])} |")
    return "\n".join(out) + "\n"


def main(argv):
    opts = {"--jobs": "1", "--plugin": None}
    args = []
    i = 1
    while i < len(argv):
        if argv[i] in opts:
            opts[argv[i]] = argv[i + 1]
            i += 2
        else:
            args.append(argv[i])
            i += 1
    if args[:1] == ["list"]:
        for n, (sc, stop, sets) in PLAN.items():
            print(f"run   {n:18s} scenarios/{sc}.csv, {stop:g} s, {' '.join(sets)}")
        for n, (_, runs) in GROUPS.items():
            print(f"group {n:18s} {', '.join(runs)}")
        return 0
    if len(args) != 3 or args[0] not in ("run", "check", "table", "moved"):
        print(__doc__, file=sys.stderr)
        return 2
    cmd, hoplite, what = args
    if cmd == "run":
        os.makedirs(what, exist_ok=True)
        t0 = time.monotonic()
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        walls = run_all(hoplite, what, list(PLAN), opts["--plugin"], int(opts["--jobs"]))
        total = time.monotonic() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
        sim = sum(PLAN[n][1] for n in PLAN)
        for n, w in walls.items():
            print(f"run   {n:18s} {PLAN[n][1]:5.1f} s simulated in {w:6.3f} s")
        print(f"all {len(PLAN)} runs: {sim:.1f} s simulated in {total:.2f} s wall "
              f"({opts['--jobs']} jobs), {cpu:.2f} s CPU; load average "
              f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        return 0 if evaluate(what, list(GROUPS)) else 1
    if cmd == "table":
        # every run in a temporary folder, then the README's table on standard output
        with tempfile.TemporaryDirectory() as tmp:
            run_all(hoplite, tmp, list(PLAN), opts["--plugin"], int(opts["--jobs"]))
            sys.stdout = sys.stderr  # the checks' lines go to stderr
            ok = evaluate(tmp, list(GROUPS))
            sys.stdout = sys.__stdout__
        sys.stdout.write(markdown())
        return 0 if ok else 1
    if cmd == "moved":
        # every run with the default and with the linear valve, then the rows that moved
        with tempfile.TemporaryDirectory() as tmp:
            res = []
            for sub, extra in (("linear", LINEAR), ("now", ())):
                os.makedirs(os.path.join(tmp, sub))
                run_all(hoplite, os.path.join(tmp, sub), list(PLAN), opts["--plugin"],
                        int(opts["--jobs"]), extra)
                sys.stdout = sys.stderr
                ok = evaluate(os.path.join(tmp, sub), list(GROUPS))
                sys.stdout = sys.__stdout__
                res.append((list(ROWS), dict(VERDICT)))
        sys.stdout.write(moved(res[1], res[0]))
        return 0 if ok else 1
    if what not in GROUPS:
        print(f"no group '{what}'; the groups are {', '.join(GROUPS)}", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        run_all(hoplite, tmp, GROUPS[what][1], opts["--plugin"], int(opts["--jobs"]))
        return 0 if evaluate(tmp, [what]) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
