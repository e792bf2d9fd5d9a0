#!/usr/bin/env python3
"""What the telehandler example must show (issue 8), read from hoplite's results.

  check.py HOPLITE CASE [MODEL]   CASE: idle_lift_apl | lowering_apl | kinematics |
                                        forks_disturb | flow_sharing
                                  MODEL: the netlist (default: model.xml here)

Each case runs a scenario of model.xml with the hoplite program (scenarios/*.args), reads
the results JSON and checks one finding of the paper (shared/seeds/001): section 5.2 for
the boom cycle, 2.3 / fig. 7 for the kinematics, 5.3 for the forks cycle, 2.2 (the
post-compensated valves) for flow sharing. The figures it saw go to stderr ("figure:
..."). Exit 0 when the finding holds, 1 when not.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
BAR = 1e5
P_MAX = 350 * BAR          # table 2's p_max, the paper's reference
P_APL = 210 * BAR          # model.xml p_apl
P_TANK = 1 * BAR           # absolute pressures: gauge = p - 1 bar
DEG = 180.0 / math.pi
TBA_STROKE = 1.079256      # model.xml stroke_1: the boom from -2 deg to 68 deg
failed = []
model = os.path.join(HERE, "model.xml")


def check(cond, text):
    sys.stderr.write("%s %s\n" % ("ok  " if cond else "FAIL", text))
    if not cond:
        failed.append(text)


def figure(text):
    sys.stderr.write("figure: %s\n" % text)


def scenario_args(name):
    args = []
    with open(os.path.join(HERE, "scenarios", name + ".args")) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                opt, _, val = line.partition(" ")
                args += [opt, val] if val else [opt]
    return args


def run(hoplite, scenario):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "results.json")
        cmd = [hoplite, "run", model, "-o", out]
        r = subprocess.run(cmd + scenario_args(scenario), capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            raise SystemExit("hoplite run failed with exit code %d" % r.returncode)
        with open(out) as f:
            res = json.load(f)
    check(res["simulation"]["complete"], "the %s run is complete" % scenario)
    return res


class Trace:
    def __init__(self, res):
        self.t = res["time"]
        self.v = {k: d["values"] for k, d in res["variables"].items()}

    def window(self, name, t0, t1):
        return [x for t, x in zip(self.t, self.v[name]) if t0 <= t <= t1]

    def mean(self, name, t0, t1):
        w = self.window(name, t0, t1)
        return sum(w) / len(w)

    def at(self, name, t):
        i = min(range(len(self.t)), key=lambda k: abs(self.t[k] - t))
        return self.v[name][i]


def case_idle_lift_apl(hoplite):
    """5.2: idle at 0.07 p_max (DPL); lifting with delivery - LS near 0.07 p_max at
    (nearly) full displacement; at the TBA's end of stroke the APL holds the delivery."""
    tr = Trace(run(hoplite, "boom"))
    idle = tr.mean("pump.P2.p", 0.3, 0.95) - P_TANK
    figure("idle delivery pressure %.2f bar = %.4f p_max" % (idle / BAR, idle / P_MAX))
    check(abs(idle / P_MAX - 0.07) < 0.005, "idle delivery held at 0.07 p_max by the DPL")
    margin = [p - l for p, l in zip(tr.window("pump.P2.p", 3.0, 10.0),
                                    tr.window("pump.PREF.p", 3.0, 10.0))]
    mm, lo, hi = sum(margin) / len(margin), min(margin), max(margin)
    figure("lifting 3..10 s: delivery - LS mean %.2f bar (%.4f p_max), range %.2f..%.2f bar"
           % (mm / BAR, mm / P_MAX, lo / BAR, hi / BAR))
    check(abs(mm / P_MAX - 0.07) < 0.01, "lifting: delivery - LS near 0.07 p_max")
    check(hi - lo < 0.01 * P_MAX, "lifting: delivery - LS fairly constant")
    eps = tr.mean("pump.eps", 3.0, 10.0)
    v = -tr.mean("mech.A1.v", 3.0, 10.0)
    figure("lifting: pump displacement %.3f of max, TBA speed %.3f m/s" % (eps, v))
    check(eps > 0.85, "lifting: the pump works at (nearly) full displacement")
    # end of stroke, command still on (lift 1..13 s)
    x_end = tr.at("mech.A1.x", 12.5)
    p_end = tr.at("pump.P2.p", 12.5)
    figure("at 12.5 s: TBA x = %.4f m, delivery %.2f bar, LS %.2f bar"
           % (x_end, p_end / BAR, tr.at("pump.PREF.p", 12.5) / BAR))
    check(x_end < -(TBA_STROKE - 0.005), "the TBA has completed its outward travel")
    check(abs(p_end - P_APL) < 0.02 * P_APL, "at the end of stroke the APL holds the delivery")
    check(tr.at("pump.eps", 12.5) < 0.2, "... with the pump off-stroked")


def case_lowering_apl(hoplite):
    """5.2: lowering is overrunning, yet the OVC4 back pressure in the TBA's bore drives the
    pump into APL regulation at partial displacement; the boom lowers at about 0.16 m/s."""
    tr = Trace(run(hoplite, "boom"))
    # the bore pressure that lifted the boom through the same angle (lift: 3..10 s)
    lift = [(a, p) for t, a, p in zip(tr.t, tr.v["mech.phi_1"], tr.v["ovc4.P1.p"])
            if 3.0 <= t <= 10.0]
    low = [(a, p) for t, a, p in zip(tr.t, tr.v["mech.phi_1"], tr.v["ovc4.P1.p"])
           if 16.5 <= t <= 21.5]
    excess = []
    for a, p in low:
        near = [q for b, q in lift if abs(b - a) < 0.5 / DEG]
        if near:
            excess.append(p - sum(near) / len(near))
    hold = tr.mean("ovc4.P1.p", 16.5, 21.5) - sum(excess) / len(excess)
    bore = tr.mean("ovc4.P1.p", 16.5, 21.5)
    deliv = tr.mean("pump.P2.p", 16.5, 21.5)
    eps = tr.mean("pump.eps", 16.5, 21.5)
    speed = tr.mean("mech.A1.v", 16.5, 21.5)
    margin = deliv - tr.mean("pump.PREF.p", 16.5, 21.5)
    figure("lowering 16.5..21.5 s: TBA bore %.1f bar (lifting through the same angles: "
           "%.1f bar), delivery "
           "%.1f bar, delivery - LS %.1f bar (%.3f p_max), displacement %.3f, speed %.3f m/s"
           % (bore / BAR, hold / BAR, deliv / BAR, margin / BAR, margin / P_MAX, eps, speed))
    check(speed > 0.05, "the boom lowers (TBA retracts)")
    check(abs(speed - 0.16) < 0.02, "... at about 0.16 m/s (5.2)")
    check(tr.at("mech.A1.F", 18.0) > 0.0, "the load pushes the TBA in: overrunning")
    check(len(excess) > 100 and min(excess) > 50 * BAR,
          "OVC4's back pressure: bore pressure lowering > lifting at the same angle + 50 bar")
    check(abs(deliv - P_APL) < 0.02 * P_APL, "the pump regulates at the APL setting")
    check(0.5 < eps < 0.95, "... at partial displacement")
    check(margin < 0.07 * P_MAX, "... with delivery - LS below the DPL margin")


def case_kinematics(hoplite):
    """2.3, fig. 7: over the boom's full travel (about 70 deg, 2.1) with the forks kept
    level by the FLA, the forks lever ratio lies between about 4.6 and 5.1 and the levelling
    error is at most about 1.4 deg."""
    tr = Trace(run(hoplite, "boom"))
    phi1 = tr.v["mech.phi_1"]
    lo, hi = min(phi1), max(phi1)
    figure("boom travel %.2f .. %.2f deg" % (lo * DEG, hi * DEG))
    check(lo < -1.9 / DEG and hi > 67.9 / DEG, "the boom travels its full -2 .. 68 deg")
    # while the boom travels: the TBA off its end stops by more than 5 mm (the impacts at
    # the stops swing the forks, reported apart)
    x = tr.v["mech.A1.x"]
    moving = [-(TBA_STROKE - 0.005) < xx < -0.005 for xx in x]
    ang = [a for a, m in zip(phi1, moving) if m]
    ratio = [r for r, m in zip(tr.v["mech.ratio_3"], moving) if m]
    figure("forks lever ratio %.3f .. %.3f while the boom travels %.2f .. %.2f deg (%d "
           "samples)" % (min(ratio), max(ratio), min(ang) * DEG, max(ang) * DEG, len(ratio)))
    check(len(ratio) > 1000 and max(ang) - min(ang) > 69.0 / DEG,
          "the boom travels for most of the cycle, over (nearly) all of its range")
    check(min(ratio) > 4.55 and max(ratio) < 5.15,
          "forks lever ratio within about 4.6 .. 5.1 (+-0.05) over the full travel")
    check(max(ratio) - min(ratio) > 0.3, "... and it varies with the boom angle")
    # levelling error gamma(alpha) (eq. 8): the forks' absolute angle from its start
    phi3 = tr.v["mech.phi_3"]
    err = max(abs(p - phi3[0]) for p, m in zip(phi3, moving) if m) * DEG
    err_all = max(abs(p - phi3[0]) for p in phi3) * DEG
    fa = tr.v["mech.L_3"]
    figure("levelling error max %.3f deg over the travel, %.3f deg including the end-stop "
           "impacts; FA length %.4f .. %.4f m" % (err, err_all, min(fa), max(fa)))
    check(err <= 1.4, "levelling error at most 1.4 deg over the full travel")
    check(max(fa) - min(fa) > 0.1, "the FA is moved by the FLA (automatic levelling)")
    # the forks four-bar: its coupler FH carries the forks' weight and load while the boom
    # travels (at the bottom impact the load's inertia reverses it for a moment)
    fc = [f for f, m in zip(tr.v["mech.F_c1"], moving) if m]
    fc_all = tr.v["mech.F_c1"]
    figure("forks coupler FH force %.0f .. %.0f N while the boom travels (%.0f .. %.0f N "
           "including the end-stop impacts)" % (min(fc), max(fc), min(fc_all), max(fc_all)))
    check(min(fc) > 1e4, "the coupler FH carries the load in compression while the boom travels")


def case_forks_disturb(hoplite):
    """5.3: with the boom held, feeding the forks actuator pressurises the levelling actuator,
    whose thrust disturbs the boom: visible in the boom's trace."""
    tr = Trace(run(hoplite, "forks"))
    def span(name, t0, t1, s=1.0):
        w = tr.window(name, t0, t1)
        return (max(w) - min(w)) * s
    idle_p = span("ovc4.P1.p", 0.5, 0.95, 1 / BAR)
    feed_p = span("ovc4.P1.p", 1.0, 3.0, 1 / BAR)
    idle_a = span("mech.phi_1", 0.5, 0.95, DEG)
    feed_a = span("mech.phi_1", 1.0, 3.0, DEG)
    fla = max(tr.window("ovc2.P1.p", 10.0, 12.5)) / BAR
    phi2 = tr.window("mech.phi_3", 0.0, 19.0)
    figure("TBA bore pressure span: idle %.3f bar, forks fed %.2f bar; boom angle span: "
           "idle %.4f deg, forks fed %.4f deg; FLA bore max %.1f bar while closing; forks "
           "%.1f .. %.1f deg" % (idle_p, feed_p, idle_a, feed_a, fla, min(phi2) * DEG,
                                 max(phi2) * DEG))
    check(abs(max(phi2) - min(phi2) - 140.0 / DEG) < 10.0 / DEG,
          "the forks open and close, swinging about 140 deg (2.1)")
    check(fla > 50.0, "feeding the FA bore pressurises the FLA bore (line C2a)")
    check(feed_p > 10.0 * max(idle_p, 0.1), "the boom's bore pressure is disturbed")
    check(feed_a > 5.0 * max(idle_a, 1e-3), "the disturbance is visible in the boom angle")


def case_flow_sharing(hoplite):
    """2.2: both directional valves are post-compensated, "to prevent loss of controllability
    in case of flow saturation". The boom lifts (PDCV1 fully open) and the forks close (PDCV2
    at 0.6 of its stroke) together, demanding more than the pump delivers: the pump is at
    full displacement and cannot hold its DPL margin, yet both actuators keep moving, the
    two sections meter at the same pressure drop (each compensator holds its chamber M at
    the highest LS pressure + p_comp), so their flows divide in the ratio of their metering
    openings."""
    tr = Trace(run(hoplite, "sharing"))
    # alone (the boom lifting, PDCV2 closed) and together (the forks' spool settled)
    a0, a1, t0, t1 = 2.5, 2.95, 3.3, 4.4
    def drop(i, u0, u1):
        return (tr.mean("meter%d.P1.p" % i, u0, u1) - tr.mean("meter%d.P2.p" % i, u0, u1))
    q1_alone = tr.mean("meter1.P2.q", a0, a1)
    dp_alone = drop(1, a0, a1)
    q1, q2 = tr.mean("meter1.P2.q", t0, t1), tr.mean("meter2.P2.q", t0, t1)
    o1, o2 = tr.mean("open1.out", t0, t1), tr.mean("open2.out", t0, t1)
    dp1, dp2 = drop(1, t0, t1), drop(2, t0, t1)
    # what the forks' opening would take at the metering drop the boom had alone
    q2_demand = q1_alone * o2 / tr.mean("open1.out", a0, a1)
    q_pump = tr.mean("pump.P2.q", t0, t1)
    eps = tr.mean("pump.eps", t0, t1)
    margin = tr.mean("pump.P2.p", t0, t1) - tr.mean("ls_shuttle.P3.p", t0, t1)
    v_tba = -tr.mean("mech.A1.v", t0, t1)
    v_fa = -(tr.at("mech.A3.x", t1) - tr.at("mech.A3.x", t0)) / (t1 - t0)
    lpm = 60e3
    figure("boom alone (%.2f..%.2f s): %.1f L/min at a metering drop of %.2f bar; the "
           "forks' opening would add %.1f L/min: demand %.1f L/min, pump %.1f L/min"
           % (a0, a1, q1_alone * lpm, dp_alone / BAR, q2_demand * lpm,
              (q1_alone + q2_demand) * lpm, q_pump * lpm))
    figure("together (%.2f..%.2f s): pump displacement %.3f, delivery - LS %.2f bar; flows "
           "%.1f (boom) and %.1f L/min (forks), ratio %.3f; openings %.2f and %.2f mm^2, "
           "ratio %.3f; metering drops %.2f and %.2f bar; TBA %.3f m/s, FA %.3f m/s"
           % (t0, t1, eps, margin / BAR, q1 * lpm, q2 * lpm, q1 / q2, o1 * 1e6, o2 * 1e6,
              o1 / o2, dp1 / BAR, dp2 / BAR, v_tba, v_fa))
    check(q1_alone + q2_demand > 1.2 * q_pump, "the demanded flow exceeds the pump's")
    check(eps > 0.95, "the pump is at full displacement")
    check(margin < 0.8 * 0.07 * P_MAX, "... and cannot hold the DPL margin (saturated)")
    check(v_tba > 0.03 and v_fa > 0.01, "both actuators keep moving")
    check(abs(q1 / q2 / (o1 / o2) - 1.0) < 0.1,
          "the flows divide in the ratio of the metering openings (within 10 %)")
    check(abs(dp1 - dp2) < 2.0 * BAR, "the two sections' metering drops are equal within 2 bar")
    check(dp1 < 0.8 * dp_alone, "... and both fell below the drop of a section alone")


CASES = {"idle_lift_apl": case_idle_lift_apl, "lowering_apl": case_lowering_apl,
         "kinematics": case_kinematics, "forks_disturb": case_forks_disturb,
         "flow_sharing": case_flow_sharing}


def main():
    global model
    if len(sys.argv) not in (3, 4) or sys.argv[2] not in CASES:
        raise SystemExit(__doc__)
    if len(sys.argv) == 4:
        model = os.path.abspath(sys.argv[3])
    CASES[sys.argv[2]](sys.argv[1])
    if failed:
        sys.stderr.write("%d check(s) failed\n" % len(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
