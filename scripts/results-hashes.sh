#!/usr/bin/env bash
# One hash per model run, to show that a refactor leaves results bit-identical.
#   bash scripts/results-hashes.sh [BUILD_DIR] > hashes.txt     (BUILD_DIR defaults to build)
# Runs, with BUILD_DIR/tools/hoplite: every shared Hopsan model (../shared/hopsan-validation,
# `run` of each model.hmf and `validate` of each case.hvc), every example (the base model and
# each scenario or variant its scripts run) and every test model (tests/**/*.xml, *.hmf).
# Prints one line per run: "<sha256>  <label>". For a run that writes results, the hash is
# of the results JSON without simulation.wall_s and .run_id (keys sorted); for one that fails (a bad
# model, on purpose) or a `validate`, it is of the exit code, standard output and standard
# error, so that changed diagnostics show too. The build folder's own path (a message names
# the plug-in it loads) is written as <BUILD>, so two build folders compare. Compare two
# outputs with diff.
# Runs one model at a time (the machine is shared); takes about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
exec /usr/bin/python3 - "$build" <<'PY'
import glob, hashlib, json, os, shlex, subprocess, sys, tempfile, shutil

build = sys.argv[1]
root = os.getcwd()
build_abs = os.path.abspath(build).encode()
hoplite = os.path.abspath(os.path.join(build, "tools", "hoplite"))
plugin = os.path.abspath(os.path.join(build, "examples", "plugins", "libpump_logic.so"))
shared = os.path.normpath(os.path.join(root, "..", "shared", "hopsan-validation"))
if not os.path.isfile(hoplite):
    sys.exit(f"results-hashes: no {hoplite} (build first)")
tmp = tempfile.mkdtemp(prefix="hoplite-hashes.")


def sha(b):
    return hashlib.sha256(b.replace(build_abs, b"<BUILD>")).hexdigest()


def run(label, args, cwd=root):
    """hoplite run ARGS -o TMP; prints the hash of the JSON or of the failure."""
    out = os.path.join(tmp, "r.json")
    if os.path.exists(out):
        os.unlink(out)
    p = subprocess.run([hoplite, "run"] + args + ["-o", out], cwd=cwd, capture_output=True)
    if p.returncode == 0 or os.path.exists(out):
        with open(out) as f:
            d = json.load(f)
        d["simulation"].pop("wall_s", None)
        d["simulation"].pop("run_id", None)  # each run's own (it ties the files of a run)
        h = sha(json.dumps(d, sort_keys=True).encode())
        if p.returncode != 0:
            h = sha(h.encode() + b"exit %d" % p.returncode)
    else:
        h = sha(b"exit %d\n" % p.returncode + p.stdout + b"\n" + p.stderr)
    print(f"{h}  {label}", flush=True)


def plain(label, args, cwd=root):
    p = subprocess.run([hoplite] + args, cwd=cwd, capture_output=True)
    print(f"{sha(b'exit %d' % p.returncode + p.stdout + p.stderr)}  {label}", flush=True)


try:
    for m in sorted(glob.glob(os.path.join(shared, "*", "model.hmf"))):
        run("hopsan/" + os.path.basename(os.path.dirname(m)), [m])
    for c in sorted(glob.glob(os.path.join(shared, "*", "case.hvc"))):
        d = os.path.dirname(c)
        plain("validate/" + os.path.basename(d), ["validate", "case.hvc"], cwd=d)

    # examples/step-response
    run("examples/step-response", ["examples/step-response/model.xml"])
    # examples/forklift-steering: the plan of forklift.py (its runs, with their --set)
    fk = os.path.join(root, "examples", "forklift-steering")
    sys.path.insert(0, fk)
    import forklift  # noqa: E402
    for name in sorted(forklift.PLAN):
        cmd = forklift.hoplite_cmd(hoplite, name, "IGNORED", plugin)
        i = cmd.index("-o")
        args = cmd[2:i] + cmd[i + 2:]
        run("examples/forklift-steering/" + name, args, cwd=fk)
    # examples/telehandler: the base model and each scenario's arguments
    th = os.path.join(root, "examples", "telehandler")
    run("examples/telehandler", [os.path.join(th, "model.xml")])
    for a in sorted(glob.glob(os.path.join(th, "scenarios", "*.args"))):
        args = []
        for line in open(a):
            line = line.strip()
            if line and not line.startswith("#"):
                args += shlex.split(line)
        run("examples/telehandler/" + os.path.basename(a)[:-5],
            [os.path.join(th, "model.xml")] + args)
    # examples/plugins/pump-logic/demo.xml names its plug-in beside it: a copy of the
    # model with the build's plug-in in a temporary folder
    demo = os.path.join(tmp, "demo")
    os.mkdir(demo)
    shutil.copy(os.path.join(root, "examples", "plugins", "pump-logic", "demo.xml"), demo)
    shutil.copy(plugin, demo)
    run("examples/plugins/pump-logic/demo", ["demo.xml", "--allow-plugins"], cwd=demo)
    # examples/plugins/rated-orifice/demo.xml: the same, with its own plug-in
    ro = os.path.join(tmp, "rated-orifice")
    os.mkdir(ro)
    shutil.copy(os.path.join(root, "examples", "plugins", "rated-orifice", "demo.xml"), ro)
    shutil.copy(os.path.join(os.path.dirname(plugin), "librated_orifice.so"), ro)
    run("examples/plugins/rated-orifice/demo", ["demo.xml", "--allow-plugins"], cwd=ro)

    # the test models (a plug-in type needs the build's plug-in; bad models on purpose)
    tests = sorted(glob.glob("tests/**/*.xml", recursive=True) +
                   glob.glob("tests/**/*.hmf", recursive=True))
    for m in tests:
        args = [m]
        if "plugin_logic" in m:
            args += ["--plugin", plugin]
        run(m, args)
finally:
    shutil.rmtree(tmp, ignore_errors=True)
PY
