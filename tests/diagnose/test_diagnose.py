#!/usr/bin/python3
"""tests/diagnose — `hoplite diagnose` and `hoplite synth` run as a user would.

Usage: test_diagnose.py CASE   (environment: HOPLITE_EXE, DIAG_MODELS)
Cases: see CASES at the end. The matrix cases hide one effect with `hoplite synth`
(effect size drawn in the catalogue's test range, noise, quantisation, sensor offsets and
gains, a time shift, a 4x finer time step) and check that diagnose names it (or lists it
among "X or Y"), that the fitted parameter is within 20 % of the truth when reported as
identifiable, and that the gap shrinks by at least 70 % of what the true structure's fit
achieves. `matrix_long` runs the larger matrix (meson option long_tests) and prints its
accuracy and false-alarm figures.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

EXE = os.environ.get("HOPLITE_EXE", "hoplite")
MODELS = os.environ.get("DIAG_MODELS", os.path.join(os.path.dirname(__file__), "models"))
LOGS = {"vcm.xml": "pA.out,pB.out,pos.out", "apc.xml": "p_acc.out,q_pump.out",
        "cbv.xml": "p_acc.out,p_back.out"}


def run(args, expect=0):
    p = subprocess.run([EXE] + args, capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        sys.stderr.write("command: %s\nexit %d (expected %d)\nstdout:\n%s\nstderr:\n%s\n" %
                         (" ".join(args), p.returncode, expect, p.stdout, p.stderr))
        raise SystemExit(1)
    return p


def synth(work, model, name, seed, effect=None, extra=()):
    data = os.path.join(work, name + ".csv")
    truth = os.path.join(work, name + ".truth.json")
    args = ["synth", os.path.join(MODELS, model), "-o", data, "--log", LOGS[model],
            "--seed", str(seed), "--truth", truth] + list(extra)
    if effect:
        args += ["--effect", effect]
    run(args)
    with open(truth) as f:
        return data, json.load(f)


def diagnose(work, model, data, name, seed=1, extra=()):
    out = os.path.join(work, name + ".report")
    p = run(["diagnose", os.path.join(MODELS, model), data, "-o", out, "--quiet",
             "--seed", str(seed), "--jobs", "2"] + list(extra))
    with open(os.path.join(out, "diagnosis.json")) as f:
        return json.load(f), p.stdout


def check_effect(work, model, effect, seed, verbose=True):
    """Returns (named_right, param_ok, shrink_ok, record)."""
    data, truth = synth(work, model, "%s_%d" % (effect, seed), seed, effect)
    rep, out = diagnose(work, model, data, "%s_%d" % (effect, seed), seed)
    r1 = rep["rounds"][0]
    names = [(a["effect"], a["component"]) for a in rep["accepted"]]
    cands = {(c["effect"], c["component"]): c for c in r1["candidates"]}
    # "X or Y": the ambiguous alternatives of the winner count as named
    for c in r1["candidates"]:
        if c["ambiguous"]:
            names.append((c["effect"], c["component"]))
    key = (truth["effect"], truth["component"])
    named = key in names
    par_ok = True
    shrink_ok = False
    gap0, gap1 = rep["gap_before"], rep["gap_after"]
    gap_true = None
    if named:
        c = cands[key]
        if c.get("identifiable"):
            for pname, tv in truth["parameters"].items():
                fv = c["parameters"][pname]["value"]
                if abs(fv - tv) > 0.2 * abs(tv):
                    par_ok = False
        gap_true = c.get("gap")
        if gap_true is not None:
            shrink_ok = (gap0 - gap1) >= 0.7 * (gap0 - gap_true) - 1e-12
    rec = "%-22s seed %d: truth %s -> %s | %s" % (
        effect, seed, truth["parameters"], out.strip().replace("\n", " | "),
        "gap %.4f -> %.4f (true structure %s)" % (gap0, gap1, gap_true))
    if verbose:
        print(rec)
    return named, par_ok, shrink_ok, rep


def case_matrix(model, effects, seeds=(1,)):
    def f(work):
        bad = 0
        for e in effects:
            for s in seeds:
                named, par_ok, shrink_ok, rep = check_effect(work, model, e, s)
                if not (named and par_ok and shrink_ok):
                    print("  FAILED: named %s, parameter within 20 %% %s, gap shrink %s" %
                          (named, par_ok, shrink_ok))
                    bad += 1
        return bad == 0
    return f


def case_negative(model, seeds):
    def f(work):
        hits = 0
        for s in seeds:
            data, _ = synth(work, model, "none_%d" % s, s)
            rep, out = diagnose(work, model, data, "none_%d" % s, s)
            print("seed %d: %s" % (s, out.strip().replace("\n", " | ")))
            if rep["verdict"] == "nothing significant":
                hits += 1
        print("nothing significant in %d of %d seeds" % (hits, len(seeds)))
        return hits >= 0.95 * len(seeds)
    return f


def case_unexplained(work):
    """A wrong load mass is outside the catalogue: no confident wrong name."""
    data, _ = synth(work, "vcm.xml", "mass", 3, None, ["--set", "mass.m=300"])
    rep, out = diagnose(work, "vcm.xml", data, "mass", 3)
    print(out)
    return rep["verdict"] == "unexplained residual remains" and not rep["accepted"] and \
        "unexplained residual remains" in out


def case_report(work):
    """The report folder: every round and candidate, the patched netlist runs and holds
    the accepted change, plot data and a figure per channel; the summary line."""
    data, truth = synth(work, "vcm.xml", "leak", 2, "valve_leakage")
    rep, out = diagnose(work, "vcm.xml", data, "leak", 2)
    print(out)
    d = os.path.join(work, "leak.report")
    ok = rep["format"] == "hoplite-diagnosis" and rep["verdict"] == "missing effect"
    ok = ok and out.startswith("missing effect: valve leakage") and "gap" in out
    for r in rep["rounds"]:
        for c in r["candidates"]:
            ok = ok and all(k in c for k in ("screening", "accepted", "reason", "fitted"))
            if c["fitted"]:
                ok = ok and all(k in c for k in ("parameters", "bic", "identifiable",
                                                 "gap_per_channel"))
    ok = ok and set(rep["gap_before_per_channel"]) == set(LOGS["vcm.xml"].split(","))
    ok = ok and rep["gap_after"] < 0.3 * rep["gap_before"]
    patched = os.path.join(d, "patched.xml")
    with open(patched) as f:
        text = f.read()
    xp = rep["accepted"][0]["parameters"]["x_p"]
    ok = ok and ('name="x_pa" value="%.17g"' % xp) in text
    run(["check", patched])
    for v in LOGS["vcm.xml"].split(","):
        with open(os.path.join(d, "plot_%s.csv" % v)) as f:
            lines = f.read().splitlines()
        ok = ok and lines[0].startswith("time,measured,before,after") and len(lines) > 1000
        # the figure of the channel, drawn by the drawing library from the report's data
        with open(os.path.join(d, "plot_%s.png" % v), "rb") as f:
            ok = ok and f.read(8) == b"\x89PNG\r\n\x1a\n"
    return ok


def case_deterministic(work):
    """The same seed gives the same answer, whatever --jobs."""
    data, _ = synth(work, "vcm.xml", "det", 5, "coulomb_friction")
    out = []
    for jobs in ("1", "2"):
        o = os.path.join(work, "det%s" % jobs)
        run(["diagnose", os.path.join(MODELS, "vcm.xml"), data, "-o", o, "--quiet",
             "--seed", "7", "--jobs", jobs])
        with open(os.path.join(o, "diagnosis.json")) as f:
            rep = json.load(f)
        for k in ("wall_seconds", "summary"):
            rep.pop(k)
        rep["settings"].pop("jobs")
        out.append(json.dumps(rep, sort_keys=True))
    return out[0] == out[1]


def case_synth_rates_gaps_map(work):
    """Channels at different rates with a gap, written in other units and renamed through
    a map file: diagnose reads them and finds nothing (no effect hidden)."""
    data, _ = synth(work, "vcm.xml", "rates", 4, None,
                    ["--rate", "1000,400,250", "--gap", "pos.out:0.8:1.1", "--unit",
                     "pA.out=bar", "--unit", "pos.out=mm"])
    with open(data) as f:
        rows = f.read().splitlines()
    hdr, units = rows[0].split(","), rows[1].split(",")
    ok = hdr == ["time", "pA.out", "pB.out", "pos.out"] and units == ["s", "bar", "Pa", "mm"]
    blanks = sum(1 for r in rows[2:] if r.split(",")[3] == "")
    ok = ok and blanks > 0.5 * (len(rows) - 2)
    gapped = [r for r in rows[2:] if 0.85 < float(r.split(",")[0]) < 1.05]
    ok = ok and all(r.split(",")[3] == "" for r in gapped)
    # rename the columns and move the units into a map
    renamed = os.path.join(work, "renamed.csv")
    with open(renamed, "w") as f:
        f.write("t,P_A,P_B,X\n" + "\n".join(rows[2:]) + "\n")
    m = os.path.join(work, "map.csv")
    with open(m, "w") as f:
        f.write("column,variable,unit\nP_A,pA.out,bar\nP_B,pB.out,Pa\nX,pos.out,mm\n")
    rep, out = diagnose(work, "vcm.xml", renamed, "renamed", 4, ["--map", m])
    print(out)
    return ok and rep["verdict"] == "nothing significant"


def case_synth_model_logs(work):
    """Without --log, synth measures the model's own <log> list (a regression: the names
    were read from a model already destroyed)."""
    data = os.path.join(work, "logs.csv")
    run(["synth", os.path.join(MODELS, "vcm.xml"), "-o", data, "--seed", "4"])
    with open(data) as f:
        header = f.readline().strip().split(",")
    want = ["pA.out", "pB.out", "pos.out", "valve.xv"]
    if header[1:] != want:
        sys.stderr.write("synth columns %s, expected time + %s\n" % (header, want))
        return False
    return True


def case_bad_input(work):
    model = os.path.join(MODELS, "vcm.xml")
    good = ["time,pA.out,pos.out", "s,bar,mm"] + ["%g,%g,%g" % (i * 0.01, 1 + i, i)
                                                 for i in range(100)]
    cases = [
        ("unknown", ["time,pA.outt,pos.out"] + good[1:], "names no variable of the model"),
        ("time", good[:10] + ["0.05,1,1"] + good[10:], "time must increase strictly"),
        ("unit", [good[0], "s,mm,mm"] + good[2:], "another dimension"),
        ("few", good[:12], "at least 20 are needed"),
        ("notnum", good[:5] + ["0.031,abc,1"] + good[5:], "is not a number"),
    ]
    ok = True
    for name, lines, what in cases:
        path = os.path.join(work, name + ".csv")
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        out = os.path.join(work, name + ".report")
        p = run(["diagnose", model, path, "-o", out, "--quiet"], expect=3)
        print("%s: %s" % (name, p.stderr.strip()))
        ok = ok and what in p.stderr and path in p.stderr and not os.path.exists(out)
    p = run(["diagnose", model, os.path.join(work, "missing.csv"), "-o", out], expect=3)
    ok = ok and "cannot open" in p.stderr
    run(["diagnose", model], expect=2)
    run(["diagnose", model, path, "-o", out, "--jobs", "0"], expect=2)
    run(["diagnose", model, path, "-o", out, "--effect", "no_such_effect"], expect=3)
    run(["synth", model, "-o", os.path.join(work, "x.csv"), "--effect", "nope"], expect=3)
    run(["synth", model], expect=2)
    return ok


def case_matrix_long(work):
    """The larger matrix: every catalogue effect on the models it applies to, several
    seeds; the negative control on 20 seeds. Prints the figures."""
    plan = [("vcm.xml", e) for e in ("valve_leakage", "cylinder_leakage",
                                      "external_leakage_1", "external_leakage_2",
                                      "viscous_friction", "coulomb_friction",
                                      "position_friction", "spool_rate_limit",
                                      "bulk_modulus")]
    plan += [("apc.xml", e) for e in ("accumulator_kappa", "accumulator_precharge",
                                      "pump_efficiency", "bulk_modulus")]
    plan += [("cbv.xml", "cbv_flow_force")]
    seeds = range(11, 11 + int(os.environ.get("DIAG_LONG_SEEDS", "5")))
    total = named_n = par_n = shrink_n = 0
    first = int(os.environ.get("DIAG_LONG_FIRST", "0"))
    for model, e in plan[first:]:
        for s in seeds:
            named, par_ok, shrink_ok, _ = check_effect(work, model, e, s)
            total += 1
            named_n += named
            par_n += named and par_ok
            shrink_n += named and shrink_ok
    neg = 0
    nseeds = list(range(100, 100 + int(os.environ.get("DIAG_NEG_SEEDS", "20"))))
    for s in nseeds:
        data, _ = synth(work, "vcm.xml", "none_%d" % s, s)
        rep, out = diagnose(work, "vcm.xml", data, "none_%d" % s, s)
        neg += rep["verdict"] == "nothing significant"
        print("negative control seed %d: %s" % (s, out.strip().replace("\n", " | ")))
    print("MATRIX: %d cases, named right %d (%.0f %%), parameter within 20 %% %d, "
          "gap shrink >= 70 %% of true fit %d; negative control: nothing significant in "
          "%d of %d (false alarms %.0f %%)" % (total, named_n, 100.0 * named_n / total, par_n,
                                             shrink_n, neg, len(nseeds),
                                             100.0 * (len(nseeds) - neg) / len(nseeds)))
    return named_n >= 0.9 * total and neg >= 0.95 * len(nseeds)


CASES = {
    "matrix_leakage": case_matrix("vcm.xml", ["valve_leakage", "cylinder_leakage",
                                              "external_leakage_2"]),
    "matrix_friction": case_matrix("vcm.xml", ["viscous_friction", "coulomb_friction",
                                               "position_friction"]),
    "matrix_valve_bulk": case_matrix("vcm.xml", ["spool_rate_limit", "bulk_modulus"]),
    "matrix_accumulator_pump": case_matrix("apc.xml", ["accumulator_kappa",
                                                       "accumulator_precharge",
                                                       "pump_efficiency"]),
    "negative_control": case_negative("vcm.xml", [1, 2, 3]),
    "unexplained_residual": case_unexplained,
    "report": case_report,
    "deterministic": case_deterministic,
    "synth_rates_gaps_map": case_synth_rates_gaps_map,
    "bad_input": case_bad_input,
    "synth_model_logs": case_synth_model_logs,
    "matrix_long": case_matrix_long,
}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in CASES:
        sys.stderr.write("usage: test_diagnose.py CASE (%s)\n" % ", ".join(CASES))
        sys.exit(2)
    work = tempfile.mkdtemp(prefix="hl-diag-")
    try:
        ok = CASES[sys.argv[1]](work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    sys.exit(0 if ok else 1)
