#!/usr/bin/python3
"""hoplite studio in a real browser (issue 20): Debian's chromium, headless, driven by
playwright-core from npm (tests/studio/browser.mjs). playwright-core is installed by
`npm ci` from tests/studio/package.json and package-lock.json into a cache folder outside
the source tree (HOPLITE_TEST_CACHE, else $XDG_CACHE_HOME/hoplite or ~/.cache/hoplite); the
test SKIPs (exit 77) with the reason when chromium, node or npm is missing or the install
fails. Screenshots go to the build folder (tests/studio/artifacts/).

Usage: test_browser.py CASE
"""
import difflib
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_server import EXE, Studio  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ["HOPLITE_SOURCE_ROOT"]
BUILD = os.environ["HOPLITE_BUILD_ROOT"]
SHARED = os.path.join(os.path.dirname(SRC), "shared", "hopsan-validation")
ART = os.path.join(BUILD, "tests", "studio", "artifacts")
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")


def skip(why):
    print("SKIP:", why)
    sys.exit(77)


def node_modules():
    """The folder holding playwright-core, installed by npm ci once per lock file."""
    for tool in ("node", "npm"):
        if not shutil.which(tool):
            skip(f"{tool} is not installed (the browser tests need Node.js and npm)")
    if not os.access(CHROMIUM, os.X_OK):
        skip(f"{CHROMIUM} is missing (Debian package chromium; scripts/install-deps.sh)")
    lock = open(os.path.join(HERE, "package-lock.json"), "rb").read()
    base = os.environ.get("HOPLITE_TEST_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "hoplite")
    d = os.path.join(base, "studio-node-" + hashlib.sha256(lock).hexdigest()[:16])
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, ".lock"), "w") as lk:
        fcntl.flock(lk, fcntl.LOCK_EX)  # the cases run in parallel: one npm ci at a time
        if not os.path.isfile(os.path.join(d, "node_modules", "playwright-core", "package.json")):
            for f in ("package.json", "package-lock.json"):
                shutil.copy(os.path.join(HERE, f), d)
            r = subprocess.run(["npm", "ci", "--no-audit", "--no-fund", "--ignore-scripts"],
                               cwd=d, capture_output=True, text=True, timeout=300)
            if r.returncode != 0:
                skip("npm ci of playwright-core failed: " + (r.stderr or r.stdout)[-400:])
    return d


def served_folder():
    """A folder with the models the cases open: copies, so that nothing of the source
    tree is written."""
    d = tempfile.mkdtemp(prefix="hoplite-studio-browser-")
    for name in ("step-response", "forklift-steering", "telehandler"):
        shutil.copytree(os.path.join(SRC, "examples", name), os.path.join(d, name),
                        ignore=shutil.ignore_patterns("results", "diagnose"))
    for name in ("position-servo", "load-sensing-system", "sub-system-example"):
        src = os.path.join(SHARED, name)
        if not os.path.isdir(src):
            skip(f"{src} is missing (Hopsan's validation models, ../shared)")
        shutil.copytree(src, os.path.join(d, name))
    return d


def results_hash(model, cwd):
    out = os.path.join(cwd, os.path.basename(model) + ".results.json")
    r = subprocess.run([EXE, "run", model, "-o", out], capture_output=True, text=True, cwd=cwd)
    if r.returncode != 0:
        raise AssertionError(f"hoplite run {model}: {r.stderr}")
    d = json.load(open(out))
    # what differs between two runs of one model: the wall time and the run's own id
    d["simulation"].pop("wall_s", None)
    d["simulation"].pop("run_id", None)
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def gauge_of(results):
    """The logged gauge.out series of a results document."""
    return results["variables"]["gauge.out"]["values"]


def main():
    case = sys.argv[1]
    nm = node_modules()
    os.makedirs(ART, exist_ok=True)
    d = served_folder()
    plugin = os.environ["HOPLITE_PUMP_LOGIC"]
    s = Studio(d, "--plugin", plugin)
    try:
        env = dict(os.environ, STUDIO_URL=s.url, STUDIO_ARTIFACTS=ART, STUDIO_NODE_MODULES=nm,
                   CHROMIUM=CHROMIUM)
        r = subprocess.run(["node", os.path.join(HERE, "browser.mjs"), case], env=env,
                           capture_output=True, text=True, timeout=240)
        print(r.stdout)
        if r.stderr:
            print(r.stderr)
        if r.returncode != 0:
            raise AssertionError(f"browser case {case} failed")
        results = [json.loads(line[7:]) for line in r.stdout.splitlines()
                   if line.startswith("RESULT ")]
        if case == "build_step":
            saved = os.path.join(d, results[0]["saved"])
            print(open(saved).read())
            a = results_hash(saved, d)
            b = results_hash(os.path.join(SRC, "examples", "step-response", "model.xml"), d)
            print("results hash, saved from the page:", a)
            print("results hash, examples/step-response:", b)
            if a != b:
                raise AssertionError("hoplite run of the saved model differs from the example")
            print("ok: hoplite run of the saved file gives the example's results")
            # saving the unchanged example leaves it as it was, byte for byte
            st, j, _ = s.request("GET", "/api/open?path=step-response/model.xml")
            before = open(os.path.join(d, "step-response", "model.xml"), "rb").read()
            st2, j2, _ = s.request("POST", "/api/save?path=step-response/model.xml",
                                   body=j["model"])
            after = open(os.path.join(d, "step-response", "model.xml"), "rb").read()
            if not (st2 == 200 and not j2["written"] and before == after):
                raise AssertionError(f"saving the unchanged model changed it: {st2} {j2}")
            print("ok: saving the unchanged model leaves the file byte-identical")
        if case == "group":
            # the grouped model runs as the example does: the same final gauge pressure
            def final_gauge(model):
                out = os.path.join(d, os.path.basename(model) + ".final.json")
                r2 = subprocess.run([EXE, "run", model, "-o", out], capture_output=True,
                                    text=True, cwd=d)
                if r2.returncode != 0:
                    raise AssertionError(f"hoplite run {model}: {r2.stderr}")
                res = json.load(open(out))
                return res
            saved = os.path.join(d, results[0]["saved"])
            print(open(saved).read())
            a = final_gauge(saved)
            b = final_gauge(os.path.join(SRC, "examples", "step-response", "model.xml"))
            ga, gb = gauge_of(a), gauge_of(b)
            print("final gauge.out: grouped", ga[-1], "example", gb[-1])
            if ga != gb:
                raise AssertionError("the grouped model's gauge differs from the example's")
            print("ok: hoplite run of the grouped file gives the example's gauge series, "
                  "sample for sample")
        if case == "rotate_flip":
            text = open(os.path.join(d, results[0]["saved"])).read()
            if 'name="orifice" x="240" y="100" rotate="90">' not in text:
                raise AssertionError("the saved file does not carry the orifice's rotate=\"90\"")
            print("ok: the saved file carries rotate=\"90\" on the orifice")
        if case == "save_edit":
            # the saved file is the original with Kc's one attribute value changed
            orig = open(os.path.join(SRC, "examples", "step-response", "model.xml")).read()
            now = open(os.path.join(d, results[0]["saved"])).read()
            a, b = orig.splitlines(keepends=True), now.splitlines(keepends=True)
            changed = [(x, y) for x, y in zip(a, b) if x != y]
            print("".join(difflib.unified_diff(a, b, "original", "saved")))
            want = ('<param name="Kc" value="kc"/>', '<param name="Kc" value="2e-11"/>')
            if len(a) != len(b) or len(changed) != 1 or \
                    changed[0][0].replace(*want) != changed[0][1] or want[0] not in changed[0][0]:
                raise AssertionError("the save changed more than Kc's value")
            print("ok: the saved file differs from the original in Kc's value only")
    finally:
        rc = s.stop()
        shutil.rmtree(d, ignore_errors=True)
    if rc != 0:
        raise AssertionError(f"the studio exited with {rc}")


main()
