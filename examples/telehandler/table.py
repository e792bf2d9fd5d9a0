#!/usr/bin/env python3
"""Coupled versus co-simulation (the paper's table 3, shared/seeds/001 section 5.2).

Runs the boom lift/lower cycle (scenarios/boom.args) three times with the hoplite program:
the mechanism coupled every step (exchange_steps = 1), and co-simulated with a zero-order
hold exchanging every 1 ms and every 2 ms (exchange_steps = 10 and 20 at the 0.1 ms step).
Prints a Markdown table of the CPU time of each run (user + system time of the hoplite
process, from getrusage) and of its deviation from the coupled run.

  table.py HOPLITE [--out table.md]

Exit code 1 when a run fails or the coupled run takes 2 s or more of CPU time.
"""
import json
import os
import resource
import subprocess
import sys
import tempfile

from check import scenario_args  # the scenario files' reader, beside this script

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = 1e-4


def run(hoplite, extra, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    cmd = [hoplite, "run", os.path.join(HERE, "model.xml"), "-o", out] + extra
    r = subprocess.run(cmd, capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    # exit 1 = the simulation failed midway: the results file holds what was logged,
    # marked incomplete, and the message says why
    if r.returncode not in (0, 1) or not os.path.exists(out):
        sys.stderr.write(r.stderr)
        raise SystemExit("hoplite run failed (%d): %s" % (r.returncode, " ".join(cmd)))
    with open(out) as f:
        return cpu, json.load(f)


def max_dev(a, b, name, scale):
    """Largest |a - b| over the samples both runs logged (a failed run logs fewer)."""
    va, vb = a["variables"][name]["values"], b["variables"][name]["values"]
    return max(abs(x - y) for x, y in zip(va, vb)) * scale


def failure(res):
    """'' for a complete run, else where and why it stopped."""
    if res["simulation"]["complete"]:
        return ""
    t = res["time"][-1] if res["time"] else 0.0
    why = [m["text"] for m in res["messages"] if m.get("level") == "error"]
    short = why[0].split("error: ")[-1][:90] if why else "failed"
    return "stopped after t = %.3f s: %s" % (t, short)


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    hoplite = sys.argv[1]
    out_md = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else None
    base = scenario_args("boom")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        runs = []
        for k in (1, 10, 20):
            cpu, res = run(hoplite, base + ["--set", "exchange=%d" % k],
                           os.path.join(tmp, "k%d.json" % k))
            if k == 1 and not res["simulation"]["complete"]:
                raise SystemExit("the coupled run did not complete")
            runs.append((k, cpu, res))
        ref = runs[0][2]
        for k, cpu, res in runs:
            kind = "Coupled" if k == 1 else "Co-simulation"
            interval = "NA" if k == 1 else "%g" % (k * STEP * 1e3)
            rows.append((kind, interval, cpu,
                         max_dev(ref, res, "mech.phi_1", 57.29577951308232),
                         max_dev(ref, res, "mech.phi_3", 57.29577951308232),
                         max_dev(ref, res, "ovc4.P1.p", 1e-5),
                         max_dev(ref, res, "pump.P2.p", 1e-5), failure(res)))
    lines = ["| type | communication interval [ms] | CPU time [s] | max dev. boom angle [deg] "
             "| max dev. forks angle [deg] | max dev. TBA bore pressure [bar] "
             "| max dev. delivery pressure [bar] | run |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %.2f | %.4f | %.4f | %.2f | %.2f | %s |"
                     % (r[:7] + (r[7] or "complete",)))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    print("figure: coupled boom cycle (26 s simulated, 260000 steps): %.2f s CPU" % rows[0][2])
    if out_md:
        with open(out_md, "w") as f:
            f.write(text)
    if rows[0][2] >= 2.0:
        raise SystemExit("the coupled boom cycle took %.2f s CPU (limit 2 s)" % rows[0][2])


if __name__ == "__main__":
    main()
