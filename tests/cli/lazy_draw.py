#!/usr/bin/python3
"""Only the commands that draw load the drawing library (issue 17, "What it must show").

  lazy_draw.py HOPLITE SOURCE_ROOT CASE

no_osmesa: `run`, `check`, `components`, `import`, `validate` and `batch --list` never map
libOSMesa, libLLVM or libhoplite-draw: the dynamic loader's own report of every file it
opens (LD_DEBUG=files) names none of them; `render` does open libhoplite-draw and OSMesa
(so the check can see them when they are there).
missing: with the drawing library missing (HOPLITE_DRAW_LIBRARY naming no file), `plot`
and `render` fail with a message naming the library and write nothing, and `run` and
`check` work as before.
"""
import os
import subprocess
import sys
import tempfile

EXE, SRC, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
MODEL = os.path.join(SRC, "examples", "step-response", "model.xml")
HMF = os.path.join(SRC, "tests", "import", "models", "tank_fill.hmf")
HVC = os.path.join(SRC, "tests", "import", "models", "tank_fill.hvc")
PLAN = os.path.join(SRC, "examples", "step-response", "sweep.json")
# and the studio's server (libmicrohttpd, GnuTLS), loaded by `hoplite studio` only
DRAWING = ("libOSMesa", "libLLVM", "libhoplite-draw", "libhoplite-studio", "libmicrohttpd",
           "libgnutls")


def run(args, env=None, cwd=None):
    return subprocess.run([EXE] + args, capture_output=True, text=True, env=env, cwd=cwd,
                          timeout=120)


def opened(args, cwd):
    """The files the dynamic loader opened for the command (LD_DEBUG=files), and its exit."""
    env = dict(os.environ, LD_DEBUG="files")
    p = run(args, env=env, cwd=cwd)
    return {line.split("file=")[1].split()[0] for line in p.stderr.splitlines()
            if "file=" in line}, p


def fail(what):
    print("FAIL:", what, file=sys.stderr)
    sys.exit(1)


def case_no_osmesa(tmp):
    cmds = {
        "run": ["run", MODEL, "-o", os.path.join(tmp, "r.json")],
        "check": ["check", MODEL],
        "components": ["components", "hydraulic.volume"],
        "import": ["import", HMF, "-o", os.path.join(tmp, "tank.xml")],
        "validate": ["validate", HVC],
        "batch --list": ["batch", PLAN, "--list", "-o", os.path.join(tmp, "sweep")],
    }
    for name, args in cmds.items():
        files, p = opened(args, tmp)
        if p.returncode != 0:
            fail(f"{name}: exit {p.returncode}\n{p.stderr[-2000:]}")
        if not any("libhoplite.so" in f for f in files):
            fail(f"{name}: LD_DEBUG reports no libhoplite.so: the check sees nothing")
        drawing = sorted(f for f in files if any(d in f for d in DRAWING))
        if drawing:
            fail(f"hoplite {name} maps {drawing}")
        print(f"ok: hoplite {name}: {len(files)} files opened, no drawing library")
    files, p = opened(["render", MODEL, "-o", os.path.join(tmp, "d.svg")], tmp)
    if p.returncode != 0:
        fail(f"render: exit {p.returncode}\n{p.stderr[-2000:]}")
    for want in ("libhoplite-draw", "libOSMesa"):
        if not any(want in f for f in files):
            fail(f"render opened no {want}: the check could not see it")
    print("ok: hoplite render opens libhoplite-draw and libOSMesa")


def case_missing(tmp):
    env = dict(os.environ, HOPLITE_DRAW_LIBRARY=os.path.join(tmp, "no-such-libhoplite-draw.so"))
    for args in (["render", MODEL, "-o", os.path.join(tmp, "d.png")],
                 ["plot", os.path.join(tmp, "r.json"), "-o", os.path.join(tmp, "p.png")]):
        p = run(args, env=env)
        if p.returncode == 0 or "no-such-libhoplite-draw.so" not in p.stderr or \
                "drawing library" not in p.stderr:
            fail(f"{args[0]} without the drawing library: exit {p.returncode}, {p.stderr!r}")
        if os.path.exists(args[-1]):
            fail(f"{args[0]} wrote {args[-1]}")
        print(f"ok: {args[0]}: {p.stderr.strip()}")
    for args in (["run", MODEL, "-o", os.path.join(tmp, "r.json")], ["check", MODEL]):
        p = run(args, env=env)
        if p.returncode != 0:
            fail(f"{args[0]} needs the drawing library: exit {p.returncode} {p.stderr}")
    print("ok: run and check work without it")


def main():
    cases = {"no_osmesa": case_no_osmesa, "missing": case_missing}
    with tempfile.TemporaryDirectory(prefix="hoplite-lazydraw-") as tmp:
        cases[CASE](tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
