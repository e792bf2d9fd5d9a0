#!/usr/bin/python3
"""tests/robust — kill-safe output (docs/robustness.md, "Kill-safe output").

Starts `hoplite run MODEL -o out.json --csv out.csv` (and `hoplite import X.hmf -o out.xml`)
and kills it with SIGKILL at random points of its life, 50 times for the run and 20 for the
import, measured from a first unkilled run. Before each kill the outputs are either absent
or an old complete file of a different run. After it each output must be absent (when it
was before), byte-identical to the old file, or complete: JSON that parses with
"complete": true and the expected number of samples, CSV with its comment line (complete=true), the header, units row and
every sample row of equal width, a netlist that `hoplite check` accepts. Anything else is a
torn file and fails the test. Temporary files a kill leaves (out.json.tmp.PID: a kill
cannot be cleaned up after) are counted and reported, not failed; they never have the
output's name.

Usage: kill_run.py HOPLITE_EXE MODELS_DIR IMPORT_DIR [KILLS] (seed: $KILL_SEED, else random)
"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def wait_dead(p):
    p.wait()


def timed_run(cmd, cwd):
    t0 = time.monotonic()
    r = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if r.returncode != 0:
        sys.exit("setup run failed (%d): %s\n%s" % (r.returncode, " ".join(cmd),
                                                   r.stderr.decode(errors="replace")))
    return time.monotonic() - t0


def json_ok(path, samples):
    try:
        with open(path, "rb") as f:
            doc = json.load(f)
    except (ValueError, OSError) as e:
        return "does not parse: %s" % e
    sim = doc.get("simulation", {})
    if sim.get("complete") is not True:
        return "not complete"
    if len(doc.get("time", [])) != samples:
        return "%d samples, expected %d" % (len(doc.get("time", [])), samples)
    return None


def csv_ok(path, samples):
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        return "does not end with a line end"
    rows = data.decode().split("\n")[:-1]
    # the comment line first (run id, complete=true: the file is whole)
    if not rows or not rows[0].startswith("# hoplite-results ") or \
            "complete=true" not in rows[0]:
        return "no comment line saying complete=true"
    rows = rows[1:]
    if len(rows) != samples + 2:
        return "%d rows, expected %d" % (len(rows), samples + 2)
    width = rows[0].count(",")
    for k, r in enumerate(rows):
        if r.count(",") != width:
            return "row %d has %d cells, the header %d" % (k + 1, r.count(",") + 1, width + 1)
    return None


def main():
    exe, models, imports = sys.argv[1], sys.argv[2], sys.argv[3]
    kills = int(sys.argv[4]) if len(sys.argv) > 4 else 50
    seed = int(os.environ.get("KILL_SEED", random.SystemRandom().randrange(1 << 30)))
    rng = random.Random(seed)
    work = tempfile.mkdtemp(prefix="hoplite-kill.")
    try:
        for f in ("faults.xml", "end.xml", "supply.csv"):
            shutil.copy(os.path.join(models, f), work)
        shutil.copy(os.path.join(imports, "tank_fill.hmf"), work)
        samples = 20001
        run = [exe, "run", "faults.xml", "--stop", "2", "--samples", str(samples),
               "-o", "out.json", "--csv", "out.csv"]
        imp = [exe, "import", "tank_fill.hmf", "-o", "out.xml"]
        # old outputs: a complete run with another parameter value (so it differs)
        timed_run(run + ["--set", "kc=3e-11"], work)
        timed_run(imp, work)
        old = {}
        for f in ("out.json", "out.csv"):
            with open(os.path.join(work, f), "rb") as fh:
                old[f] = fh.read()
        # the imported netlist is the same whatever run: mark the old one so it differs
        with open(os.path.join(work, "out.xml"), "rb") as fh:
            old["out.xml"] = fh.read() + b"<!-- old -->\n"
        t_run = max(timed_run(run, work) for _ in range(2))
        t_imp = max(timed_run(imp, work) for _ in range(2))
        print("seed %d; an unkilled run takes %.3f s, an import %.3f s" % (seed, t_run, t_imp))

        counts = {"absent": 0, "old": 0, "complete": 0}
        torn = []
        leftovers = 0
        plan = [("run", run, ("out.json", "out.csv"), t_run)] * kills + \
               [("import", imp, ("out.xml",), t_imp)] * max(kills * 2 // 5, 1)
        for i, (what, cmd, outs, t_full) in enumerate(plan):
            keep_old = rng.random() < 0.5
            for f in outs:
                p = os.path.join(work, f)
                if keep_old:
                    with open(p, "wb") as fh:
                        fh.write(old[f])
                elif os.path.exists(p):
                    os.unlink(p)
            delay = rng.uniform(0.0, 1.1 * t_full)
            p = subprocess.Popen(cmd, cwd=work, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
            time.sleep(delay)
            p.send_signal(signal.SIGKILL)
            wait_dead(p)
            for f in outs:
                path = os.path.join(work, f)
                if not os.path.exists(path):
                    state = "absent" if not keep_old else "LOST"
                else:
                    with open(path, "rb") as fh:
                        data = fh.read()
                    if keep_old and data == old[f]:
                        state = "old"
                    else:
                        if f.endswith(".json"):
                            why = json_ok(path, samples)
                        elif f.endswith(".csv"):
                            why = csv_ok(path, samples)
                        else:
                            r = subprocess.run([exe, "check", f], cwd=work,
                                               stdout=subprocess.DEVNULL,
                                               stderr=subprocess.PIPE)
                            why = None if r.returncode == 0 else "hoplite check: %s" % \
                                r.stderr.decode(errors="replace").strip()
                        state = "complete" if why is None else "TORN"
                        if why:
                            torn.append("%s kill %d at %.4f s (rc %s): %s %s" %
                                        (what, i + 1, delay, p.returncode, f, why))
                if state == "LOST":
                    torn.append("%s kill %d at %.4f s: %s: the old file is gone" %
                                (what, i + 1, delay, f))
                elif state != "TORN":
                    counts[state] += 1
            for name in os.listdir(work):
                if ".tmp." in name:
                    leftovers += 1
                    os.unlink(os.path.join(work, name))
        print("%d kills (%d of `hoplite run`, %d of `hoplite import`): outputs absent %d, "
              "old %d, complete %d; torn %d; temporary files left by kills %d" %
              (len(plan), kills, len(plan) - kills, counts["absent"], counts["old"],
               counts["complete"], len(torn), leftovers))
        for t in torn:
            print("  " + t)
        return 1 if torn else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
