#!/usr/bin/python3
"""tests/robust — the resource limits set on the command line (docs/robustness.md, "Limits").

Every limit of the table is lowered with `--limit NAME=VALUE` (or `--max-memory SIZE`) below
what a small real input needs, for each command that reads that input; the command must
exit 3, say on stderr the limit's value as hoplite writes it ("100 bytes", "1 KiB", "2") and
the option that raises it, and write no output file (nor create an output folder). Raising
a default lets an input that exceeds it go; malformed --limit options are usage errors
(exit 2) that name the option and list the limits.

Usage: limits_cli.py HOPLITE_EXE SOURCE_ROOT CASE   (CASE: see CASES at the end)
"""
import json
import os
import subprocess
import sys
import tempfile

EXE, ROOT = sys.argv[1], sys.argv[2]
MODEL = os.path.join(ROOT, "tests/cli/models/flow_volume.xml")        # 1 kB, 5 components
SUB_MAIN = os.path.join(ROOT, "tests/netlist/models/sub_main.xml")    # subsystem files, 2 deep
HMF = os.path.join(ROOT, "tests/import/models/tank_fill.hmf")
HVC = os.path.join(ROOT, "tests/import/models/tank_fill.hvc")         # .hvd of about 10 kB
BATCH_MODEL = os.path.join(ROOT, "tests/batch/models/charge.xml")
DIAG_MODEL = os.path.join(ROOT, "tests/diagnose/models/vcm.xml")
NAMES = ["file-size", "xml-depth", "attr-size", "subsystem-depth", "components", "elements",
         "memory", "ref-size", "plan-size", "plan-runs", "measured-size", "measured-columns",
         "measured-field"]


def run(args, cwd):
    p = subprocess.run([EXE] + args, cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr


def fail(why, args, code, err):
    sys.exit("FAIL: %s\n  command: hoplite %s\n  exit %d\n  stderr:\n%s" %
             (why, " ".join(args), code, err))


def expect_exit(work, args, want, why, texts):
    """args exit with code want and every text in stderr; returns stderr."""
    code, err = run(args, work)
    if code != want:
        fail("expected exit %d (%s)" % (want, why), args, code, err)
    if "runtime error:" in err or "Sanitizer" in err:
        fail("a sanitizer report", args, code, err)
    for t in texts:
        if t not in err:
            fail("stderr does not say %r" % t, args, code, err)
    return err


def expect_limit(work, args, texts, outputs=()):
    """args exit 3 with every text in stderr, and none of outputs (in work) exists."""
    err = expect_exit(work, args, 3, "a limit exceeded", texts)
    code = 3
    for o in outputs:
        if os.path.exists(os.path.join(work, o)):
            fail("output %s was written" % o, args, code, err)
    leftovers = [f for f in os.listdir(work) if ".tmp." in f]
    if leftovers:
        fail("temporary files left: %s" % leftovers, args, code, err)
    print("ok: hoplite %s -> exit 3: %s" % (" ".join(args), err.strip().splitlines()[-1]))


def expect_ok(work, args, outputs=()):
    code, err = run(args, work)
    if code != 0:
        fail("expected exit 0", args, code, err)
    for o in outputs:
        if not os.path.exists(os.path.join(work, o)):
            fail("output %s was not written" % o, args, code, err)
    print("ok: hoplite %s -> exit 0" % " ".join(args))


def write(work, name, text):
    with open(os.path.join(work, name), "w") as f:
        f.write(text)
    return name


# ---------------------------------------------------------------- netlist limits ----

def case_file_size(work):
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--limit", "file-size=100"],
                 ["more than the limit of 100 bytes", "raise it with --limit file-size=SIZE"],
                 ["out.json"])
    expect_limit(work, ["check", MODEL, "--limit=file-size=1KiB"],
                 ["more than the limit of 1 KiB", "--limit file-size=SIZE"])
    # the option also stands before the command's name
    expect_limit(work, ["--limit", "file-size=1KiB", "render", MODEL, "-o", "d.svg"],
                 ["more than the limit of 1 KiB"], ["d.svg"])
    # a Hopsan model: hoplite import and a .hmf run
    expect_limit(work, ["import", HMF, "-o", "out.xml", "--limit", "file-size=2KiB"],
                 ["more than the limit of 2 KiB", "raise it with --limit file-size=SIZE"],
                 ["out.xml"])
    expect_limit(work, ["run", HMF, "--csv", "out.csv", "--limit", "file-size=2KiB"],
                 ["more than the limit of 2 KiB"], ["out.csv"])
    # a validation case (.hvc) and its model
    expect_limit(work, ["validate", HVC, "--json", "--limit", "file-size=100"],
                 ["more than the limit of 100 bytes", "--limit file-size=SIZE"])


def case_xml_depth(work):
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--limit", "xml-depth=1"],
                 ["nested deeper than the limit of 1 levels",
                  "raise it with --limit xml-depth=N"], ["out.json"])
    # 70 nested subsystems: over the default (64), read under a raised limit
    deep = write(work, "deep.xml", "<model>\n" + "".join(
        '<subsystem name="s%d">\n' % i for i in range(70)) + "</subsystem>" * 70 + "</model>\n")
    expect_limit(work, ["check", deep], ["nested deeper than the limit of 64 levels",
                                         "--limit xml-depth=N"])
    expect_ok(work, ["check", deep, "--limit", "xml-depth=100"])
    # a Hopsan model is bounded the same way, as its elements arrive
    expect_limit(work, ["check", HMF, "--limit", "xml-depth=3"],
                 ["nested deeper than the limit of 3 levels", "--limit xml-depth=N"])
    expect_ok(work, ["check", HMF])


def case_attr_size(work):
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--limit", "attr-size=4"],
                 ["more than the limit of 4 bytes", "raise it with --limit attr-size=SIZE"],
                 ["out.json"])


def case_subsystem_depth(work):
    expect_limit(work, ["run", SUB_MAIN, "-o", "out.json", "--limit", "subsystem-depth=1"],
                 ["nested deeper than the limit of 1 (max_subsystem_depth)",
                  "raise it with --limit subsystem-depth=N"], ["out.json"])
    # model.xml -> a.xml -> b.xml: two levels of subsystem files
    write(work, "b.xml", '<model name="b"/>\n')
    write(work, "a.xml", '<model name="a">\n<subsystem name="b" file="b.xml"/>\n</model>\n')
    top = write(work, "model.xml",
                '<model name="top">\n<subsystem name="a" file="a.xml"/>\n</model>\n')
    expect_limit(work, ["check", top, "--limit", "subsystem-depth=1"],
                 ["a.xml:2: error: subsystem files are nested deeper than the limit of 1",
                  "--limit subsystem-depth=N"])
    expect_ok(work, ["check", top, "--limit", "subsystem-depth=2"])
    # Hopsan external subsystems: top.hmf -> a.hmf -> b.hmf is two levels
    sysfile = ('<?xml version="1.0"?>\n<hopsanmodelfile hmfversion="0.4">\n'
               '<system typename="Subsystem" name="%s">\n'
               '<simulationtime stop="0.1" start="0" timestep="0.001"/>\n'
               '<objects>%s</objects>\n<connections/>\n</system>\n</hopsanmodelfile>\n')
    ext = '<system typename="Subsystem" name="%s" external_path="%s"/>'
    write(work, "b.hmf", sysfile % ("B", ""))
    write(work, "a.hmf", sysfile % ("A", ext % ("B", "b.hmf")))
    top = write(work, "top.hmf", sysfile % ("Top", ext % ("A", "a.hmf")))
    expect_limit(work, ["import", top, "-o", "out.xml", "--limit", "subsystem-depth=1"],
                 ["nested deeper than the limit of 1 (max_subsystem_depth) at 'b.hmf'",
                  "raise it with --limit subsystem-depth=N"], ["out.xml"])
    code, err = run(["import", top, "-o", "out.xml", "--limit", "subsystem-depth=2"], work)
    if "max_subsystem_depth" in err:
        fail("a depth of 2 is within --limit subsystem-depth=2", ["import", top], code, err)
    if os.path.exists(os.path.join(work, "out.xml")):
        os.unlink(os.path.join(work, "out.xml"))


def case_components(work):
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--limit", "components=2"],
                 ["more than the limit of 2 components and subsystems",
                  "raise it with --limit components=N"], ["out.json"])
    expect_ok(work, ["check", MODEL, "--limit", "components=5"])


def case_elements(work):
    expect_limit(work, ["check", MODEL, "--limit", "elements=5"],
                 ["more than the limit of 5 elements", "raise it with --limit elements=N"])
    expect_limit(work, ["check", HMF, "--limit", "elements=5"],
                 ["more than the limit of 5 elements", "raise it with --limit elements=N"])


# ---------------------------------------------------------------- results memory ----

def case_memory(work):
    # 12 variables x 101 samples: (12 + 1) x 101 x 8 B = 10504 B
    needed = "the results would need 10504 bytes (10.3 KiB) for 12 variables x 101 samples"
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--csv", "out.csv",
                        "--max-memory", "8KiB"],
                 [needed, "results memory limit of 8 KiB = 8192 bytes",
                  "raise it with --max-memory SIZE"], ["out.json", "out.csv"])
    expect_limit(work, ["run", MODEL, "-o", "out.json", "--limit", "memory=10503"],
                 ["memory limit of 10503 bytes (10.3 KiB); raise it"], ["out.json"])
    expect_ok(work, ["run", MODEL, "-o", "out.json", "--limit", "memory=10504"], ["out.json"])
    os.unlink(os.path.join(work, "out.json"))
    # the last setting wins; a raised default lets the run go
    expect_ok(work, ["run", MODEL, "-o", "out.json", "--max-memory", "1KiB",
                     "--max-memory", "4GiB"], ["out.json"])
    with open(os.path.join(work, "out.json")) as f:
        if len(json.load(f)["time"]) != 101:
            fail("the run under --max-memory 4GiB did not log 101 samples", [], 0, "")
    os.unlink(os.path.join(work, "out.json"))
    # hoplite check and import check the buffers too
    expect_limit(work, ["check", MODEL, "--max-memory", "1KiB"], ["results memory limit"])
    expect_limit(work, ["import", HMF, "-o", "out.xml", "--max-memory", "1KiB"],
                 ["results memory limit of 1 KiB"], ["out.xml"])


def case_samples(work):
    # 2e8 samples (a step of 1e-5 s over 2000 s): 12 variables need 20.8 GB, more than the
    # default 1 GiB. The run does not start: no results, no step taken.
    args = ["run", MODEL, "-o", "out.json", "--stop", "2000", "--step", "1e-5",
            "--samples", "200000000"]
    expect_limit(work, args, ["the results would need 20800000000 bytes (19.4 GiB) for 12 "
                              "variables x 200000000 samples",
                              "more than the results memory limit of 1 GiB = 1073741824 bytes",
                              "raise it with --max-memory SIZE"], ["out.json"])
    # the same under --max-memory 16GiB is still too much: the needed and allowed bytes
    expect_limit(work, args + ["--max-memory", "16GiB"],
                 ["20800000000 bytes", "limit of 16 GiB = 17179869184 bytes"], ["out.json"])


def case_check_no_alloc(work):
    # `hoplite check` compares what the results would need with the limit but allocates
    # none of it: 4e6 samples of 12 variables need 416 MB, under the default 1 GiB; the
    # check must pass with its process never near that size. Over the limit it fails.
    import resource
    text = open(MODEL).read()
    sim = '<simulation start="0" stop="0.2" step="1e-4" samples="101"/>'
    if sim not in text:
        fail("the model's <simulation> line changed", [MODEL], 0, "")
    model = write(work, "big.xml",
                  text.replace(sim, '<simulation start="0" stop="40" step="1e-5" '
                                    'samples="4000000"/>'))
    over = write(work, "over.xml",
                 text.replace(sim, '<simulation start="0" stop="2000" step="1e-5" '
                                   'samples="200000000"/>'))
    args = ["check", model]
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    expect_exit(work, args, 0, "the check passes", [])
    peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    if peak_mb > 300 or before / 1024.0 > 300:
        fail("hoplite check grew to %.0f MB for a 416 MB result" % peak_mb, args, 0, "")
    print("ok: check of a 416 MB result peaked at %.0f MB" % peak_mb)
    expect_limit(work, ["check", over], ["the results would need 20800000000 bytes"])


# ---------------------------------------------------------------- other readers ----

def case_ref_size(work):
    expect_limit(work, ["validate", HVC, "--json", "--limit", "ref-size=1KiB"],
                 ["more than the limit of 1 KiB", "raise it with --limit ref-size=SIZE"])
    expect_limit(work, ["validate", HVC, "--max-memory", "1KiB"], ["results memory limit"])


def plan(work, nvariants, extra=""):
    runs = ", ".join('{"name": "v%d", "set": {"kc": %d}}' % (i, i + 1) for i in range(nvariants))
    return write(work, "plan.json", '{"model": "%s", %s"variants": [%s]}\n' %
                 (BATCH_MODEL, extra, runs))


def case_plan_size(work):
    p = plan(work, 2)
    expect_limit(work, ["batch", p, "-o", "out", "--limit", "plan-size=64"],
                 ["larger than the limit of 64 bytes", "raise it with --limit plan-size=SIZE"],
                 ["out"])


def case_plan_runs(work):
    p = plan(work, 3)
    expect_limit(work, ["batch", p, "-o", "out", "--limit", "plan-runs=2"],
                 ["the limit of 2 runs", "raise it with --limit plan-runs=N"], ["out"])
    g = write(work, "grid.json", '{"model": "%s", "sweeps": [{"name": "g", "grid": '
              '{"kc": [1, 2, 3], "volume": ["1 L", "2 L"]}}]}\n' % BATCH_MODEL)
    expect_limit(work, ["batch", g, "-o", "out", "--limit", "plan-runs=5"],
                 ["the grid has more runs than the limit of 5 runs", "--limit plan-runs=N"],
                 ["out"])
    s = write(work, "lhs.json", '{"model": "%s", "sweeps": [{"name": "s", "lhs": '
              '{"kc": {"min": 1, "max": 2}}, "samples": 7, "seed": 1}]}\n' % BATCH_MODEL)
    expect_limit(work, ["batch", s, "--list", "--limit", "plan-runs=6"],
                 ["sweeps[0].samples: 7 runs, more than the limit of 6 runs"])
    # every run is checked under the memory limit before a worker starts (workers, forked,
    # inherit the limits)
    expect_limit(work, ["batch", p, "-o", "out", "--max-memory", "1KiB"],
                 ["results memory limit of 1 KiB"], ["out"])


def measured(work):
    rows = ["time,pA.out,pB.out", "s,bar,bar"]
    rows += ["%g,%g,%g" % (0.01 * i, 10 + i, 5 + i) for i in range(30)]
    return write(work, "data.csv", "\n".join(rows) + "\n")


def case_measured(work):
    d = measured(work)
    base = ["diagnose", DIAG_MODEL, d, "-o", "out"]
    expect_limit(work, base + ["--limit", "measured-size=256"],
                 ["file larger than the limit of 256 bytes",
                  "raise it with --limit measured-size=SIZE"], ["out"])
    expect_limit(work, base + ["--limit", "measured-columns=2"],
                 ["more than the limit of 2 columns",
                  "raise it with --limit measured-columns=N"], ["out"])
    expect_limit(work, base + ["--limit", "measured-field=3"],
                 ["a field is longer than the limit of 3 bytes",
                  "raise it with --limit measured-field=SIZE"], ["out"])
    expect_limit(work, base + ["--limit", "file-size=100"],
                 ["more than the limit of 100 bytes (max_file_bytes)"], ["out"])


# ---------------------------------------------------------------- usage errors ----

def expect_usage(work, args, texts):
    err = expect_exit(work, args, 2, "usage", texts)
    print("ok: hoplite %s -> exit 2: %s" % (" ".join(args), err.strip()))


def case_usage(work):
    every = "the limits are: " + ", ".join(NAMES)
    expect_usage(work, ["run", MODEL, "--limit", "file-sise=1MiB"],
                 ["unknown limit 'file-sise' (did you mean 'file-size'?)", every])
    expect_usage(work, ["check", MODEL, "--limit", "bogus=3"], ["unknown limit 'bogus'", every])
    expect_usage(work, ["run", MODEL, "--limit", "memory"], ["expected NAME=VALUE"] + NAMES)
    expect_usage(work, ["run", MODEL, "--limit"], ["--limit needs NAME=VALUE"])
    expect_usage(work, ["run", MODEL, "--max-memory"], ["--max-memory needs a SIZE"])
    expect_usage(work, ["run", MODEL, "--limit", "file-size=12XB"],
                 ["--limit file-size: '12XB' is not a whole number of bytes", "KiB, MiB, GiB"])
    expect_usage(work, ["run", MODEL, "--limit", "components=1KiB"],
                 ["'1KiB' is not a whole number"])
    expect_usage(work, ["run", MODEL, "--limit", "components=0"], ["'0' is out of range"])
    expect_usage(work, ["run", MODEL, "--limit", "xml-depth=300"],
                 ["xml-depth is from 1 to 256"])
    expect_usage(work, ["run", MODEL, "--max-memory", "-5"], ["--max-memory: '-5' is not"])
    expect_usage(work, ["run", MODEL, "--max-memory", "99999999999999999999"],
                 ["out of range"])
    # nothing ran, nothing was written
    if os.listdir(work):
        fail("a usage error wrote %s" % os.listdir(work), [], 2, "")
    # 'hoplite help limits' lists every limit with its default (each --help points there)
    code = subprocess.run([EXE, "help", "limits"], capture_output=True, text=True)
    for t in NAMES + ["--max-memory SIZE", "file-size         64 MiB ",
                      "memory            1 GiB  ", "plan-runs         1000000 "]:
        if t not in code.stdout:
            fail("hoplite help limits does not list %r" % t, ["help", "limits"], 0, code.stdout)
    print("ok: hoplite run --help lists the limits")


CASES = {
    "file_size": case_file_size, "xml_depth": case_xml_depth, "attr_size": case_attr_size,
    "subsystem_depth": case_subsystem_depth, "components": case_components,
    "elements": case_elements, "memory": case_memory, "samples": case_samples,
    "check_no_alloc": case_check_no_alloc,
    "ref_size": case_ref_size, "plan_size": case_plan_size, "plan_runs": case_plan_runs,
    "measured": case_measured, "usage": case_usage,
}

if __name__ == "__main__":
    with tempfile.TemporaryDirectory(prefix="hoplite-limits-") as w:
        CASES[sys.argv[3]](w)
