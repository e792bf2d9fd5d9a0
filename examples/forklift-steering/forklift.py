#!/usr/bin/env python3
"""Run the forklift steering example's scenarios and variants with hoplite and check the
thesis' findings from the results (README.md lists them with their sections).

  forklift.py run HOPLITE OUTDIR [--jobs N] [--plugin SO]
      every run of PLAN into OUTDIR/<run>.json, the wall time of each and of all, then
      every check (exit 1 if one fails)
  forklift.py check HOPLITE CHECK [--plugin SO]
      only the runs CHECK needs, in a temporary folder, then that check (the meson tests)
  forklift.py list
      the runs and the checks

A run is model.xml with one scenario trace (scenarios/<scenario>.csv, played by the
signal.table blocks in_*) and the variant's parameters, set with --set.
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
TABLES = ["in_y3", "in_y4", "in_y7", "in_y31", "in_lift", "in_p_lift", "in_fric"]
BAR = 1e5
LPM = 1e-3 / 60.0  # m^3/s per L/min
SPEED = ["charge_speed.k=0"]  # pump off: the accumulator alone feeds the valve

# run name: (scenario, stop time in s, --set overrides)
PLAN = {
    "test1": ("test1", 34.0, []),
    "test4": ("test4", 24.0, ["p_acc0=140 bar"]),
    "test4_double": ("test4", 24.0, ["p_acc0=140 bar", "u_split=0.18"]),
    "test6": ("test6", 40.0, ["p_acc0=230 bar"]),
    "test6_leak": ("test6", 40.0, ["p_acc0=230 bar", "ov_p=-0.002 mm"]),
    "test6_double": ("test6", 40.0, ["p_acc0=230 bar", "u_split=0.18"]),
    "test11": ("test11", 8.0, []),
    "speed_220": ("speed", 2.5, ["p_acc0=240 bar"] + SPEED),
    "speed_140": ("speed", 2.5, ["p_acc0=160 bar"] + SPEED),
    "speed_nocomp_220": ("speed", 2.5, ["p_acc0=240 bar", "p_comp=1000 bar"] + SPEED),
    "speed_nocomp_140": ("speed", 2.5, ["p_acc0=160 bar", "p_comp=1000 bar"] + SPEED),
    "speed_wide": ("speed", 2.5, ["p_acc0=240 bar", "r_cyl=0.25 m"] + SPEED),
}


def hoplite_cmd(hoplite, name, out, plugin):
    scenario, stop, sets = PLAN[name]
    cmd = [hoplite, "run", MODEL, "-o", out, "--stop", repr(stop)]
    for t in TABLES:
        cmd += ["--set", f"{t}.file=scenarios/{scenario}.csv"]
    for s in sets:
        cmd += ["--set", s]
    if plugin:
        cmd += ["--plugin", plugin]
    return cmd


def run_all(hoplite, outdir, names, plugin=None, jobs=1):
    """Runs `names` into outdir; returns {name: wall seconds}. Raises on a failed run."""
    def one(name):
        out = os.path.join(outdir, name + ".json")
        t0 = time.monotonic()
        p = subprocess.run(hoplite_cmd(hoplite, name, out, plugin), capture_output=True,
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


# ----------------------------------------------------------------------------- checks ---

def check_reloads(R):
    """Test 1: the pump logic charges to p_high, stops, restarts only below p_low."""
    r = R["test1"]
    p, c, n = r["acc.P1.p"], r["logic.out"], r["motor.out"]
    p_low, p_high, n_ch = r.par["p_low"], r.par["p_high"], r.par["n_charge"]
    ons = [i for i in range(1, len(c)) if c[i - 1] < 0.5 <= c[i]]
    offs = [i for i in range(1, len(c)) if c[i] < 0.5 <= c[i - 1]]
    cycles = sum(1 for i in ons if any(j > i for j in offs))
    ok = report(cycles >= 2, f"reloads: {len(ons)} pump starts, {len(offs)} stops, {cycles} "
                f"full cycles in {r.t[-1]:.0f} s (need >= 2)")
    on_p = [p[i] / BAR for i in ons]
    off_p = [p[i] / BAR for i in offs]
    ok &= report(all(abs(x - p_low / BAR) <= 1.5 for x in on_p),
                 "reloads: starts at " + ", ".join(f"{x:.2f}" for x in on_p) +
                 f" bar (p_low {p_low / BAR:.0f} bar, within 1.5 bar)")
    ok &= report(all(abs(x - p_high / BAR) <= 1.5 for x in off_p),
                 "reloads: stops at " + ", ".join(f"{x:.2f}" for x in off_p) +
                 f" bar (p_high {p_high / BAR:.0f} bar, within 1.5 bar)")
    # off: the accumulator never gains pressure; the motor stops 0.3 s after the command
    dt = r.t[1] - r.t[0]
    lag = int(0.3 / dt) + 1
    rise_off = max((p[i] - p[i - 1] for i in range(lag, len(p))
                    if all(x < 0.5 for x in c[i - lag:i + 1])), default=0.0)
    spin_off = max((n[i] for i in range(lag, len(n)) if all(x < 0.5 for x in c[i - lag:i + 1])),
                   default=0.0)
    spin_on = min((n[i] for i in range(lag, len(n)) if all(x >= 0.5 for x in c[i - lag:i + 1])),
                  default=n_ch)
    ok &= report(rise_off <= 0.05 * BAR and spin_off <= 0.01 * n_ch and spin_on >= 0.99 * n_ch,
                 f"reloads: pump off -> largest pressure step {rise_off / BAR:.3f} bar, motor "
                 f"{spin_off:.3g} rad/s; pump on -> motor >= {spin_on:.1f} rad/s "
                 f"(1560 rpm = {n_ch:.1f} rad/s)")
    return ok


def check_max_flow(R):
    """Test 11: maximum signal gives about 12.1 L/min; the accumulator falls, pump on."""
    r = R["test11"]
    a1 = r.par["A_1"]
    idx = [i for i, ti in enumerate(r.t) if ti >= 4.0 and r["in_y4.out"][i] > 0.99
           and abs(r["geom.theta"][i]) < math.radians(20)]
    ok = report(len(idx) > 10, f"max_flow: {len(idx)} samples with Y4 = 1, |theta| < 20 deg")
    if not ok:
        return False
    q = [a1 * abs(r["artic.P2.v"][i]) / LPM for i in idx]
    qv = [abs(r["valve.PB.q"][i]) / LPM for i in idx]
    tt = [r.t[i] for i in idx]
    pa = [r["acc.P1.p"][i] / BAR for i in idx]
    qp = [r["pump.P2.q"][i] / LPM for i in idx]
    pump_on = all(r["logic.out"][i] > 0.5 for i in idx)
    k = r.par["k_max"]
    ok &= report(abs(mean(q) / 12.13 - 1) <= 0.05,
                 f"max_flow: cylinder flow {mean(q):.2f} L/min (min {min(q):.2f}, max "
                 f"{max(q):.2f}; valve port {mean(qv):.2f}) from {tt[0]:.2f} to {tt[-1]:.2f} s;"
                 f" thesis 12.13 L/min, {100 * mean(q) / 20:.0f} % of the valve's 20 L/min "
                 f"(k_max {k})")
    ok &= report(pump_on and slope(tt, pa) < 0,
                 f"max_flow: pump {'on' if pump_on else 'NOT on'} throughout, delivering "
                 f"{mean(qp):.2f} L/min; accumulator {pa[0]:.1f} -> {pa[-1]:.1f} bar "
                 f"({slope(tt, pa):.1f} bar/s)")
    return ok


def speed_at(r, target):
    """Mean piston speed within 0.1 s of the time the accumulator falls to target."""
    i = next(i for i, ti in enumerate(r.t) if ti >= 0.45 and r["acc.P1.p"][i] <= target)
    t0 = r.t[i]
    v = [abs(x) for x in r.win("artic.P2.v", t0 - 0.1, t0 + 0.1)]
    return mean(v), t0


def check_compensator(R):
    """7.1.2: with the compensator the speed does not depend on the supply pressure."""
    ok = True
    ratios = {}
    for tag in ("", "nocomp_"):
        v_hi, t_hi = speed_at(R[f"speed_{tag}220"], 220 * BAR)
        v_lo, t_lo = speed_at(R[f"speed_{tag}140"], 140 * BAR)
        ratios[tag] = v_hi / v_lo
        print(f"      compensator {'off' if tag else 'on '}: piston speed {1e3 * v_hi:.2f} mm/s "
              f"at 220 bar (t = {t_hi:.2f} s), {1e3 * v_lo:.2f} mm/s at 140 bar "
              f"(t = {t_lo:.2f} s): change {100 * (ratios[tag] - 1):+.1f} %")
    ok &= report(abs(ratios[""] - 1) < 0.05, f"compensator: with it the speed changes "
                 f"{100 * (ratios[''] - 1):+.2f} % between 140 and 220 bar (limit 5 %)")
    ok &= report(ratios["nocomp_"] - 1 > 0.10, f"compensator: without it (spring 1000 bar, "
                 f"never throttles) {100 * (ratios['nocomp_'] - 1):+.1f} % (need > 10 %)")
    return ok


def check_leakage(R):
    """5.1.3: zero valve signal, both cylinder pressures rise with the negative overlap."""
    ok = True
    t0, t1 = 32.0, 40.0
    for run, leak in (("test6_leak", True), ("test6", False)):
        r = R[run]
        sig = max(abs(x) for x in r.win("spool_cmd.out", t0, t1))
        rise = [(r[n][r.at(t1)] - r[n][r.at(t0)]) / BAR for n in ("valve.PB.p", "valve.PA.p")]
        txt = (f"leakage: {run} (overlap P-A/P-B {1e3 * r.par['ov_p']:.3f} mm), valve command "
               f"{sig:.1g} from {t0:.0f} to {t1:.0f} s: cylinder 1 {rise[0]:+.2f} bar, "
               f"cylinder 2 {rise[1]:+.2f} bar")
        if leak:
            ok &= report(sig == 0 and min(rise) > 10.0, txt + " (need both > +10 bar)")
        else:
            ok &= report(sig == 0 and max(abs(x) for x in rise) < 1.0, txt + " (need |.| < 1 bar)")
    return ok


def valve_volumes(r):
    large = 0.5 * (integral_abs(r, "valve.PA.q") + integral_abs(r, "valve.PB.q"))
    small = 0.5 * (integral_abs(r, "valve_s.PA.q") + integral_abs(r, "valve_s.PB.q"))
    return large, small


def trace_diff(a, b):
    xa, xb = a["artic.P2.x"], b["artic.P2.x"]
    rng = max(xa) - min(xa)
    rms = math.sqrt(mean([(p - q) ** 2 for p, q in zip(xa, xb)]))
    return rms, max(abs(p - q) for p, q in zip(xa, xb)), rng


def check_double_valves(R):
    """7.2.3: wire guidance on the small valve only, large flows on the large one."""
    ok = True
    lg, sm = valve_volumes(R["test6_double"])
    ok &= report(sm > 0 and lg <= 0.01 * sm,
                 f"double_valves: wire guidance: small valve {1e3 * sm:.4f} L, large valve "
                 f"{1e3 * lg:.6f} L (need large <= 1 % of small)")
    r4 = R["test4_double"]
    lg4, sm4 = valve_volumes(r4)
    qmax_l = max(abs(x) for x in r4["valve.PA.q"] + r4["valve.PB.q"]) / LPM
    qmax_s = max(abs(x) for x in r4["valve_s.PA.q"] + r4["valve_s.PB.q"]) / LPM
    ok &= report(lg4 > sm4 and qmax_l > qmax_s,
                 f"double_valves: free manoeuvring: large valve {1e3 * lg4:.3f} L, peak "
                 f"{qmax_l:.2f} L/min; small valve {1e3 * sm4:.3f} L, peak {qmax_s:.2f} L/min")
    for single, double in (("test4", "test4_double"), ("test6", "test6_double")):
        rms, worst, rng = trace_diff(R[single], R[double])
        ok &= report(rms <= 0.05 * rng,
                     f"double_valves: piston trace {double} vs {single}: rms {1e3 * rms:.2f} mm,"
                     f" largest {1e3 * worst:.2f} mm, over a range of {1e3 * rng:.1f} mm "
                     f"(need rms <= 5 % of the range)")
    return ok


def volume_per_degree(r):
    """A_1 * dx/dtheta (L/deg) by least squares over theta in [0.25, 3] deg."""
    th = [math.degrees(x) for x in r["geom.theta"]]
    idx = [i for i, x in enumerate(th) if 0.25 <= x <= 3.0]
    x = [r["artic.P2.x"][i] for i in idx]
    return abs(slope([th[i] for i in idx], x)) * r.par["A_1"] * 1e3, len(idx)


def check_wider_cylinders(R):
    """7.2.1: 50 mm wider on each side: +25 % volume per degree near zero angle."""
    base, nb = volume_per_degree(R["speed_220"])
    wide, nw = volume_per_degree(R["speed_wide"])
    ratio = wide / base
    return report(abs(ratio - 1.25) <= 0.02,
                  f"wider_cylinders: {1e3 * base:.3f} cm^3/deg at r = "
                  f"{1e3 * R['speed_220'].par['r_cyl']:.0f} mm ({nb} samples), "
                  f"{1e3 * wide:.3f} cm^3/deg at r = {1e3 * R['speed_wide'].par['r_cyl']:.0f} mm"
                  f" ({nw} samples): {100 * (ratio - 1):+.1f} % (thesis +25 %)")


def check_accumulator_sizing(R):
    """7.2.4: oil used in wire guidance and the sizing formula of section 2.5."""
    r = R["test6"]
    p0, kap = r.par["p0_acc"], r.par["kappa_acc"]
    p1, p2, V0 = r.par["p_low"], r.par["p_high"], r.par["V_acc"]
    x = r["artic.P2.x"]
    travel = sum(abs(b - a) for a, b in zip(x, x[1:]))
    dur = r.t[-1] - r.t[0]
    v_piston = travel * r.par["A_1"]
    v_acc = r["acc.V_oil"][0] - r["acc.V_oil"][-1]
    share = (p0 / p1) ** (1 / kap) - (p0 / p2) ** (1 / kap)  # usable fraction of V0
    need = v_piston * 60.0 / dur / share
    need_acc = v_acc * 60.0 / dur / share
    thesis = 0.0175 * r.par["A_1"] * 60.0 / 40.0 / share
    c = r["logic.out"]
    starts = sum(1 for i in range(1, len(c)) if c[i - 1] < 0.5 <= c[i])
    print(f"      accumulator: piston travel {1e3 * travel:.1f} mm in {dur:.0f} s (thesis "
          f"17.5 mm in 40 s), oil {1e6 * v_piston:.1f} cm^3 by the pistons, "
          f"{1e6 * v_acc:.1f} cm^3 out of the accumulator; usable fraction "
          f"(p0/p1)^(1/n) - (p0/p2)^(1/n) = {share:.4f}")
    ok = report(starts == 0 and min(r["acc.P1.p"]) > p1,
                f"accumulator: no pump start in {dur:.0f} s of wire guidance (accumulator "
                f"{r['acc.P1.p'][0] / BAR:.0f} -> {r['acc.P1.p'][-1] / BAR:.1f} bar, lowest "
                f"{min(r['acc.P1.p']) / BAR:.1f} bar)")
    ok &= report(need < 0.5 * V0 and need_acc < 0.5 * V0,
                 f"accumulator: 60 s in the aisle needs V0 = {1e3 * need:.3f} L (from the pistons),"
                 f" {1e3 * need_acc:.3f} L (from the accumulator), {1e3 * thesis:.3f} L with the "
                 f"thesis' 17.5 mm; installed {1e3 * V0:.1f} L: generous (need < half)")
    return ok


CHECKS = {
    "reloads": (check_reloads, ["test1"]),
    "max_flow": (check_max_flow, ["test11"]),
    "compensator": (check_compensator, ["speed_220", "speed_140", "speed_nocomp_220",
                                        "speed_nocomp_140"]),
    "leakage": (check_leakage, ["test6", "test6_leak"]),
    "double_valves": (check_double_valves, ["test4", "test4_double", "test6",
                                            "test6_double"]),
    "wider_cylinders": (check_wider_cylinders, ["speed_220", "speed_wide"]),
    "accumulator_sizing": (check_accumulator_sizing, ["test6"]),
}


def evaluate(outdir, names):
    ok = True
    for c in names:
        fn, runs = CHECKS[c]
        R = {n: Res(os.path.join(outdir, n + ".json")) for n in runs}
        ok &= fn(R)
    return ok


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
        for n, (s, stop, sets) in PLAN.items():
            print(f"run   {n:18s} scenarios/{s}.csv, {stop:g} s, {' '.join(sets)}")
        for n, (_, runs) in CHECKS.items():
            print(f"check {n:18s} {', '.join(runs)}")
        return 0
    if len(args) != 3 or args[0] not in ("run", "check"):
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
        return 0 if evaluate(what, list(CHECKS)) else 1
    if what not in CHECKS:
        print(f"no check '{what}'; the checks are {', '.join(CHECKS)}", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        run_all(hoplite, tmp, CHECKS[what][1], opts["--plugin"])
        return 0 if evaluate(tmp, [what]) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
