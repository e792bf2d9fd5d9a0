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
import xml.etree.ElementTree as ET
import shutil
import subprocess
import sys
import tempfile

EXE = os.environ.get("HOPLITE_EXE", "hoplite")
MODELS = os.environ.get("DIAG_MODELS", os.path.join(os.path.dirname(__file__), "models"))
HOPSAN = os.environ.get("HOPSAN_VALIDATION",
                        os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared",
                                     "hopsan-validation"))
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
    # the change is relative to the model's overlap, 0.01 mm (a quantity: written as the sum)
    xp = rep["accepted"][0]["parameters"]["dx_p"]
    ok = ok and ('name="x_pa" value="%.17g"' % (1e-5 + xp)) in text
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


def judge(work, model, name, data, truth, seed=1, extra=()):
    """Diagnose data with a known truth {"effect", "component", "parameters"}: whether the
    effect is named (or among "X or Y"), its parameters within 20 % when identifiable, and
    the gap shrinks by at least 70 % of what the true structure's fit achieves."""
    rep, out = diagnose(work, model, data, name, seed, extra)
    r1 = rep["rounds"][0]
    names = [(a["effect"], a["component"]) for a in rep["accepted"]]
    names += [(c["effect"], c["component"]) for c in r1["candidates"] if c["ambiguous"]]
    cands = {(c["effect"], c["component"]): c for c in r1["candidates"]}
    key = (truth["effect"], truth["component"])
    named = key in names
    par_ok, shrink_ok, gap_true = True, False, None
    gap0, gap1 = rep["gap_before"], rep["gap_after"]
    if named:
        c = cands[key]
        if c.get("identifiable"):
            for pname, tv in truth["parameters"].items():
                if abs(c["parameters"][pname]["value"] - tv) > 0.2 * abs(tv):
                    par_ok = False
        gap_true = c.get("gap")
        if gap_true is not None:
            shrink_ok = (gap0 - gap1) >= 0.7 * (gap0 - gap_true) - 1e-12
    print("%-22s %s: truth %s -> %s | gap %.4f -> %.4f (true structure %s)" % (
        truth["effect"], name, truth["parameters"], out.strip().replace("\n", " | "), gap0,
        gap1, gap_true))
    ok = named and par_ok and shrink_ok
    if not ok:
        print("  FAILED: named %s, parameter within 20 %% %s, gap shrink %s" %
              (named, par_ok, shrink_ok))
    return ok


def variant(work, model, name, comps, conns):
    """A copy of a test model with components and connections added (an effect hidden by
    an extra component, not by the catalogue's code)."""
    tree = ET.parse(os.path.join(MODELS, model))
    root = tree.getroot()
    for typ, cname, params in comps:
        c = ET.SubElement(root, "component", {"type": typ, "name": cname})
        for k, v in params.items():
            ET.SubElement(c, "param", {"name": k, "value": v})
    for a, b in conns:
        ET.SubElement(root, "connect", {"from": a, "to": b})
    path = os.path.join(work, name + ".xml")
    tree.write(path)
    return path


def hidden_cases(work):
    """Every effect of the catalogue hidden in the netlist by other means than the code
    diagnose fits with: a changed parameter of the component itself (--set) or extra
    components. An effect whose catalogue entry writes the wrong thing (or nothing) is not
    named here. (model, truth, --set list or None, extra components, connections)."""
    x_leak = lambda port, n: ([("hydraulic.laminar_orifice", "seal" + n, {"Kc": "4e-12"}),
                               ("hydraulic.tank", "drain" + n, {})],
                              [("cyl." + port, "seal%s.P1" % n), ("seal%s.P2" % n,
                                                                   "drain%s.P1" % n)])
    pos_f = ([("mechanic.position_sensor", "xs", {}), ("signal.multiply", "xsq", {}),
              ("signal.gain", "xk", {"k": "1000"}), ("signal.constant", "xone", {"y": "1"}),
              ("signal.add", "xsum", {})],
             [("xs.P1", "mass.P2"), ("xs.out", "xsq.in1"), ("xs.out", "xsq.in2"),
              ("xsq.out", "xk.in"), ("xk.out", "xsum.in1"), ("xone.out", "xsum.in2"),
              ("xsum.out", "mass.f_scale")])
    return [
        ("vcm.xml", "valve_leakage", "valve", {"dx_p": -4e-5},
         ["valve.x_pa=-0.03 mm", "valve.x_pb=-0.03 mm"], None),
        ("vcm.xml", "valve_overlap", "valve", {"dx": -4e-5},
         ["valve.x_%s=-0.03 mm" % e for e in ("pa", "pb", "at", "bt")], None),
        ("vcm.xml", "cylinder_leakage", "cyl", {"c_leak": 4e-12}, ["cyl.c_leak=4e-12"], None),
        ("vcm.xml", "external_leakage_1", "cyl", {"Kc": 4e-12}, None, x_leak("P1", "1")),
        ("vcm.xml", "external_leakage_2", "cyl", {"Kc": 4e-12}, None, x_leak("P2", "2")),
        ("vcm.xml", "viscous_friction", "mass", {"b": 5000}, ["mass.b=5000"], None),
        ("vcm.xml", "coulomb_friction", "mass", {"f_k": 2000},
         ["mass.f_k=2000", "mass.f_s=2500"], None),
        ("vcm.xml", "position_friction", "mass", {"k": 1000}, None, pos_f),
        ("vcm.xml", "spool_rate_limit", "valve", {"r_rise": 2e-3, "r_fall": 4e-3},
         ["valve.spool_model=1", "valve.r_rise=2 mm/s", "valve.r_fall=4 mm/s"], None),
        ("vcm.xml", "bulk_modulus", "cyl", {"beta_e": 2e8}, ["cyl.Beta_e=2e8"], None),
        ("apc.xml", "accumulator_kappa", "acc", {"kappa": 1.55}, ["acc.kappa=1.55"], None),
        ("apc.xml", "accumulator_precharge", "acc", {"p0": 24e5}, ["acc.p0=24 bar"], None),
        ("apc.xml", "pump_efficiency", "pump", {"C_lp": 3e-11}, ["pump.C_lp=3e-11"], None),
        ("cbv.xml", "cbv_flow_force", "cbv", {"k_ff": 3e-2}, ["cbv.k_ff=3e-2"], None),
    ]


def case_hidden(effects):
    def f(work):
        bad = 0
        for model, effect, comp, pars, sets, extra in hidden_cases(work):
            if effect not in effects:
                continue
            name = "hidden_" + effect
            data = os.path.join(work, name + ".csv")
            args = ["synth", os.path.join(MODELS, model), "-o", data, "--log", LOGS[model],
                    "--seed", "3"]
            if extra:
                args[1] = variant(work, model, name, *extra)
            for kv in sets or []:
                args += ["--set", kv]
            run(args)
            truth = {"effect": effect, "component": comp, "parameters": pars}
            bad += not judge(work, model, name, data, truth, 3)
        return bad == 0
    return f


HIDDEN_ALL = [h[1] for h in hidden_cases(None)]


def case_hopsan_names_bad(work):
    """Columns named as Hopsan writes them (Comp#Port#Var, no units row) for an imported
    model: synth writes them, diagnose resolves them with the importer's resolver (the one
    `hoplite validate` uses); a name that resolves to nothing is refused naming the file and
    the column, and --names hopsan on a netlist is refused."""
    model = os.path.join(HOPSAN, "position-servo", "model.hmf")
    data = os.path.join(work, "servo.csv")
    cols = ["4_3_Servo_Valve#PA#Pressure", "4_3_Servo_Valve#PB#Pressure",
            "Position_Sensor#out#Value"]
    run(["synth", model, "-o", data, "--names", "hopsan", "--log", ",".join(cols),
         "--seed", "1"])
    with open(data) as f:
        rows = f.read().splitlines()
    ok = rows[0].split(",") == ["time"] + cols
    ok = ok and all(float(x) == float(x) for x in rows[1].split(","))  # no units row
    # hoplite names in, Hopsan's names out (the reverse of the resolver)
    data2 = os.path.join(work, "servo2.csv")
    run(["synth", model, "-o", data2, "--names", "hopsan", "--log",
         "_4_3_Servo_Valve.PA.p,Position_Sensor.out,Hydraulic_Volume_Multi_Port.P1[1].p"])
    with open(data2) as f:
        hdr = f.readline().strip().split(",")
    ok = ok and hdr == ["time", "4_3_Servo_Valve#PA#Pressure", "Position_Sensor#out#Value",
                        "Hydraulic_Volume_Multi_Port#P1#Pressure"]
    # a Hopsan name of no component: refused, naming file and column
    bad = os.path.join(work, "bad.csv")
    with open(bad, "w") as f:
        f.write("\n".join([rows[0].replace("Position_Sensor#", "No_Sensor#")] + rows[1:]))
    p = run(["diagnose", model, bad, "-o", os.path.join(work, "bad.report"), "--quiet"],
            expect=3)
    print(p.stderr.strip())
    ok = ok and bad in p.stderr and "No_Sensor#out#Value" in p.stderr and \
        "no component 'No_Sensor'" in p.stderr
    p = run(["synth", os.path.join(MODELS, "vcm.xml"), "-o", os.path.join(work, "x.csv"),
             "--names", "hopsan"], expect=2)
    ok = ok and "not a Hopsan model" in p.stderr
    return ok


def case_hopsan_names(work):
    """Hopsan-named data of Hopsan's Load Sensing System, made at the model's step as Hopsan
    would make it: read by diagnose without a map; with nothing hidden, nothing is named."""
    if not case_hopsan_names_bad(work):
        return False
    model = os.path.join(HOPSAN, "load-sensing-system", "model.hmf")
    pump = "Variable_Pump_With_Pressure_Control"
    data = os.path.join(work, "lss.csv")
    run(["synth", model, "-o", data, "--names", "hopsan", "--step-div", "1", "--seed", "1",
         "--log", "Position_Sensor#out#Value,Position_Sensor_2#out#Value,%s#P2#Pressure" % pump])
    rep, out = diagnose(work, model, data, "lss", 1)
    print(out)
    units = {c["column"]: (c["variable"], c["unit"]) for c in rep["channels"]}
    ok = units.get("%s#P2#Pressure" % pump) == ("%s.P2.p" % pump, "Pa")
    ok = ok and units.get("Position_Sensor#out#Value") == ("Position_Sensor.out", "m")
    return ok and rep["verdict"] == "nothing significant"


SERVO_COLS = ["4_3_Servo_Valve#PA#Pressure", "4_3_Servo_Valve#PB#Pressure",
              "Position_Sensor#out#Value"]


def servo_synth(work, name, seed, sets=()):
    model = os.path.join(HOPSAN, "position-servo", "model.hmf")
    data = os.path.join(work, name + ".csv")
    args = ["synth", model, "-o", data, "--names", "hopsan", "--log", ",".join(SERVO_COLS),
            "--seed", str(seed)]
    for kv in sets:
        args += ["--set", kv]
    run(args)
    return model, data


def case_servo_hunting(work):
    """Hopsan's Position Servo hunts in a 23 Hz limit cycle; data made with Hopsan's names
    and nothing hidden. Sample by sample the residual is phase (the samples alone leave a
    gap, or name an effect that only moves the phase); compared in the features that
    survive phase drift, nothing significant."""
    model, data = servo_synth(work, "servo_none", 1)
    rep, out = diagnose(work, model, data, "servo_none", 1)
    print(out)
    ok = rep["verdict"] == "nothing significant" and rep["comparison"] == "features"
    ok = ok and rep["phase_share"] > 0.5
    srep, sout = diagnose(work, model, data, "servo_none_samples", 1,
                          ["--compare", "samples"])
    print("sample by sample: " + sout)
    return ok and srep["verdict"] != "nothing significant"


def case_servo_friction(work):
    """An effect hidden in the hunting servo by a parameter of its own (viscous friction
    on the load, B = 1000 N*s/m; the model has none): named in the features."""
    model, data = servo_synth(work, "servo_b", 2, ["Mass.B=1000"])
    truth = {"effect": "viscous_friction", "component": "Mass", "parameters": {"b": 1000}}
    return judge(work, model, "servo_b", data, truth, 2)


def case_servo_overlap(work):
    """Issue 22's first miss, rebuilt: Hopsan's Position Servo with all four edges changed
    from +0.1 mm overlap to -0.02 mm underlap (its own parameters, --set), Hopsan's names.
    The change removes the model's overlap (dx = -0.12 mm) and the servo hunts: named as
    valve overlap (or valve leakage), dx within 20 %."""
    v = "_4_3_Servo_Valve"
    model, data = servo_synth(work, "servo_ov", 2,
                              ["%s.x_%s=-0.02 mm" % (v, e) for e in ("pa", "pb", "at", "bt")])
    rep, out = diagnose(work, model, data, "servo_ov", 2)
    print(out)
    names = [(a["effect"], a["component"]) for a in rep["accepted"]]
    ok = rep["verdict"] == "missing effect" and (("valve_overlap", v) in names or
                                                  ("valve_leakage", v) in names)
    for a in rep["accepted"]:
        if a["effect"] == "valve_overlap":
            ok = ok and abs(a["parameters"]["dx"] + 0.12e-3) <= 0.2 * 0.12e-3
    return ok


def lss_leak_data(work):
    """Issue 22's second miss, rebuilt: the Load Sensing System's pressure-controlled pump
    with its leakage coefficient x50 (C_lp 1e-12 -> 5e-11, its own parameter), Hopsan's
    names, data at the model's step."""
    model = os.path.join(HOPSAN, "load-sensing-system", "model.hmf")
    pump = "Variable_Pump_With_Pressure_Control"
    data = os.path.join(work, "lss_leak.csv")
    run(["synth", model, "-o", data, "--names", "hopsan", "--step-div", "1", "--seed", "2",
         "--set", "%s.C_lp=5e-11" % pump, "--log",
         "Position_Sensor#out#Value,Position_Sensor_2#out#Value,%s#P2#Pressure" % pump])
    truth = {"effect": "pump_efficiency", "component": pump, "parameters": {"C_lp": 5e-11}}
    return model, data, truth


def case_lss_pump_leakage(work):
    """The whole catalogue on the pump-leakage data: not named, so not registered
    (docs/effects.md, "Known miss": the residual is discontinuous in every parameter that
    moves the pump line's cavitation episodes, and the candidates that only flip episodes
    outrank the pump in screening)."""
    model, data, truth = lss_leak_data(work)
    return judge(work, model, "lss_leak", data, truth, 2)


def case_lss_pump_leakage_alone(work):
    """The pump-leakage data with the pump's own candidate only (--effect): the effect, its
    screening and its fit name it, C_lp within 20 % and the gap shrinking as the truth's.
    The residual is discontinuous in C_lp (basins about 1 % wide); with three screening
    probes the candidate saw no sensitivity at all and was not fitted."""
    model, data, truth = lss_leak_data(work)
    return judge(work, model, "lss_leak_alone", data, truth, 2,
                 ["--effect", "pump_efficiency@" + truth["component"]])


def case_matrix_long(work):
    """The larger matrix: every catalogue effect on the models it applies to, several
    seeds; the negative control on 20 seeds. Prints the figures."""
    plan = [("vcm.xml", e) for e in ("valve_leakage", "valve_overlap", "cylinder_leakage",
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
    "hopsan_names": case_hopsan_names,
    "hopsan_names_bad": case_hopsan_names_bad,
    "servo_hunting": case_servo_hunting,
    "servo_friction": case_servo_friction,
    "servo_overlap": case_servo_overlap,
    "lss_pump_leakage": case_lss_pump_leakage,
    "lss_pump_leakage_alone": case_lss_pump_leakage_alone,
    "hidden_valves": case_hidden(["valve_leakage", "valve_overlap", "spool_rate_limit"]),
    "hidden_cylinder": case_hidden(["cylinder_leakage", "external_leakage_1",
                                    "external_leakage_2", "bulk_modulus"]),
    "hidden_mass": case_hidden(["viscous_friction", "coulomb_friction", "position_friction"]),
    "hidden_supply": case_hidden(["accumulator_kappa", "accumulator_precharge",
                                  "pump_efficiency"]),
    "hidden_cbv": case_hidden(["cbv_flow_force"]),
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
