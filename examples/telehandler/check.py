#!/usr/bin/python3
"""The telehandler example against the paper (shared/seeds/001, "the paper"): every figure
of the paper that the example can compute, from hoplite's own results.

  check.py HOPLITE GROUP [MODEL]   GROUP: boom | forks | sharing | loads | kinematics
  check.py HOPLITE table           every group, then the table of README.md (Markdown)

Each group runs what it needs (a scenario of model.xml, scenarios/*.args, with the hoplite
program; the kinematic group evaluates linkage.py's geometry) and computes its figures. A
figure is one of
  input       a value the example takes from the paper (or assumes): its check is a
              regression check, that the model still carries it;
  fit         a value the example was made to reproduce (the parameter that it fixed is
              named): a regression check as well, not a finding;
  prediction  a value no input was chosen from: checked against the paper with a tolerance
              and the reason for it. Where hoplite disagrees with the paper the README says
              so and why; the check then asserts the recorded verdict (EXPECT below), so
              that a change that makes a prediction agree, or stop agreeing, fails until
              the README is updated.
Lines on stderr: "ok"/"FAIL", the figure's id, kind and text. Exit 0 when every check holds.
MODEL (optional) runs another netlist in place of model.xml.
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
Q_MAX = 150e-3 / 60        # table 2's Q_max, m^3/s
P_APL = 210 * BAR          # model.xml p_apl
P_TANK = 1 * BAR           # absolute pressures: gauge = p - 1 bar
C_LEAK = 0.05 * Q_MAX / (280 * BAR)   # model.xml C_pump_leak
DT1, DT2 = 26.0, 19.0      # fig. 22's cycle times
DEG = 180.0 / math.pi
TBA_STROKE = 1.079256      # model.xml stroke_1: the boom from -2 deg to 68 deg
model = os.path.join(HERE, "model.xml")

# the verdicts README.md reports for the predictions that disagree with the paper
EXPECT_DISAGREE = {"B3", "K4", "F2", "F3", "F5", "F6", "F7"}

rows = []      # (id, where, what, paper, hoplite, kind)
failed = []


def figure(fid, where, what, paper, hoplite, kind, ok, note=""):
    """Records a figure and its check. kind: 'input', 'fit: ...' or 'prediction'; ok: the
    regression check (input, fit) or whether the prediction agrees (prediction)."""
    pred = kind == "prediction"
    if pred:
        verdict = "agrees" if ok else "disagrees"
        good = ok != (fid in EXPECT_DISAGREE)
        label = "%s (%s)" % (verdict, "as recorded" if good else
                             "README records the opposite: update it")
    else:
        good = ok
        label = "regression check " + ("holds" if ok else "FAILS")
    sys.stderr.write("%s %-3s %-10s %s: paper %s, hoplite %s; %s%s\n" % (
        "ok  " if good else "FAIL", fid, kind.split(":")[0], what, paper, hoplite, label,
        (" [" + note + "]") if note else ""))
    if not good:
        failed.append(fid)
    kind_cell = kind if not pred else "prediction, " + ("agrees" if ok else "**disagrees**")
    rows.append((fid, where, what, paper, hoplite, kind_cell))


def scenario_args(name):
    args = []
    with open(os.path.join(HERE, "scenarios", name + ".args")) as f:
        for line in f:
            line = line.strip()
            if line and not line.startswith("#"):
                opt, _, val = line.partition(" ")
                args += [opt, val] if val else [opt]
    return args


def run(hoplite, scenario, extra=()):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "results.json")
        cmd = [hoplite, "run", model, "-o", out] + scenario_args(scenario) + list(extra)
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            raise SystemExit("hoplite run failed with exit code %d" % r.returncode)
        with open(out) as f:
            res = json.load(f)
    if not res["simulation"]["complete"]:
        raise SystemExit("the %s run did not complete" % scenario)
    return Trace(res)


class Trace:
    def __init__(self, res):
        self.t = res["time"]
        self.v = {k: d["values"] for k, d in res["variables"].items()}

    def idx(self, t0, t1):
        return [i for i, t in enumerate(self.t) if t0 <= t <= t1]

    def window(self, name, t0, t1):
        return [self.v[name][i] for i in self.idx(t0, t1)]

    def mean(self, name, t0, t1, ix=None):
        w = [self.v[name][i] for i in ix] if ix is not None else self.window(name, t0, t1)
        return sum(w) / len(w)

    def at(self, name, t):
        i = min(range(len(self.t)), key=lambda k: abs(self.t[k] - t))
        return self.v[name][i]


def displacement(q, p):
    """Swash-plate displacement of the pump, a fraction of full: the delivered flow q plus
    the leakage C_lp*(p2 - p1) over the full-displacement flow Q_max (hydraulic.ls_pump)."""
    return (q + C_LEAK * (p - P_TANK)) / Q_MAX


def first_time(tr, cond, t0=0.0):
    return next((t for i, t in enumerate(tr.t) if t >= t0 and cond(i)), None)


# ------------------------------------------------------------------------ boom cycle ---

def group_boom(hoplite):
    """5.2: the boom lift/lower cycle (fig. 22, dt1 = 26 s)."""
    tr = run(hoplite, "boom")
    idle = tr.mean("pump.P2.p", 0.3, 0.95) - P_TANK
    figure("B1", "5.2", "idle delivery pressure (DPL)", "0.07 p_max",
           "%.4f p_max" % (idle / P_MAX), "input", abs(idle / P_MAX - 0.07) < 0.005,
           "p_dif = 0.07 p_max")
    lift = (3.0, 10.0)
    q = tr.mean("pump.P2.q", *lift)
    disp = displacement(q, tr.mean("pump.P2.p", *lift))
    figure("B2", "5.2", "lifting: pump displacement", "full", "%.3f" % disp,
           "fit: PDCV1's metering edge passes Q_max at the DPL margin", disp > 0.95)
    figure("B3", "5.2", "lifting: delivered flow", "0.9 Q_max", "%.3f Q_max" % (q / Q_MAX),
           "prediction", abs(q / Q_MAX - 0.9) <= 0.05,
           "tolerance 0.05 Q_max: the flow meter's 2.5 % of its 307 L/min full scale")
    v = -tr.mean("mech.A1.v", *lift)
    figure("B4", "5.2", "lifting: TBA speed", "0.11 m/s", "%.3f m/s" % v,
           "fit: TBA bore = 0.9 Q_max / 0.11 m/s", abs(v / 0.11 - 1) < 0.1,
           "within 10 %: hoplite's pump delivers its own flow, not the paper's 0.9 Q_max")
    margin = [p - l for p, l in zip(tr.window("pump.P2.p", *lift), tr.window("pump.PREF.p", *lift))]
    mm, lo, hi = sum(margin) / len(margin), min(margin), max(margin)
    figure("B5", "5.2", "lifting: delivery - LS, fairly constant", "0.07 p_max",
           "%.4f p_max (%.1f..%.1f bar)" % (mm / P_MAX, lo / BAR, hi / BAR), "input",
           abs(mm / P_MAX - 0.07) < 0.01 and hi - lo < 0.01 * P_MAX,
           "the DPL setting, less the regulator's droop")
    b3, b10 = tr.at("ovc4.P1.p", 3.0), tr.at("ovc4.P1.p", 10.0)
    figure("B6", "5.2", "lifting: the pressures lessen gradually (boom force)", "falling",
           "bore %.1f -> %.1f bar (3 -> 10 s)" % (b3 / BAR, b10 / BAR), "prediction", b10 < b3)
    x = tr.v["mech.A1.x"]
    t_out = first_time(tr, lambda i: x[i] < -(TBA_STROKE - 0.005))
    figure("B7", "5.2", "TBA completes its outward travel", "0.4 dt1",
           "%.3f dt1" % (t_out / DT1), "prediction", abs(t_out / DT1 - 0.4) <= 0.05,
           "tolerance 0.05 dt1: the paper gives one digit")
    p_end, e_end = tr.at("pump.P2.p", 12.5), displacement(tr.at("pump.P2.q", 12.5), tr.at("pump.P2.p", 12.5))
    figure("B8", "5.2", "end of stroke: the APL off-strokes the pump", "APL, off-stroked",
           "%.1f bar, displacement %.3f" % (p_end / BAR, e_end), "prediction",
           abs(p_end - P_APL) < 0.02 * P_APL and e_end < 0.2)
    low = (16.5, 21.5)
    figure("B9", "5.2", "pump on-stroke (the commands)", "0.04 dt1, 0.57 dt1",
           "%.3f dt1, %.3f dt1" % (1.0 / DT1, 14.8 / DT1), "input",
           tr.at("pump.eps", 0.9) < 0.1 and tr.at("pump.eps", 1.8) > 0.5 and
           tr.at("pump.eps", 14.7) < 0.1 and tr.at("pump.eps", 16.0) > 0.5,
           "t1a_on = 1 s, t1b_on = 14.8 s")
    f_low = tr.at("mech.A1.F", 18.0)
    figure("B10", "5.2", "lowering: the load is overrunning", "overrunning",
           "the TBA pushes out with %.0f kN while it retracts" % (f_low / 1e3), "prediction", f_low > 0)
    deliv = tr.mean("pump.P2.p", *low)
    figure("B11", "5.2", "lowering: the APL regulates (OVC4's back pressure)", "APL",
           "%.1f bar (APL %.0f bar)" % (deliv / BAR, P_APL / BAR), "prediction",
           abs(deliv - P_APL) < 0.02 * P_APL)
    ql = tr.mean("pump.P2.q", *low)
    dl = displacement(ql, deliv)
    figure("B12", "5.2", "lowering: pump displacement", "82 %", "%.1f %%" % (100 * dl),
           "fit: TBA rod (to the ISO size)", abs(dl - 0.82) < 0.1,
           "within 0.1: the rod is the ISO size nearest the 101 mm the 82 % gives, and "
           "the derivation left out the model's stand-by and LS bleeds")
    vl = tr.mean("mech.A1.v", *low)
    figure("B13", "5.2", "lowering: TBA speed", "0.16 m/s", "%.3f m/s" % vl,
           "fit: PDCV1's A-T metering edge", abs(vl - 0.16) < 0.01)
    ml = deliv - tr.mean("pump.PREF.p", *low)
    figure("B14", "5.2", "lowering: delivery - LS", "0.05 p_max", "%.4f p_max" % (ml / P_MAX),
           "prediction", abs(ml / P_MAX - 0.05) <= 0.01,
           "tolerance 0.01 p_max: 'approximately 0.05'")
    t_in = first_time(tr, lambda i: x[i] > -0.005, 15.0)
    figure("B15", "5.2", "TBA completes its inward travel", "0.85 dt1", "%.3f dt1" % (t_in / DT1),
           "prediction", abs(t_in / DT1 - 0.85) <= 0.03,
           "tolerance 0.03 dt1: the paper gives two digits ('about')")
    w = tr.window("ovc4.P1.p", t_in, t_in + 1.0)
    figure("B16", "5.2, fig. 24", "pressure oscillations as the boom lands", "oscillations",
           "bore pressure spans %.0f bar in the second after" % ((max(w) - min(w)) / BAR),
           "prediction", max(w) - min(w) > 10 * BAR)
    p_a, p_b = tr.at("ovc4.P1.p", 16.5), tr.at("ovc4.P1.p", 21.5)
    figure("B17", "5.2", "lowering: the bore pressure P6 rises slowly", "rising",
           "%.1f -> %.1f bar (16.5 -> 21.5 s)" % (p_a / BAR, p_b / BAR), "prediction", p_b > p_a)
    qr = max(abs(q) for q in tr.v["relief.P2.q"])
    figure("B18", "4.1", "the safety relief valve is never on duty", "no flow",
           "largest flow %.2g L/min" % (qr * 6e4), "prediction", qr < 1e-6)
    return tr


# ----------------------------------------------------------------------- kinematics ---

def group_kinematics(hoplite):
    """2.3, figs. 6, 7, 23: the linkage (linkage.py) and the simulated boom cycle."""
    sys.path.insert(0, HERE)
    import linkage
    fig, pen = linkage.evaluate(linkage.GEOMETRY, n=141, exact=True)
    figure("K1", "2.1", "boom inclination", "up to about 70 deg",
           "%.0f..%.0f deg" % (linkage.ALPHA0 * DEG, linkage.ALPHA1 * DEG), "input", pen == 0.0)
    figure("K2", "2.3, fig. 6", "load overrunning while the FA retracts, up to",
           "45 % of the stroke", "%.1f %% (boom horizontal)" % (100 * fig["overrun"]),
           "fit: target of linkage.py's search", abs(fig["overrun"] - 0.45) < 0.01)
    figure("K3", "2.3, fig. 7", "levelling error over the boom travel (analytic)", "1.4 deg",
           "%.2f deg (linkage alone)" % fig["gamma_max"], "fit: target of linkage.py's search",
           abs(fig["gamma_max"] - 1.4) < 0.05)
    tr = run(hoplite, "boom")
    x = tr.v["mech.A1.x"]
    moving = [-(TBA_STROKE - 0.005) < xx < -0.005 for xx in x]
    ratio = [r for r, m in zip(tr.v["mech.ratio_3"], moving) if m]
    lo, hi = min(ratio), max(ratio)
    figure("K4", "2.3, fig. 7", "forks lever ratio over the boom travel", "4.6..5.1",
           "%.2f..%.2f (kinematic %.2f..%.2f)" % (lo, hi, fig["flr_lo"], fig["flr_hi"]),
           "prediction", abs(lo - 4.6) <= 0.1 and abs(hi - 5.1) <= 0.1,
           "tolerance 0.1: read off fig. 7")
    phi3 = tr.v["mech.phi_3"]
    err = max(abs(p - phi3[0]) for p, m in zip(phi3, moving) if m) * DEG
    figure("K5", "5.2, fig. 23", "simulated forks tilt: slightly off the analytic one "
           "(compressibility, leakage)", "slight mismatch",
           "%.2f deg simulated against %.2f deg analytic" % (err, fig["gamma_max"]),
           "prediction", fig["gamma_max"] < err < 2.0 * fig["gamma_max"],
           "'slight': more than the analytic error, less than twice it")
    fc = [f for f, m in zip(tr.v["mech.F_c1"], moving) if m]
    sys.stderr.write("figure: forks coupler FH %.0f..%.0f N while the boom travels\n"
                     % (min(fc), max(fc)))


def group_loads(hoplite):
    """2.3, fig. 8: F_TBA(alpha) for no, an intermediate and the full load, lifting."""
    slopes = []
    for m_load in (0.0, 500.0, 1000.0):
        tr = run(hoplite, "boom", ["--stop", "11", "--set", "mech.m_load=%g kg" % max(m_load, 1e-6)])
        ix = tr.idx(3.0, 10.0)
        a = [tr.v["mech.phi_1"][i] * DEG for i in ix]
        f = [tr.v["mech.A1.F"][i] / 1e3 for i in ix]   # the force that extends (lifts), kN
        ma, mf = sum(a) / len(a), sum(f) / len(f)
        slopes.append(sum((x - ma) * (y - mf) for x, y in zip(a, f)) /
                      sum((x - ma) ** 2 for x in a))
    figure("K6", "2.3, fig. 8", "F_TBA falls as the boom rises, more steeply with more load",
           "falling, steeper", "%.3f, %.3f, %.3f kN/deg (0, 500, 1000 kg)" % tuple(slopes),
           "prediction", all(s < 0 for s in slopes) and slopes[0] > slopes[1] > slopes[2])


# ----------------------------------------------------------------------- forks cycle ---

def group_forks(hoplite):
    """5.3: the forks open/close cycle (fig. 22, dt2 = 19 s), the boom held at 20 deg."""
    tr = run(hoplite, "forks")
    ph = tr.v["mech.phi_3"]
    figure("K7", "2.1", "forks swing", "about 140 deg",
           "%.0f deg (%.0f..%.0f)" % ((max(ph) - min(ph)) * DEG, min(ph) * DEG, max(ph) * DEG),
           "input", abs((max(ph) - min(ph)) * DEG - 140.0) < 10.0,
           "the FA stroke spans 140 deg (linkage.py)")
    dt = tr.t[1] - tr.t[0]
    ids = {"open": ("F2", "F3", "F4", "53 %", "0.44 Q_max"),
           "close": ("F5", "F6", "F7", "90 %", "0.78 Q_max")}
    for name, (t0, t1) in (("open", (1.0, 8.0)), ("close", (9.5, 17.0))):
        mov = [k for k in range(1, len(tr.t)) if t0 <= tr.t[k] <= t1
               and abs(ph[k] - ph[k - 1]) / dt * DEG > 2.0]
        apl = [k for k in mov if abs(tr.v["pump.P2.p"][k] - P_APL) < 2 * BAR]
        f_apl = len(apl) / len(mov)
        i_apl, i_disp, i_flow, p_disp, p_flow = ids[name]
        figure(i_apl, "5.3", "forks %s: the APL governs while they move" % name,
               "APL", "APL for %.0f %% of the %.2f s of motion" % (100 * f_apl, len(mov) * dt),
               "prediction", f_apl > 0.8, "tolerance: for 80 % of the motion")
        q = tr.mean("pump.P2.q", 0, 0, mov)
        d = displacement(q, tr.mean("pump.P2.p", 0, 0, mov))
        figure(i_disp, "5.3", "forks %s: pump displacement" % name, p_disp,
               "%.0f %%" % (100 * d), "prediction", abs(100 * d - float(p_disp[:-2])) <= 5.0,
               "tolerance 5 points, mean over the motion")
        figure(i_flow, "5.3", "forks %s: delivered flow" % name, p_flow,
               "%.2f Q_max" % (q / Q_MAX), "prediction",
               abs(q / Q_MAX - float(p_flow.split()[0])) <= 0.05,
               "tolerance 0.05 Q_max: the flow meter, mean over the motion")
    p1, p2 = tr.v["ovc3.P1.p"][-1], tr.v["ovc2.P1.p"][-1]
    figure("F8", "5.3", "FA bore (P1) and C2a (P2) trapped at the end of the cycle",
           "not zero", "%.0f bar, %.0f bar" % (p1 / BAR, p2 / BAR), "prediction",
           p1 > 10 * BAR and p2 > 10 * BAR)
    def span(name, t0, t1, s=1.0):
        w = tr.window(name, t0, t1)
        return (max(w) - min(w)) * s
    idle_p, feed_p = span("ovc4.P1.p", 0.5, 0.95, 1 / BAR), span("ovc4.P1.p", 1.0, 3.0, 1 / BAR)
    idle_a, feed_a = span("mech.phi_1", 0.5, 0.95, DEG), span("mech.phi_1", 1.0, 3.0, DEG)
    figure("F9", "5.3, fig. 26", "feeding the FA pressurises the FLA and moves the boom",
           "boom oscillates", "TBA bore spans %.1f bar (idle %.2f), boom %.3f deg (idle %.4f)"
           % (feed_p, idle_p, feed_a, idle_a), "prediction",
           feed_p > 10.0 * max(idle_p, 0.1) and feed_a > 5.0 * max(idle_a, 1e-3))


def group_sharing(hoplite):
    """2.2: post-compensation "to prevent loss of controllability in case of flow
    saturation". The boom lifts (PDCV1 fully open) and the forks open (PDCV2 at 0.6 of its
    stroke) together, demanding more than the pump delivers. The window starts after the
    forks' first 0.6 s, in which the overrunning load makes OVC3/OVC2 chatter (README)."""
    tr = run(hoplite, "sharing")
    a0, a1, t0, t1 = 2.5, 2.95, 3.9, 4.4
    def drop(i, u0, u1):
        return tr.mean("meter%d.P1.p" % i, u0, u1) - tr.mean("meter%d.P2.p" % i, u0, u1)
    q1_alone = tr.mean("meter1.P2.q", a0, a1)
    q1, q2 = tr.mean("meter1.P2.q", t0, t1), tr.mean("meter2.P2.q", t0, t1)
    o1, o2 = tr.mean("open1.out", t0, t1), tr.mean("open2.out", t0, t1)
    dp1, dp2 = drop(1, t0, t1), drop(2, t0, t1)
    q2_demand = q1_alone * o2 / tr.mean("open1.out", a0, a1)
    q_pump = tr.mean("pump.P2.q", t0, t1)
    disp = displacement(q_pump, tr.mean("pump.P2.p", t0, t1))
    v_tba = -tr.mean("mech.A1.v", t0, t1)
    v_fa = abs(tr.at("mech.A3.x", t1) - tr.at("mech.A3.x", t0)) / (t1 - t0)
    w = tr.window("ovc1.P1.p", 3.3, 3.9)
    sys.stderr.write("figure: sharing: demand %.0f L/min against the pump's %.0f; FA rod "
                     "pressure spans %.0f bar over 3.3..3.9 s (OVC chatter)\n"
                     % ((q1_alone + q2_demand) * 6e4, q_pump * 6e4, (max(w) - min(w)) / BAR))
    ok = (q1_alone + q2_demand > 1.2 * q_pump and disp > 0.95 and v_tba > 0.03 and
          v_fa > 0.01 and abs(q1 / q2 / (o1 / o2) - 1.0) < 0.1 and abs(dp1 - dp2) < 2.0 * BAR)
    figure("S1", "2.2", "flow saturation: both actuators keep moving, the flows divide as the "
           "openings", "controllable", "saturated pump (%.0f %%), flows %.0f and %.0f L/min "
           "(ratio %.2f, openings %.2f), metering drops %.1f and %.1f bar; before the "
           "window the FA rod pressure swings by %.0f bar"
           % (100 * disp, q1 * 6e4, q2 * 6e4, q1 / q2, o1 / o2, dp1 / BAR, dp2 / BAR,
              (max(w) - min(w)) / BAR),
           "prediction", ok, "flows within 10 % of the openings' ratio, drops within 2 bar")


GROUPS = {"boom": group_boom, "kinematics": group_kinematics, "loads": group_loads,
          "forks": group_forks, "sharing": group_sharing}


def markdown():
    def key(r):
        return (r[0][0], int(r[0][1:]))
    out = ["| id | paper | figure | paper's value | hoplite | kind |",
           "|---|---|---|---|---|---|"]
    for r in sorted(rows, key=key):
        out.append("| %s |" % " | ".join(r))
    return "\n".join(out) + "\n"


def main():
    global model
    if len(sys.argv) not in (3, 4) or sys.argv[2] not in list(GROUPS) + ["table"]:
        raise SystemExit(__doc__)
    if len(sys.argv) == 4:
        model = os.path.abspath(sys.argv[3])
    if sys.argv[2] == "table":
        for g in GROUPS.values():
            g(sys.argv[1])
        sys.stdout.write(markdown())
    else:
        GROUPS[sys.argv[2]](sys.argv[1])
    if failed:
        sys.stderr.write("%d check(s) failed: %s\n" % (len(failed), ", ".join(failed)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
