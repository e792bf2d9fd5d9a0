#!/usr/bin/python3
"""Issue 24, "the first hour with hoplite": one case per item, run as a user would.

    first_hour.py HOPLITE SOURCE_ROOT CASE

Each case runs the program on the crane tutorial circuit (examples/crane/model.xml) or on a
small model of tests/cli/models/ and checks the exit code, the messages and the results.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

EXE, ROOT, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
CRANE = os.path.join(ROOT, "examples", "crane", "model.xml")
MODELS = os.path.join(ROOT, "tests", "cli", "models")
TMP = tempfile.mkdtemp(prefix="first_hour_")


def run(*args, code=None):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120)
    if code is not None and p.returncode != code:
        sys.exit(f"{' '.join(args)}: exit {p.returncode}, expected {code}\n"
                 f"stdout:\n{p.stdout}\nstderr:\n{p.stderr}")
    return p


def has(text, *needles):
    for n in needles:
        if n not in text:
            sys.exit(f"missing {n!r} in:\n{text}")


def lacks(text, *needles):
    for n in needles:
        if n in text:
            sys.exit(f"unexpected {n!r} in:\n{text}")


def results(path):
    with open(path) as f:
        return json.load(f)


def final(doc, name):
    if name not in doc["variables"]:
        sys.exit(f"no variable {name} in the results")
    return doc["variables"][name]["values"][-1]


def case_step_check():
    # At the tutorial's step nothing is too large; at 0.1 s the check names each component,
    # the limit and the step to use, before anything runs.
    p = run("check", "--strict", CRANE, code=0)
    lacks(p.stderr, "warning")
    p = run("run", CRANE, "--step", "0.1", "-o", os.path.join(TMP, "r.json"), code=0)
    has(p.stderr, "component 'cyl': warning: the step 0.1 s is too large for this "
        "hydraulic.cylinder", "component 'relief': warning", "component 'valve': warning",
        "use --step 0.0008 or smaller", "the spool's time constant tao is 0.01 s")


def case_check_step():
    # check --step checks at the step run --step would take: the tutorial circuit is fine at
    # its own step, three components are warned at 0.1 s, one at 1 ms (the cylinder's load).
    p = run("check", "--strict", CRANE, code=0)
    p = run("check", "--step", "0.1", CRANE, code=0)
    has(p.stdout, "checked: no errors, 3 warnings")
    has(p.stderr, "the step 0.1 s is too large for this hydraulic.cylinder")
    p = run("check", "--strict", "--step", "1 ms", CRANE, code=1)
    has(p.stderr, "component 'cyl': warning: the step 0.001 s is too large",
        "use --step 0.0008 or smaller")
    lacks(p.stderr, "component 'valve'")
    run("check", "--step", "0", CRANE, code=2)


def case_watch():
    # The piston leaves its stroke at the too-large step: one warning, with the time.
    p = run("run", CRANE, "--step", "0.1", "-o", os.path.join(TMP, "r.json"), code=0)
    has(p.stderr, "component 'cyl': t=", "outside the stroke [-0.5, 0] m")
    if p.stderr.count("outside the stroke") != 1:
        sys.exit("the watch warned more than once:\n" + p.stderr)
    # A pressure far above the relief valve's setting: once per node, with the node's
    # variable, its value, the setting and the component that writes it.
    has(p.stderr, "component 'relief': t=0.4 s: warning: the pressure relief.P1.p = 1.197e+08 Pa "
        "(1197 bar) is more than 5 times the highest pressure setting in the model, "
        "relief.p_max = 2.01e+07 Pa (201 bar)")
    if p.stderr.count("the pressure relief.P1.p") != 1:
        sys.exit("the pressure watch warned more than once for one node:\n" + p.stderr)
    p = run("run", CRANE, "-o", os.path.join(TMP, "ok.json"), code=0)
    lacks(p.stderr, "outside the stroke", "times the highest pressure setting")


def case_strict():
    out = os.path.join(TMP, "strict.json")
    p = run("run", "--strict", CRANE, "--step", "0.01", "-o", out, code=1)
    has(p.stderr, "--strict: 2 warnings treated as errors; nothing was run")
    if os.path.exists(out):
        sys.exit("--strict wrote results although nothing was to run")
    p = run("check", "--strict", CRANE, code=0)


def case_tank_three():
    # A tank takes any number of connections: the circuit that used to be refused checks and
    # runs, each connection on its own node (tank.P1[1], tank.P1[2]).
    p = run("check", "--strict", os.path.join(MODELS, "tank_three.xml"), code=0)
    lacks(p.stderr, "Q (resistive)")
    out = os.path.join(TMP, "tank3.json")
    run("run", os.path.join(MODELS, "tank_three.xml"), "-o", out, code=0)
    v = results(out)["variables"]
    for n in ("tank.P1[1].p", "tank.P1[2].p", "tank.P1[1].q", "tank.P1[2].q"):
        if n not in v:
            sys.exit(f"no variable {n}: {sorted(v)}")
    # A Q port joined to the tank's node through another Q port is still refused, with the
    # node, both ports, where the first was connected and the fix.
    p = run("check", os.path.join(MODELS, "bad_tank_through.xml"), code=3)
    has(p.stderr, "bad_tank_through.xml:15:", "tank.P1 would join two Q (resistive) ports, "
        "pump.P1 (connected at", "bad_tank_through.xml:12) and relief.P2",
        "a hydraulic.tank's port takes any number of connections",
        "connect relief.P2 to tank.P1 itself")
    lacks(p.stderr, "put a C component", "multi_tank")


def case_tank_many():
    # Three laminar orifices in parallel from one pressure source to one tank: each passes
    # q = Kc*(p_s - p_t) = Kc*100 bar (Hopsan HydraulicLaminarOrifice, both ends Zc = 0); each
    # connection's node holds the source's or the tank's pressure; the sensor on the source's
    # port reads the source's pressure (it joins the port's first node).
    out = os.path.join(TMP, "many.json")
    run("run", "--strict", os.path.join(MODELS, "tank_many.xml"), "-o", out, code=0)
    d = results(out)
    dp = 101e5 - 1e5
    for k, kc in ((1, 1e-11), (2, 2e-11), (3, 3e-11)):
        q = final(d, f"or{k}.P2.q")
        if abs(q - kc * dp) > 1e-12 * abs(kc * dp) * 10:
            sys.exit(f"or{k}.P2.q = {q}, expected {kc * dp}")
        if final(d, f"tank.P1[{k}].q") != q or final(d, f"src.P1[{k}].q") != -q:
            sys.exit(f"connection {k}: the tank's or the source's node does not carry q")
        if final(d, f"tank.P1[{k}].p") != 1e5 or final(d, f"src.P1[{k}].p") != 101e5:
            sys.exit(f"connection {k}: wrong node pressure")
    if final(d, "ps.out") != 101e5:
        sys.exit(f"ps.out = {final(d, 'ps.out')}, expected 101e5")


def case_progress_pty():
    # On a terminal, a run of 1e6 samples shows the progress line while it steps, then says
    # that it writes the file (which takes seconds), clears both and says what it wrote.
    import pty
    import select
    out = os.path.join(TMP, "big.json")
    pid, fd = pty.fork()
    if pid == 0:
        # 1e7 steps: 3 s at the 3.3e6 steps/s of an idle machine, well over the progress
        # line's 0.5 s (at --stop 100 an idle machine finished before the line showed)
        os.execv(EXE, [EXE, "run", CRANE, "--samples", "1e6", "--stop", "1000", "-o", out])
    data = b""
    while True:
        r, _, _ = select.select([fd], [], [], 120)
        if not r:
            sys.exit("no output for 120 s")
        try:
            chunk = os.read(fd, 4096)
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    _, status = os.waitpid(pid, 0)
    text = data.decode()
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"exit {status}:\n{text!r}")
    prog = text.find(" %  t = ")
    notice = text.find("  writing " + out + " (1000000 samples of 6 variables) ...")
    wrote = text.find("wrote " + out)
    if not 0 <= prog < notice < wrote:
        sys.exit(f"expected the progress line, then the writing notice, then 'wrote':\n{text!r}")
    # the notice is cleared (overwritten with blanks) before the 'wrote' line
    if "\r" + " " * 20 not in text[notice:wrote]:
        sys.exit(f"the writing notice was not cleared:\n{text!r}")
    # not on a pipe
    p = run("run", CRANE, "--samples", "1e6", "--stop", "100", "-o", out, code=0)
    lacks(p.stderr, " %  t = ", "  writing ")


def case_gravity():
    # theta = 90 deg, nothing holding the body: x(t) = -g*t^2/2, plus the mass's start-up
    # offset of a force present at start, -a*dt*t/2 (docs/components/mechanic.mass.md,
    # "Numerical notes"): at t = 1 s, dt = 1e-4 s, x = -4.903325 - 0.000490 m.
    out = os.path.join(TMP, "fall.json")
    run("run", os.path.join(MODELS, "fall.xml"), "-o", out, code=0)
    x = final(results(out), "body.P2.x")
    g, dt, t = 9.80665, 1e-4, 1.0
    want = -g * t * t / 2 - g * dt * t / 2
    if abs(x - want) > 1e-8:
        sys.exit(f"free fall: x(1 s) = {x}, expected {want}")
    # the crane with its weight as theta = 90 deg and with a force source of m*g instead
    # (what one wrote before): the same load path
    with open(CRANE) as f:
        text = f.read()
    alt = text.replace('<param name="theta" value="90 deg"/>', "").replace(
        '<component type="mechanic.force_source" name="free_end"/>',
        '<component type="mechanic.force_source" name="free_end">'
        '<param name="F" value="500 kg * 9.80665 m/s^2"/></component>')
    if alt == text:
        sys.exit("could not make the force-source variant of the crane")
    alt_path = os.path.join(TMP, "crane_force.xml")
    with open(alt_path, "w") as f:
        f.write(alt)
    a, b = os.path.join(TMP, "theta.json"), os.path.join(TMP, "force.json")
    run("run", CRANE, "-o", a, code=0)
    run("run", alt_path, "-o", b, code=0)
    xa = results(a)["variables"]["load.P2.x"]["values"]
    xb = results(b)["variables"]["load.P2.x"]["values"]
    worst = max(abs(p - q) for p, q in zip(xa, xb))
    if worst > 1e-9:
        sys.exit(f"gravity by theta and by a force source differ by {worst} m")
    # theta = 0 (the default) is Hopsan's level mass: it does not move
    out = os.path.join(TMP, "level.json")
    run("run", os.path.join(MODELS, "fall.xml"), "--set", "body.theta=0", "-o", out, code=0)
    if final(results(out), "body.P2.x") != 0:
        sys.exit("a level mass moved")


def case_help_limits():
    # Each --help has one line about --limit; the table is under 'hoplite help limits'.
    for cmd in ("run", "check", "plot", "batch"):
        p = run(cmd, "--help", code=0)
        has(p.stdout, "'hoplite help limits'")
        lacks(p.stdout, "file-size", "measured-columns")
        if len(p.stdout.splitlines()) > 70:
            sys.exit(f"{cmd} --help is {len(p.stdout.splitlines())} lines")
    p = run("help", "limits", code=0)
    has(p.stdout, "file-size", "64 MiB", "measured-columns", "--max-memory SIZE")


def case_time_units():
    # --stop and --step take a unit of time as the netlist does; a wrong one is a usage error.
    out = os.path.join(TMP, "t.json")
    run("run", CRANE, "--stop", "5s", "--step", "0.1 ms", "-o", out, code=0)
    sim = results(out)["simulation"]
    if sim["stop"] != 5 or sim["step"] != 1e-4:
        sys.exit(f"--stop 5s --step '0.1 ms' gave {sim}")
    run("run", CRANE, "--stop", "0.5 min", "--step", "100 us", "-o", out, code=0)
    sim = results(out)["simulation"]
    if sim["stop"] != 30 or abs(sim["step"] - 1e-4) > 1e-18:
        sys.exit(f"--stop '0.5 min' gave {sim}")
    p = run("run", CRANE, "--stop", "5 bar", code=2)
    has(p.stderr, "--stop '5 bar': expected a time")
    p = run("run", CRANE, "--step", "-1 ms", code=2)
    has(p.stderr, "--step '-1 ms': expected a time step > 0")


def case_run_says_written():
    j, c = os.path.join(TMP, "w.json"), os.path.join(TMP, "w.csv")
    p = run("run", CRANE, "--stop", "0.1", "-o", j, "--csv", c, code=0)
    has(p.stderr, f"wrote {j} (JSON results: 6 variables, 1001 samples)",
        f"wrote {c} (CSV results: 6 variables, 1001 samples)")
    p = run("run", CRANE, "--stop", "0.1", "-o", "-", code=0)
    lacks(p.stderr, "wrote")


def completions(script, *words):
    """COMPREPLY of the generated completion for the command line `words` (the last one is
    the word being completed)."""
    line = " ".join("'" + w + "'" for w in words)
    p = subprocess.run(["bash", "-c", f'source "{script}"; COMP_WORDS=("{EXE}" {line}); '
                        f'COMP_CWORD={len(words)}; _hoplite; printf "%s\\n" "${{COMPREPLY[@]}}"'],
                       capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        sys.exit(f"bash completion failed: {p.stderr}")
    return set(p.stdout.split())


def help_options(cmd):
    """Every option name in `hoplite CMD --help` (the generated help of the same table)."""
    import re
    text = run(cmd, "--help", code=0).stdout
    return set(re.findall(r"^  (?:-\w, )?(--?[a-z][\w-]*)", text, re.M))


def case_completion():
    script = os.path.join(TMP, "hoplite.bash")
    with open(script, "w") as f:
        f.write(run("--bash-completion", code=0).stdout)
    got = completions(script, "ru")
    if got != {"run"}:
        sys.exit(f"'hoplite ru<TAB>' -> {got}")
    got = completions(script, "run", "x.xml", "--st")
    if got != {"--stop", "--step", "--strict", "--stream"}:
        sys.exit(f"'hoplite run x.xml --st<TAB>' -> {got}")
    got = completions(script, "--plugin", "p.so", "components", "hydraulic.volu")
    if got != {"hydraulic.volume", "hydraulic.volume_multiport"}:
        sys.exit(f"'hoplite components hydraulic.volu<TAB>' -> {got}")
    got = completions(script, "help", "li")
    if got != {"limits"}:
        sys.exit(f"'hoplite help li<TAB>' -> {got}")
    for cmd in ("run", "check", "plot", "batch", "render", "diagnose", "synth", "import"):
        want = help_options(cmd)
        got = completions(script, cmd, "-")
        if not want <= got:
            sys.exit(f"{cmd}: the completion lacks {sorted(want - got)} of its --help")


def case_man_page():
    page = os.path.join(TMP, "hoplite.1")
    with open(page, "w") as f:
        f.write(run("--man", code=0).stdout)
    p = subprocess.run(["man", "--warnings", "-l", page], capture_output=True, text=True,
                       env=dict(os.environ, MANWIDTH="100", MANPAGER="cat", PAGER="cat"),
                       timeout=60)
    if p.returncode != 0 or p.stderr.strip():
        sys.exit(f"man -l: exit {p.returncode}\n{p.stderr}")
    text = p.stdout.replace("\u2010\n", "").replace("\u2010", "-")
    for cmd in ("run", "check", "components", "plot", "batch", "render", "diagnose", "synth"):
        for o in help_options(cmd):
            if o not in text:
                sys.exit(f"the man page lacks {cmd} {o}")
    has(text, "OPTIONS OF EVERY COMMAND", "--max-memory", "file-size", "EXIT STATUS")


def case_installed():
    # meson install puts the completion and the man page where bash-completion and man look.
    build = os.environ.get("HOPLITE_BUILD_DIR")
    if not build:
        sys.exit("HOPLITE_BUILD_DIR not set")
    p = subprocess.run(["meson", "introspect", "--installed", build], capture_output=True,
                       text=True, timeout=60)
    inst = json.loads(p.stdout)
    dests = set(inst.values())
    for want in ("share/bash-completion/completions/hoplite", "share/man/man1/hoplite.1"):
        if not any(d.endswith(want) for d in dests):
            sys.exit(f"meson install does not install {want}: {sorted(dests)}")


def case_ports_inputs():
    p = run("check", os.path.join(MODELS, "bad_port_input.xml"), code=3)
    has(p.stderr, "bad_port_input.xml:10: component 'orifice': error: hydraulic.laminar_orifice "
        "has no port 'kc' (did you mean 'Kc'?); its ports are: P1, P2; its parameters that "
        "take a signal input: Kc")


def case_gauge_unit():
    p = run("check", os.path.join(MODELS, "bad_gauge.xml"), code=3)
    has(p.stderr, "bad_gauge.xml:7: 'p_sys': error: '(g)' is not a unit: pressures are "
        "absolute", "'200 bar + 1 bar' (1 bar: hydraulic.tank's default)")
    lacks(p.stderr, "m-1.kg2.s-2")


def case_unit_defined():
    p = run("check", os.path.join(MODELS, "bad_unit_defined.xml"), code=3)
    has(p.stderr, "bad_unit_defined.xml:11: component 'orifice': 'Kc': error: 'kc' has the unit "
        "Pa", "bad_unit_defined.xml:6: 'kc': info: defined here as '2 bar' (Pa), used at ")


def case_multiport_names():
    # A multi-port's variables are P1[k]; a name without the number suggests the first.
    p = run("run", CRANE, "--stop", "0.01", "--log", "cyl.P1.p", code=3)
    has(p.stderr, "did you mean 'cyl.P1[1].p'?")
    p = run("run", CRANE, "--stop", "0.01", "--log", "pline.P1.q", code=3)
    has(p.stderr, "did you mean 'pline.P1[1].q'?")
    with open(os.path.join(ROOT, "docs", "netlist.md")) as f:
        has(f.read(), "### Variable names", "`pline.P1[1].p`")


def case_crane_lift():
    # The tutorial's hand check: lifting 2 s at the pump flow D_p*n_p over the piston area,
    # 10 cm3/rev * 1500 rpm / (pi*(50 mm)^2/4) * 2 s = 0.2546 m; within 1 % (the pump line
    # gives back V*dp/beta = 7.8 cm3, 4 mm of stroke, as it drops from 200 to 45 bar).
    import math
    out = os.path.join(TMP, "crane.json")
    run("run", CRANE, "-o", out, code=0)
    doc = results(out)
    t, x = doc["time"], doc["variables"]["load.P2.x"]["values"]
    lift = x[min(range(len(t)), key=lambda i: abs(t[i] - 2.5))]
    want = 10e-6 * 1500 / 60 * 2.0 / (math.pi * 0.05 ** 2 / 4)
    if abs(lift - want) > 0.01 * want:
        sys.exit(f"crane lift at 2.5 s: {lift} m, expected {want} m within 1 %")
    p = doc["variables"]["pline.P1[1].p"]["values"]
    hold = p[min(range(len(t)), key=lambda i: abs(t[i] - 0.45))]
    if abs(hold - 201e5) > 5e5:  # blowing off over the relief valve set to 200 bar gauge
        sys.exit(f"pump line at 0.45 s: {hold} Pa, expected about 201 bar absolute")


def case_readme_tour_out():
    # Every file the README's tour writes goes into out/, not the repository's root.
    import re
    with open(os.path.join(ROOT, "README.md")) as f:
        text = f.read()
    tour = text[text.index("## Five-minute tour"):]
    tour = tour[:tour.index("\n## ", 5)]
    code = "\n".join(l for l in tour.splitlines() if l.startswith("    "))
    outs = re.findall(r"(?:-o|--csv)\s+(\S+)", code)
    if len(outs) < 8:
        sys.exit(f"the tour writes only {outs}?")
    bad = [o for o in outs if not o.startswith("out/")]
    if bad:
        sys.exit(f"the README tour writes outside out/: {bad}")


def case_readme_main():
    # The README's main command runs the forklift's steering with its plug-in (from the
    # plug-in search path) and plots it: the accumulator reloads between the pump logic's
    # thresholds, 130 and 230 bar (thesis 3.1; examples/forklift-steering/README.md).
    with open(os.path.join(ROOT, "README.md")) as f:
        text = f.read()
    tour = text[text.index("## Five-minute tour"):]
    lines = tour.replace("\\\n", " ").splitlines()
    cmds = [l.split("#")[0].split() for l in lines
            if "out/forklift" in l and l.strip().startswith("$B")]
    if len(cmds) != 2 or cmds[0][1] != "run" or cmds[1][1] != "plot":
        sys.exit(f"the README's main command is not a run and a plot of the forklift: {cmds}")
    for c in cmds:
        args = [a.replace("out/", TMP + "/") for a in c[1:]]
        p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=300, cwd=ROOT,
                           env={**os.environ, "HOPLITE_PLUGIN_PATH": os.path.join(
                               os.environ.get("HOPLITE_BUILD_DIR", ""), "examples", "plugins")})
        if p.returncode != 0:
            sys.exit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    acc = results(os.path.join(TMP, "forklift.json"))["variables"]["acc.P1.p"]["values"]
    late = acc[len(acc) // 4:]  # after the first charge
    if not (120e5 < min(late) < 140e5 and 220e5 < max(late) < 240e5):
        sys.exit(f"acc.P1.p from {min(late) / 1e5:.1f} to {max(late) / 1e5:.1f} bar, expected "
                 "reloads between about 130 and 230 bar")
    with open(os.path.join(TMP, "forklift.png"), "rb") as f:
        if f.read(8) != b"\x89PNG\r\n\x1a\n":
            sys.exit("the plot is not a PNG")


def case_tutorial():
    # docs/tutorial.md builds examples/crane: its netlist snippets are the example's, and its
    # figures exist.
    import re
    with open(os.path.join(ROOT, "docs", "tutorial.md")) as f:
        tut = f.read()
    with open(CRANE) as f:
        model = f.read()
    for line in re.findall(r"^<(?:connect|component|param)[^\n]*>$", tut, re.M):
        if line not in model:
            sys.exit(f"docs/tutorial.md shows a line the example does not have: {line}")
    for img in re.findall(r"\]\((images/[^)]+)\)", tut):
        if not os.path.isfile(os.path.join(ROOT, "docs", img)):
            sys.exit(f"docs/tutorial.md: missing figure {img}")
    run("check", "--strict", CRANE, code=0)


def case_display_units():
    # run's summary in display units; --gauge subtracts the default tank pressure, 1 bar.
    p = run("run", CRANE, "--unit", "p=bar", "--unit", "q=L/min", "--unit", "load.P2.x=mm",
            code=0)
    rows = {l.split()[0]: l.split() for l in p.stdout.splitlines() if l.startswith(("load", "pump", "pline"))}
    if rows["load.P2.x"][1] != "mm" or abs(float(rows["load.P2.x"][4]) - 255.5797) > 0.01:
        sys.exit(f"load.P2.x in mm: {rows['load.P2.x']}")
    if rows["pump.P2.q"][1] != "L/min" or abs(float(rows["pump.P2.q"][4]) - 14.85232) > 1e-3:
        sys.exit(f"pump.P2.q in L/min: {rows['pump.P2.q']}")
    if rows["pline.P1[1].p"][1] != "bar" or abs(float(rows["pline.P1[1].p"][3]) - 1.0) > 1e-9:
        sys.exit(f"pline.P1[1].p in bar: {rows['pline.P1[1].p']}")
    p = run("run", CRANE, "--unit", "p=bar", "--gauge", code=0)
    row = [l.split() for l in p.stdout.splitlines() if l.startswith("pline.P1[1].p")][0]
    if row[1:3] != ["bar", "(g)"] or abs(float(row[4])) > 1e-9:
        sys.exit(f"gauge: {row}")
    p = run("run", CRANE, "--unit", "p=mm", code=2)
    has(p.stderr, "--unit p=mm: cannot show pline.P1[1].p (Pa) in 'mm'")
    p = run("run", CRANE, "--unit", "zz=bar", code=2)
    has(p.stderr, "--unit zz=bar: no logged variable is named 'zz' or ends in '.zz'")


def crane_with(extra):
    """The crane circuit with `extra` lines after its first <log> (and that <log> given
    unit="mm"), written to TMP."""
    with open(CRANE) as f:
        text = f.read()
    log = '<log var="load.P2.x"/>'
    if log not in text:
        sys.exit(f"{CRANE}: no {log}")
    text = text.replace(log, '<log var="load.P2.x" unit="mm"/>\n  ' + "\n  ".join(extra), 1)
    path = os.path.join(TMP, "crane_display.xml")
    with open(path, "w") as f:
        f.write(text)
    return path, text[:text.index(log[:-2])].count("\n") + 1


def svg_texts(path):
    with open(path) as f:
        return re.findall(r"<text[^>]*>([^<]*)</text>", f.read())


def case_netlist_display_units():
    # <log unit="..."> and <display var unit>: run's summary, the JSON results and plot show
    # them; --unit overrides them; wrong rules are errors at their line.
    model, line = crane_with(['<display var="p" unit="bar"/>', '<display var="q" unit="L/min"/>'])
    p = run("run", model, code=0)
    rows = {l.split()[0]: l.split() for l in p.stdout.splitlines() if l.split()}
    if rows["load.P2.x"][1] != "mm" or abs(float(rows["load.P2.x"][4]) - 255.5797) > 0.01:
        sys.exit(f"load.P2.x in mm from the netlist: {rows['load.P2.x']}")
    if rows["pump.P2.q"][1] != "L/min" or abs(float(rows["pump.P2.q"][4]) - 14.85232) > 1e-3:
        sys.exit(f"pump.P2.q in L/min from the netlist: {rows['pump.P2.q']}")
    if rows["cyl.P1[1].p"][1] != "bar" or rows["valve.xv"][1] != "m":
        sys.exit(f"bar from <display var='p'>, SI without a rule: {rows}")
    # the command line wins: a last part over the netlist's full name, a full name over a part
    p = run("run", model, "--unit", "x=m", "--unit", "cyl.P1[1].p=MPa", code=0)
    rows = {l.split()[0]: l.split() for l in p.stdout.splitlines() if l.split()}
    if rows["load.P2.x"][1] != "m" or abs(float(rows["load.P2.x"][4]) - 0.2555797) > 1e-5:
        sys.exit(f"--unit x=m over the netlist's mm: {rows['load.P2.x']}")
    if rows["cyl.P1[1].p"][1] != "MPa" or rows["pline.P1[1].p"][1] != "bar":
        sys.exit(f"--unit cyl.P1[1].p=MPa: {rows}")
    # carried into the JSON results (values stay SI), and plot uses it
    out = os.path.join(TMP, "d.json")
    run("run", model, "-o", out, code=0)
    v = results(out)["variables"]
    if v["load.P2.x"].get("display_unit") != "mm" or v["load.P2.x"]["unit"] != "m" or \
            "display_unit" in v["valve.xv"] or max(v["load.P2.x"]["values"]) > 1:
        sys.exit(f"display units in the results: {v['load.P2.x']['unit']} "
                 f"{v['load.P2.x'].get('display_unit')} {v['valve.xv'].keys()}")
    fig = os.path.join(TMP, "d.svg")
    run("plot", out, "-o", fig, code=0)
    t = svg_texts(fig)
    if not any(x.endswith("[mm]") for x in t) or not any(x.endswith("[bar]") for x in t) or \
            not any(x.endswith("[L/min]") for x in t) or any(x.endswith("[Pa]") for x in t):
        sys.exit(f"default panels in the display units: {[x for x in t if '[' in x]}")
    run("plot", out, "--panel", "load.P2.x", "--panel", "pline.P1[1].p,valve.xv", "-o", fig, code=0)
    labels = [x for x in svg_texts(fig) if x.endswith("]") and x != "time [s]"]
    if labels != ["load.P2.x [mm]", "pline.P1[1].p, valve.xv [Pa]"]:
        sys.exit(f"a panel takes its first variable's display unit when all can show it: {labels}")
    run("plot", out, "--panel", "load.P2.x", "--unit", "m", "-o", fig, code=0)
    if "load.P2.x [m]" not in svg_texts(fig):
        sys.exit(f"plot --unit over the display unit: {svg_texts(fig)}")
    # wrong rules: each once, at its line, before anything runs
    model, line = crane_with(['<display var="p" unit="mm"/>', '<display var="zz" unit="bar"/>',
                              '<display var="q" unit="furlong-ish"/>'])
    p = run("check", model, code=3)
    name = os.path.basename(model)
    has(p.stderr, f"{name}:{line + 1}: 'p': error: display unit 'mm' of 'p' cannot show ",
        "whose unit is Pa (another dimension)",
        f"{name}:{line + 2}: 'zz': error: display unit of 'zz': no variable is named 'zz' or "
        "ends in '.zz'",
        f"{name}:{line + 3}: 'q': error: display unit of 'q': 'furlong-ish' is not a unit")
    if p.stderr.count("display unit 'mm'") != 1:
        sys.exit(f"one message per rule:\n{p.stderr}")


SIGNALS = """<model name="sig">
  <simulation stop="0.01" step="1e-3"/>
  <component type="signal.step" name="cmd"><param name="y_A" value="20 mm"/><param name="t_step" value="0"/></component>
  <component type="signal.gain" name="g"><param name="k" value="2"/></component>
  <component type="signal.gain" name="gk"><param name="k" value="2 s"/></component>
  <component type="signal.gain" name="g2"/>
  <component type="signal.constant" name="c"><param name="y" value="3 bar"/></component>
  <component type="signal.constant" name="plain"/>
  <component type="signal.step" name="mixed"><param name="y_0" value="1 mm"/><param name="y_A" value="1 bar"/></component>
  <component type="signal.sine" name="s"><param name="y_A" value="1 N"/></component>
  <component type="signal.add" name="sum"/>
  <connect from="cmd.out" to="g.in"/>
  <connect from="g.out" to="gk.in"/>
  <connect from="g.out" to="g2.in"/>
  <connect from="cmd.out" to="sum.in1"/>
  <connect from="g.out" to="sum.in2"/>
  %s
</model>
"""


def case_signal_units():
    # a source carries the unit of its parameters, a gain passes it on when k is
    # dimensionless; --unit and <display> then work on signals
    model = os.path.join(TMP, "sig.xml")
    with open(model, "w") as f:
        f.write(SIGNALS % '<display var="g2.out" unit="mm"/>')
    p = run("run", model, "--unit", "cmd.out=mm", "--unit", "c.out=bar", code=0)
    rows = {l.split()[0]: l.split() for l in p.stdout.splitlines() if l.split()}
    want = {"cmd.out": ("mm", 20), "g.out": ("m", 0.04), "g2.out": ("mm", 40),
            "gk.out": ("1", 0.08), "c.out": ("bar", 3), "plain.out": ("1", 1),
            "mixed.out": ("1", 0.001), "sum.out": ("1", 0.06)}
    for name, (unit, value) in want.items():
        r = rows.get(name)
        if not r or r[1] != unit or abs(float(r[2]) - value) > 1e-9 * max(1, value):
            sys.exit(f"{name}: expected {value} {unit}, got {r}")
    if rows["s.out"][1] != "N":
        sys.exit(f"sine of amplitude 1 N: {rows['s.out']}")
    out = os.path.join(TMP, "sig.json")
    run("run", model, "-o", out, code=0)
    v = results(out)["variables"]
    units = {k: v[k]["unit"] for k in ("cmd.out", "g.out", "gk.out", "plain.out", "c.out")}
    if units != {"cmd.out": "m", "g.out": "m", "gk.out": "", "plain.out": "", "c.out": "Pa"}:
        sys.exit(f"units in the results: {units}")
    fig = os.path.join(TMP, "sig.svg")
    run("plot", out, "--panel", "cmd.out,g.out", "--unit", "mm", "-o", fig, code=0)
    if "cmd.out, g.out [mm]" not in svg_texts(fig):
        sys.exit(f"plot --unit mm of signals: {svg_texts(fig)}")
    p = run("run", model, "--unit", "gk.out=mm", code=2)
    has(p.stderr, "cannot show gk.out (1) in 'mm'")


def case_plugin_search():
    # A netlist's <plugin> not where it names: found beside the netlist, in
    # HOPLITE_PLUGIN_PATH, in the installed folder or the build tree, in that order
    # (loaded, wherever found, only when allowed: --allow-plugins).
    import shutil
    build = os.environ["HOPLITE_BUILD_DIR"]
    so = os.path.join(build, "examples", "plugins", "libpump_logic.so")
    env = dict(os.environ)
    env.pop("HOPLITE_PLUGIN_PATH", None)
    # the forklift example names ../plugins/pump-logic/libpump_logic.so, which only the
    # plug-in's own Makefile builds; the build tree has it
    fk = os.path.join(ROOT, "examples", "forklift-steering", "model.xml")
    if not os.path.exists(os.path.join(ROOT, "examples", "plugins", "pump-logic",
                                       "libpump_logic.so")):
        p = subprocess.run([EXE, "check", "--allow-plugins", fk], capture_output=True, text=True, env=env,
                           timeout=120)
        if p.returncode != 0 or "the plug-in search path" not in p.stderr:
            sys.exit(f"forklift check: exit {p.returncode}\n{p.stderr}")
    # a copy of the demo netlist elsewhere, its plug-in in a folder of HOPLITE_PLUGIN_PATH
    d = os.path.join(TMP, "demo")
    os.makedirs(os.path.join(d, "plugins"))
    shutil.copy(os.path.join(ROOT, "examples", "plugins", "pump-logic", "demo.xml"), d)
    shutil.copy(so, os.path.join(d, "plugins"))
    env["HOPLITE_PLUGIN_PATH"] = "/nonexistent:" + os.path.join(d, "plugins")
    p = subprocess.run([EXE, "check", "--allow-plugins", os.path.join(d, "demo.xml")], capture_output=True,
                       text=True, env=env, timeout=120)
    if p.returncode != 0:
        sys.exit(f"check with HOPLITE_PLUGIN_PATH: exit {p.returncode}\n{p.stderr}")
    has(p.stderr, "using '" + os.path.join(d, "plugins", "libpump_logic.so") + "'")
    # beside the netlist wins over the search path
    shutil.copy(so, d)
    p = subprocess.run([EXE, "check", "--allow-plugins", os.path.join(d, "demo.xml")], capture_output=True,
                       text=True, env=env, timeout=120)
    if p.returncode != 0:
        sys.exit(f"check beside: exit {p.returncode}\n{p.stderr}")
    lacks(p.stderr, "search path")
    # nowhere: the message lists where it looked
    with open(os.path.join(d, "demo.xml")) as f:
        text = f.read().replace('path="libpump_logic.so"', 'path="libnowhere.so"')
    with open(os.path.join(d, "nowhere.xml"), "w") as f:
        f.write(text)
    env["HOPLITE_PLUGIN_PATH"] = os.path.join(d, "plugins")
    p = subprocess.run([EXE, "check", "--allow-plugins", os.path.join(d, "nowhere.xml")], capture_output=True,
                       text=True, env=env, timeout=120)
    if p.returncode == 0:
        sys.exit("a missing plug-in was not an error")
    has(p.stderr, "plug-in '" + os.path.join(d, "libnowhere.so") + "' not found there nor in: "
        + d + ", " + os.path.join(d, "plugins") + ", ")


def case_long_run():
    # A run that will take long says so within its first second, with an estimate.
    import time
    p = subprocess.Popen([EXE, "run", CRANE, "--stop", "1e6", "--samples", "11", "-o",
                          os.path.join(TMP, "long.json")], stderr=subprocess.PIPE, text=True)
    t0 = time.monotonic()
    line = p.stderr.readline()
    el = time.monotonic() - t0
    p.kill()
    p.wait()
    has(line, "this run will take about ", "(10000000000 steps at ", "Ctrl-C stops it")
    if el > 5.0:  # 0.2 s of calibration; the machine may be loaded
        sys.exit(f"the estimate came after {el:.1f} s")
    # a short run says nothing of the kind
    p = run("run", CRANE, "--stop", "1", code=0)
    lacks(p.stderr, "this run will take")


CASES = {name[5:]: f for name, f in globals().items() if name.startswith("case_")}
if CASE not in CASES:
    sys.exit(f"unknown case {CASE}; cases: {', '.join(CASES)}")
CASES[CASE]()
print(f"{CASE}: ok")
