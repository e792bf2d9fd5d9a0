#!/usr/bin/python3
"""Results must be right or refused (issue 25, docs/robustness.md): each case a model or
input that used to give a wrong or misleading answer.

    edges_cli.py HOPLITE ROOT CASE

  time_stuck   start 1e16 s, step 1 ms: t + step = t, refused (exit 3), nothing written
  not_whole    a stop that is not a whole number of steps: a warning says the end time used
  inf_step0    a value already infinite after the initialisation: exit 1, no results, and
               the message does not claim that results are kept
  plan_json    a plan with "\\u0000" in a path and a number that overflows: refused at their
               lines (exit 3), no output folder
  diagnose     measured time in ms (every sample beside the run) and a unit whose scale
               overflows: refused (exit 3), no report
"""
import os
import shutil
import subprocess
import sys
import tempfile

EXE, ROOT, CASE = sys.argv[1], sys.argv[2], sys.argv[3]


class Fail(Exception):
    pass


def ensure(cond, what):
    if not cond:
        raise Fail(what)


def hoplite(*args, cwd=None):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=300, cwd=cwd)
    ensure(0 <= p.returncode < 128, f"hoplite {args} died of a signal ({p.returncode})")
    return p


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


MODEL = """<model name="t" version="1">
  <simulation start="{start}" stop="{stop}" step="1e-3" samples="11"/>
  <component type="signal.constant" name="c"><param name="y" value="{y}"/></component>
  <component type="signal.power" name="pw"><param name="x" value="{x}"/></component>
  <connect from="c.out" to="pw.in"/>
  <log var="pw.out"/>
</model>
"""


def model(tmp, start="0", stop="0.01", y="2", x="1"):
    return write(os.path.join(tmp, "m.xml"), MODEL.format(start=start, stop=stop, y=y, x=x))


def case_time_stuck(tmp):
    out = os.path.join(tmp, "r.json")
    p = hoplite("run", model(tmp, start="1e16", stop="1.0000000000001e16"), "-o", out)
    ensure(p.returncode == 3 and "cannot advance the time at t = 1e+16 s" in p.stderr,
           f"exit {p.returncode}: {p.stderr!r}")
    ensure(not os.path.exists(out), "results written")
    print("ok:", p.stderr.strip())


def case_not_whole(tmp):
    p = hoplite("run", model(tmp, stop="0.01234"), "-o", os.path.join(tmp, "r.json"))
    ensure(p.returncode == 0, p.stderr)
    ensure("not a whole number of steps of 0.001 s (12.34 steps): it takes 12 steps and "
           "ends at t = 0.012 s" in p.stderr, p.stderr)
    p = hoplite("run", model(tmp, stop="0.012"), "-o", os.path.join(tmp, "r.json"))
    ensure("whole number" not in p.stderr, f"a whole number of steps warned: {p.stderr!r}")
    print("ok: warned only when the stop is not a whole number of steps")


def case_inf_step0(tmp):
    out, csv = os.path.join(tmp, "r.json"), os.path.join(tmp, "r.csv")
    p = hoplite("run", model(tmp, y="0", x="-1"), "-o", out, "--csv", csv)
    ensure(p.returncode == 1, f"exit {p.returncode}: {p.stderr!r}")
    ensure("infinite after the initialisation (step 0); nothing was run and no results are "
           "written" in p.stderr and "are kept" not in p.stderr, p.stderr)
    ensure(not os.path.exists(out) and not os.path.exists(csv), "results written")
    print("ok:", p.stderr.strip())


def case_plan_json(tmp):
    model(tmp)
    plan = write(os.path.join(tmp, "plan.json"),
                 '{"model": "m\\u0000.xml",\n'
                 ' "variants": [{"name": "a", "set": {"c.y": 1e999}}]}\n')
    p = hoplite("batch", plan)
    ensure(p.returncode == 3, f"exit {p.returncode}: {p.stderr!r}")
    ensure(f"{plan}:1: error: a string holds \"\\u0000\"" in p.stderr, p.stderr)
    ensure(f"{plan}:2: error: the number '1e999' is out of the range" in p.stderr, p.stderr)
    ensure(not os.path.exists(os.path.join(tmp, "plan-results")), "output folder made")
    # escaped backslashes before "u0000" are no NUL, and a plan without either runs
    write(plan, '{"model": "m.xml", "description": "a\\\\u0000 b",\n'
                ' "variants": [{"name": "a", "set": {"c.y": 1e300}}]}\n')
    p = hoplite("batch", plan)
    ensure(p.returncode == 0, f"a good plan: exit {p.returncode}: {p.stderr!r}")
    print("ok: \\u0000 and 1e999 refused at their lines")


def case_diagnose(tmp):
    vcm = os.path.join(ROOT, "tests", "diagnose", "models", "vcm.xml")
    data = os.path.join(tmp, "d.csv")
    p = hoplite("synth", vcm, "-o", data, "--seed", "1")
    ensure(p.returncode == 0, p.stderr)
    lines = open(data).read().split("\n")
    ensure(lines[1].startswith("s,Pa,"), lines[1])
    ms = write(os.path.join(tmp, "ms.csv"), "\n".join([lines[0], "ms" + lines[1][1:]] +
                                                     lines[2:]))
    rep = os.path.join(tmp, "rep")
    p = hoplite("diagnose", vcm, ms, "-o", rep, "--quiet")
    ensure(p.returncode == 3 and "no sample of the measured data can be compared" in
           p.stderr, f"time in ms: exit {p.returncode}: {p.stderr!r}")
    ensure(not os.path.exists(rep), "a report was written")
    row = lines[2].split(",")
    row[1] = "1e300"
    big = write(os.path.join(tmp, "big.csv"),
                "\n".join([lines[0], lines[1].replace("s,Pa,", "s,YPa,", 1), ",".join(row)] +
                          lines[3:]))
    p = hoplite("diagnose", vcm, big, "-o", rep, "--quiet")
    ensure(p.returncode == 3 and "is not finite once converted to SI" in p.stderr,
           f"overflowing unit: exit {p.returncode}: {p.stderr!r}")
    ensure(not os.path.exists(rep), "a report was written")
    print("ok: zero overlap and a non-finite scale refused")


def main():
    cases = {n[5:]: f for n, f in globals().items() if n.startswith("case_")}
    if CASE not in cases:
        print(f"usage: {sys.argv[0]} HOPLITE ROOT {'|'.join(cases)}", file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp(prefix="hoplite-edges-")
    try:
        cases[CASE](tmp)
    except Fail as e:
        print(f"FAIL: {e}\n(kept {tmp})", file=sys.stderr)
        return 1
    shutil.rmtree(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
