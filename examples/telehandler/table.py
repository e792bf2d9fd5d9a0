#!/usr/bin/python3
"""Coupled versus co-simulation (the paper's table 3, shared/seeds/001 sections 4 and 5.2).

Runs the boom lift/lower cycle (scenarios/boom.args) five ways and prints, as Markdown, the
CPU time of each (user + system time of its process, from getrusage: reading, building,
running and writing) and its largest deviation from the coupled run over the 2601 logged
samples:
  Coupled                    `hoplite run model.xml`: one model, the mechanism's CVODE
                             exchanging with the hydraulics at every 0.1 ms step through
                             the TLM wave variables (exchange_steps = 1);
  Zero-order hold (1 model)  the same model with exchange_steps = 10 and 20: inside the one
                             fixed-step process, the mechanism reads the actuators' wave
                             variables only every 1 or 2 ms and holds its positions and
                             velocities in between;
  Co-simulation              telehandler_cosim (cosim.c): the hydraulics and the mechanism
                             as two models, each stepped by its own solver (the TLM fixed
                             step; CVODE over each interval), exchanging forces, positions
                             and velocities every 1 and 2 ms (Jacobi, zero-order hold), as
                             the paper's AMESim and Virtual.Lab do.
Then the two findings of table 3 as figure rows (T1, T2) for README.md's table.

  table.py HOPLITE [COSIM] [--out table.md] [--cpu-limit SECONDS]

COSIM defaults to the telehandler_cosim of the same build. Exit code 1 when a run fails,
a deviation is not finite, or (with --cpu-limit, as the meson benchmark runs it) the
coupled run takes that much CPU time or more.
"""
import csv
import io
import json
import math
import os
import resource
import subprocess
import sys
import tempfile

from check import scenario_args  # the scenario files' reader, beside this script

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = 1e-4
DEG = 180.0 / math.pi
# (variable, scale to the unit shown, column header)
DEVIATIONS = [("mech.phi_1", DEG, "boom angle [deg]"), ("mech.phi_3", DEG, "forks angle [deg]"),
              ("ovc4.P1.p", 1e-5, "TBA bore pressure [bar]"),
              ("pump.P2.p", 1e-5, "delivery pressure [bar]")]


def timed(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run_hoplite(hoplite, extra, out):
    r, cpu = timed([hoplite, "run", os.path.join(HERE, "model.xml"), "-o", out] + extra)
    # exit 1 = the simulation failed midway: the results file holds what was logged,
    # marked incomplete, and the message says why
    if r.returncode not in (0, 1) or not os.path.exists(out):
        sys.stderr.write(r.stderr)
        raise SystemExit("hoplite run failed (%d)" % r.returncode)
    with open(out) as f:
        res = json.load(f)
    why = [m["text"] for m in res["messages"] if m.get("level") == "error"]
    t_end = res["time"][-1] if res["time"] else 0.0
    vals = {k: v["values"] for k, v in res["variables"].items()}
    return cpu, vals, res["simulation"]["complete"], t_end, why[0] if why else ""


def run_cosim(cosim, interval, extra):
    r, cpu = timed([cosim, os.path.join(HERE, "model.xml"), "--interval", repr(interval)] + extra)
    if r.returncode not in (0, 1) or not r.stdout:
        sys.stderr.write(r.stderr)
        raise SystemExit("telehandler_cosim failed (%d)" % r.returncode)
    rows = list(csv.reader(io.StringIO(r.stdout)))
    head, data = rows[0], rows[1:]
    vals = {h: [float(x[i]) for x in data] for i, h in enumerate(head)}
    why = [l.split("error: ")[-1] for l in r.stderr.splitlines() if "error" in l]
    return cpu, vals, r.returncode == 0, vals["time"][-1] if data else 0.0, why[0] if why else ""


def max_dev(a, b, name, scale):
    """Largest |a - b| over the samples both runs logged (a failed run logs fewer)."""
    return max(abs(x - y) for x, y in zip(a[name], b[name])) * scale


def main():
    args = [a for a in sys.argv[1:]]
    opt = {"--out": None, "--cpu-limit": None}
    for o in opt:
        if o in args:
            i = args.index(o)
            opt[o] = args[i + 1]
            del args[i:i + 2]
    out_md = opt["--out"]
    if not args:
        raise SystemExit(__doc__)
    hoplite = args[0]
    cosim = args[1] if len(args) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(hoplite)), "..", "examples", "telehandler",
        "telehandler_cosim")
    base = scenario_args("boom")
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in (1, 10, 20):
            res = run_hoplite(hoplite, base + ["--set", "exchange=%d" % k],
                              os.path.join(tmp, "k%d.json" % k))
            kind = "Coupled" if k == 1 else "Zero-order hold (1 model)"
            runs.append((kind, "NA" if k == 1 else "%g" % (k * STEP * 1e3)) + res)
    if not runs[0][4]:
        raise SystemExit("the coupled run did not complete")
    for h in (1e-3, 2e-3):
        runs.append(("Co-simulation (2 models)", "%g" % (h * 1e3)) + run_cosim(cosim, h, base))
    ref = runs[0][3]
    lines = ["| type | communication interval [ms] | CPU time [s] | "
             + " | ".join("max dev. " + d[2] for d in DEVIATIONS) + " | run |",
             "|---|---|---|" + "---|" * len(DEVIATIONS) + "---|"]
    bad = False
    for kind, interval, cpu, vals, complete, t_end, why in runs:
        devs = [max_dev(ref, vals, n, s) for n, s, _ in DEVIATIONS]
        bad |= not all(math.isfinite(d) for d in devs)
        state = "complete" if complete else "stopped after t = %.3f s: %s" % (t_end, why[:90])
        lines.append("| %s | %s | %.2f | %s | %s |" % (
            kind, interval, cpu, " | ".join("%.4f" % d if "deg" in h else "%.2f" % d
                                            for d, (_, _, h) in zip(devs, DEVIATIONS)), state))
    cpu = {(r[0], r[1]): r[2] for r in runs}
    c0 = cpu[("Coupled", "NA")]
    c1, c2 = cpu[("Co-simulation (2 models)", "1")], cpu[("Co-simulation (2 models)", "2")]
    slower = c1 > c0 and c2 > c0
    ordered = c1 > c2
    lines += ["", "| id | paper | figure | paper's value | hoplite | kind |",
              "|---|---|---|---|---|---|",
              "| T1 | 5.2, table 3 | co-simulation takes more CPU time than the coupled run | "
              "93 and 179 min against 29 | %s | prediction, %s |"
              % ("co-simulation slower" if slower else "co-simulation faster at 1 and 2 ms",
                 "agrees" if slower else "**disagrees**"),
              "| T2 | 5.2, table 3 | co-simulation at 1 ms takes more CPU time than at 2 ms | "
              "179 against 93 min | %s | prediction, %s |"
              % ("1 ms slower than 2 ms" if ordered else "1 ms faster than 2 ms",
                 "agrees" if ordered else "**disagrees**")]
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    sys.stderr.write("figure: coupled boom cycle (26 s simulated, 260000 steps): %.2f s CPU; "
                     "load average %.1f on %d cores\n" % (c0, os.getloadavg()[0], os.cpu_count()))
    if out_md:
        with open(out_md, "w") as f:
            f.write(text)
    if bad:
        raise SystemExit("a deviation is not finite")
    if opt["--cpu-limit"] is not None and c0 >= float(opt["--cpu-limit"]):
        raise SystemExit("the coupled boom cycle took %.2f s CPU (limit %s s)"
                         % (c0, opt["--cpu-limit"]))


if __name__ == "__main__":
    main()
