#!/usr/bin/python3
"""Smoke test of a benchmark: run it and check what it prints, not only that it exits 0.

    smoke.py chain|models|batch|check EXPECT -- COMMAND [ARGS...]

EXPECT is what the arguments ask for: chain "PAIRS:STEPS", models "STEPS" (the steps
--stop gives the model), batch "RUNS", check "N:COMPONENTS". The table must have the rows
asked for, counts that match, timings that are positive and finite, and derived columns
that agree with the ones they come from (steps/s with ns/comp-step, us/comp with the
phases, runs/s with the time), so that a benchmark printing numbers it did not compute,
or computing them wrong, fails here.
"""
import math
import subprocess
import sys


def fail(msg, out):
    sys.stderr.write(out)
    sys.exit(f"smoke: {msg}")


def positive(x):
    return math.isfinite(x) and x > 0


def close(a, b, rel):
    return abs(a - b) <= rel * max(abs(a), abs(b))


def rows(out, header_word):
    lines = out.strip().splitlines()
    for i, line in enumerate(lines):
        if header_word in line.split():
            return [l.split() for l in lines[i + 1:] if l.strip()]
    fail(f"no table with a column '{header_word}'", out)


def check_chain(out, expect):
    pairs, steps = (int(x) for x in expect.split(":"))
    r = rows(out, "ns/comp-step")
    # pairs comps threads (used) mode steps ns/comp-step steps/s
    if len(r) != 3:
        fail(f"{len(r)} rows, expected 3 (1 and 2 threads exact, auto)", out)
    for f in r:
        p, comps, req, used, mode = int(f[0]), int(f[1]), int(f[2]), int(f[3].strip("()")), f[4]
        st, ns, rate = int(f[5]), float(f[6]), float(f[7])
        if p != pairs or comps != 2 * pairs + 3 or st != steps:
            fail(f"row {f}: expected {pairs} pairs, {2 * pairs + 3} components, {steps} steps", out)
        if mode == "exact" and used != req:
            fail(f"row {f}: exact threads but {used} used of {req}", out)
        if not (1 <= used <= req) or not positive(ns) or not positive(rate):
            fail(f"row {f}: threads or figures out of range", out)
        if not close(rate, 1e9 / (ns * comps), 0.01):
            fail(f"row {f}: steps/s {rate} does not follow from {ns} ns x {comps}", out)


def check_models(out, expect):
    r = rows(out, "ns/comp-step")
    # model comps steps logged us/step ns/comp-step
    if not r:
        fail("no model rows", out)
    for f in r:
        comps, st, logged, us, ns = int(f[1]), int(f[2]), int(f[3]), float(f[4]), float(f[5])
        if st != int(expect) or comps <= 0 or logged <= 0:
            fail(f"row {f}: expected {expect} steps and some components and logs", out)
        if not positive(us) or not close(ns, 1e3 * us / comps, 0.02):
            fail(f"row {f}: ns/comp-step {ns} does not follow from {us} us / {comps}", out)


def check_batch(out, expect):
    runs = int(expect)
    seen = {}
    for line in out.splitlines():
        w = line.replace(",", "").split()
        if len(w) >= 8 and w[0] == "batch" and w[4] == "--jobs":
            n, jobs, t, rate = int(w[2]), int(w[5].rstrip(":")), float(w[6]), float(w[8])
            if n != runs or not positive(t) or not close(rate, runs / t, 0.02):
                fail(f"line '{line}': expected {runs} runs at runs/time", out)
            seen[jobs] = rate
        elif line.startswith("speed-up"):
            seen["speed-up"] = float(line.split()[-1])
    if set(seen) != {1, 2, "speed-up"}:
        fail("expected --jobs 1, --jobs 2 and the speed-up", out)
    if not close(seen["speed-up"], seen[2] / seen[1], 0.02):
        fail(f"speed-up {seen['speed-up']} is not {seen[2]} / {seen[1]}", out)


def check_check(out, expect):
    n, comps = (int(x) for x in expect.split(":"))
    r = rows(out, "us/comp")
    # N components read check free us/comp peak
    if len(r) != 1:
        fail(f"{len(r)} rows, expected 1", out)
    f = r[0]
    got_n, got_c = int(f[0]), int(f[1])
    rd, ck, fr, us, peak = (float(x) for x in f[2:7])
    if got_n != n or got_c != comps:
        fail(f"row {f}: expected N {n} with {comps} components", out)
    # freeing a small model can take less than the 0.05 ms the column shows
    if not all(positive(x) for x in (rd, ck, us, peak)) or not (math.isfinite(fr) and fr >= 0):
        fail(f"row {f}: a figure is not positive", out)
    if not close(us, 1e3 * (rd + ck) / comps, 0.05):
        fail(f"row {f}: us/comp {us} does not follow from {rd} + {ck} ms / {comps}", out)


CHECKS = {"chain": check_chain, "models": check_models, "batch": check_batch,
          "check": check_check}

if len(sys.argv) < 5 or sys.argv[1] not in CHECKS or sys.argv[3] != "--":
    sys.exit(__doc__)
p = subprocess.run(sys.argv[4:], capture_output=True, text=True)
if p.returncode != 0:
    fail(f"exit code {p.returncode}", p.stdout + p.stderr)
CHECKS[sys.argv[1]](p.stdout, sys.argv[2])
print(p.stdout, end="")
print(f"smoke: {sys.argv[1]} output checked")
