#!/usr/bin/python3
"""The hoplite program with plug-ins: --plugin and <plugin>, good and bad (docs/plugins.md).

    test_cli_plugins.py CASE

Environment (tests/plugins/meson.build): HOPLITE_EXE, HOPLITE_PUMP_LOGIC (the example
plug-in built by the project), HOPLITE_PLUGIN_DIR (the bad test plug-ins, lib<name>.so),
HOPLITE_NOT_A_LIBRARY (a text file named like a plug-in), HOPLITE_SOURCE_ROOT.
Each case works in a fresh temporary folder, removed when it passes.
"""
import json
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from plugtest import ensure, run_in_tmp  # noqa: E402  (tests/plugins/plugtest.py)

EXE = os.environ["HOPLITE_EXE"]
PUMP = os.environ["HOPLITE_PUMP_LOGIC"]
PDIR = os.environ["HOPLITE_PLUGIN_DIR"]
SRC = os.environ["HOPLITE_SOURCE_ROOT"]
BAR = 1e5


def hoplite(*args, cwd=None):
    p = subprocess.run([EXE, *args], cwd=cwd, capture_output=True, text=True, timeout=60)
    ensure(p.returncode < 128 and p.returncode >= 0,
           f"hoplite {' '.join(args)} died of a signal ({p.returncode})")
    return p


def bad(name):
    return os.path.join(PDIR, f"lib{name}.so")


# Each bad plug-in and the words its refusal must contain (besides its path).
BAD_CASES = [
    (os.environ["HOPLITE_NOT_A_LIBRARY"], "not a shared library (no ELF header)"),
    ("/nonexistent/libnothing.so", "cannot read it: No such file or directory"),
    (bad("bad_no_entry"), "no entry point 'hoplite_plugin_entry'"),
    (bad("bad_wrong_abi"), "built for plug-in ABI"),
    (bad("bad_duplicate"), "type 'signal.gain' is already registered (from built-in)"),
    (bad("bad_table"), "type table lacks a required function (step)"),
    (bad("bad_undefined"), "undefined symbol: hl_no_such_kernel_function"),
    (EXE, "the dynamic loader refused it"),  # an executable, not a library
]

SIGNAL_MODEL = """<?xml version="1.0" encoding="UTF-8"?>
<model name="logic-replay" version="1">
  <simulation start="0" stop="{stop}" step="1e-3" samples="{samples}"/>
  {plugin_top}
  <component type="signal.sine" name="wave">
    <param name="f" value="0.5 Hz"/>
    <param name="y_A" value="{amp}"/>
  </component>
  <component type="signal.constant" name="offset">
    <param name="y" value="{offset}"/>
  </component>
  <component type="signal.add" name="p"/>
  <component type="forklift.pump_logic" name="logic"/>
  <connect from="wave.out" to="p.in1"/>
  <connect from="offset.out" to="p.in2"/>
  <connect from="p.out" to="logic.in"/>
  <log var="p.out"/>
  <log var="logic.out"/>
  {plugin_end}
</model>
"""


def signal_model(folder, plugin_path, where="top", stop=6.0, amp="100 bar", offset="180 bar"):
    line = f'<plugin path="{plugin_path}"/>' if plugin_path else ""
    text = SIGNAL_MODEL.format(stop=stop, samples=int(round(stop / 1e-3)) + 1, amp=amp,
                               offset=offset, plugin_top=line if where == "top" else "",
                               plugin_end=line if where == "end" else "")
    path = os.path.join(folder, "model.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


def case_bad_cli(tmp):
    """--plugin with each bad plug-in: run refuses it, exits 3, names the path and the
    reason, and writes no output file; check and components too (for the first two)."""
    model = signal_model(tmp, None)
    for k, (path, reason) in enumerate(BAD_CASES):
        commands = [["run", model, "-o", os.path.join(tmp, "out.json")]]
        if k < 2:
            commands += [["check", model], ["components"]]
        for args in commands:
            p = hoplite(*args, "--plugin", path)
            ensure(p.returncode == 3, f"{args[0]} --plugin {path}: exit {p.returncode}, "
                                      f"stderr {p.stderr!r}")
            ensure(f"plug-in '{path}'" in p.stderr, f"{path}: path not in {p.stderr!r}")
            ensure(reason in p.stderr, f"{path}: '{reason}' not in {p.stderr!r}")
            ensure(not os.path.exists(os.path.join(tmp, "out.json")), "an output was written")
        print(f"ok: {os.path.basename(path)}: {p.stderr.strip().splitlines()[-1]}")


def case_bad_netlist(tmp):
    """<plugin path> with each bad plug-in (copied next to the netlist): the message points
    at the <plugin> element's file:line and names the resolved path and the reason."""
    for path, reason in BAD_CASES:
        name = os.path.basename(path)
        local = os.path.join(tmp, name)
        if os.path.exists(path) and not os.path.exists(local):
            shutil.copy(path, local)
        model = signal_model(tmp, name if os.path.exists(path) else path)
        p = hoplite("check", model, "--allow-plugins")
        ensure(p.returncode == 3, f"<plugin {name}>: exit {p.returncode}: {p.stderr!r}")
        shown = local if os.path.exists(path) else path
        ensure(f"{model}:4: error: plug-in '{shown}'" in p.stderr,
               f"<plugin {name}>: no '{model}:4: ... {shown}' in {p.stderr!r}")
        ensure(reason.split(" (from ")[0] in p.stderr, f"'{reason}' not in {p.stderr!r}")
        print(f"ok: <plugin path=\"{name}\"> refused")


def case_components(tmp):
    """components lists and describes a plug-in's type, with the plug-in as its origin."""
    p = hoplite("--plugin", PUMP, "components")
    ensure(p.returncode == 0, p.stderr)
    ensure(any(l.startswith("forklift.pump_logic ") for l in p.stdout.splitlines()),
           "forklift.pump_logic not listed")
    p = hoplite("components", "forklift.pump_logic", f"--plugin={PUMP}")
    ensure(p.returncode == 0, p.stderr)
    ensure(f"origin: {PUMP}" in p.stdout, p.stdout)
    for word in ("p_low", "p_high", "13000000", "23000000", "in ", "out "):
        ensure(word in p.stdout, f"'{word}' not in the description")
    p = hoplite("components", "forklift.pump_logic", "--json", "--plugin", PUMP)
    ensure(p.returncode == 0, p.stderr)
    doc = json.loads(p.stdout)
    ensure(json.dumps(doc).count(PUMP) >= 1, "origin missing from --json")
    # Without the plug-in the type is unknown.
    p = hoplite("components", "forklift.pump_logic")
    ensure(p.returncode == 3 and "unknown component type" in p.stderr, p.stderr)
    print("ok: listed, described, origin", PUMP)


def case_netlist_order(tmp):
    """A <plugin> after the components that use its type still loads first."""
    shutil.copy(PUMP, os.path.join(tmp, "libpump_logic.so"))
    model = signal_model(tmp, "libpump_logic.so", where="end")
    p = hoplite("check", model, "--allow-plugins")
    ensure(p.returncode == 0, f"exit {p.returncode}: {p.stderr!r}")
    # Run it from another folder: the path is relative to the netlist, not to the cwd.
    other = os.path.join(tmp, "elsewhere")
    os.mkdir(other)
    p = hoplite("run", model, "-o", "r.json", "--allow-plugins", cwd=other)
    ensure(p.returncode == 0, p.stderr)
    ensure(os.path.exists(os.path.join(other, "r.json")), "no results")
    print("ok: <plugin> at the end of the file, run from another folder")


def case_subsystem(tmp):
    """A subsystem file names the plug-in relative to its own folder."""
    os.makedirs(os.path.join(tmp, "sub", "plugins"))
    shutil.copy(PUMP, os.path.join(tmp, "sub", "plugins", "libpump_logic.so"))
    with open(os.path.join(tmp, "sub", "ctl.xml"), "w") as f:
        f.write("""<?xml version="1.0" encoding="UTF-8"?>
<model name="ctl" version="1">
  <plugin path="plugins/libpump_logic.so"/>
  <port name="p"/>
  <port name="cmd"/>
  <component type="forklift.pump_logic" name="logic">
    <param name="p_low" value="100 bar"/>
  </component>
  <connect from="p" to="logic.in"/>
  <connect from="logic.out" to="cmd"/>
</model>
""")
    with open(os.path.join(tmp, "top.xml"), "w") as f:
        f.write("""<?xml version="1.0" encoding="UTF-8"?>
<model name="top" version="1">
  <simulation start="0" stop="1" step="1e-3" samples="11"/>
  <component type="signal.constant" name="src"><param name="y" value="150 bar"/></component>
  <subsystem name="ctl" file="sub/ctl.xml"/>
  <connect from="src.out" to="ctl.p"/>
  <log var="ctl.logic.out"/>
</model>
""")
    p = hoplite("run", os.path.join(tmp, "top.xml"), "-o", os.path.join(tmp, "r.json"),
                "--allow-plugins")
    ensure(p.returncode == 0, f"exit {p.returncode}: {p.stderr!r}")
    res = json.load(open(os.path.join(tmp, "r.json")))
    out = res["variables"]["ctl.logic.out"]["values"]
    # 150 bar is below p_high (230 bar): the initial rule switches the pump on, and it
    # stays on (the pressure never reaches p_high).
    ensure(all(v == 1 for v in out), f"ctl.logic.out = {out}")
    print("ok: subsystem file's <plugin>; out =", out[0])


def case_every_command(tmp):
    """--plugin is an option of every command: the ones that load a registry refuse a bad
    plug-in with its message; every command listed by --help accepts the option."""
    notlib = os.environ["HOPLITE_NOT_A_LIBRARY"]
    imp = os.path.join(SRC, "tests", "import", "models")
    model = signal_model(tmp, None)
    runs = {
        "run": [model], "check": [model], "components": [],
        "import": [os.path.join(imp, "tank_fill.hmf"), "-o", os.path.join(tmp, "i.xml")],
        "validate": [os.path.join(imp, "tank_fill.hvc")],
    }
    for cmd, args in runs.items():
        p = hoplite(cmd, *args, "--plugin", notlib)
        ensure(p.returncode == 3 and f"plug-in '{notlib}'" in p.stderr,
               f"{cmd}: exit {p.returncode}, {p.stderr!r}")
        # ... and before the command name too.
        p = hoplite("--plugin", notlib, cmd, *args)
        ensure(p.returncode == 3 and "not a shared library" in p.stderr,
               f"--plugin before {cmd}: exit {p.returncode}, {p.stderr!r}")
        print(f"ok: {cmd} loads --plugin")
    listed, in_commands = [], False
    for line in hoplite("--help").stdout.splitlines():
        if not line.startswith("  "):
            in_commands = line.startswith("Commands:")
            continue
        parts = line.split()
        if in_commands and parts[0].isalpha() and parts[0] != "help":
            listed.append(parts[0])
    ensure(set(runs) <= set(listed), f"commands listed: {listed}")
    for cmd in listed:
        p = hoplite(cmd, "--plugin", PUMP, "--help")
        ensure(p.returncode == 0, f"{cmd} --plugin P --help: exit {p.returncode} {p.stderr!r}")
        ensure("--plugin PATH" in p.stdout, f"{cmd} --help does not mention --plugin")
    print("ok: every listed command accepts --plugin:", " ".join(listed))


def case_trust(tmp):
    """A plug-in a netlist names runs native code: it loads only with --allow-plugins, from
    the --plugin-dir folder (or $HOPLITE_TRUSTED_PLUGINS), or when --plugin gives one of the
    same file name; refused, it is an error at its <plugin> element (exit 3) and nothing of
    it runs or is written (docs/robustness.md, "Trust")."""
    shutil.copy(PUMP, os.path.join(tmp, "libpump_logic.so"))
    model = signal_model(tmp, "libpump_logic.so")
    out = os.path.join(tmp, "r.json")
    env = {k: v for k, v in os.environ.items() if k != "HOPLITE_TRUSTED_PLUGINS"}
    for cmd in (["run", model, "-o", out], ["check", model]):
        p = subprocess.run([EXE, *cmd], capture_output=True, text=True, timeout=60, env=env)
        ensure(p.returncode == 3, f"{cmd[0]} without trust: exit {p.returncode} {p.stderr!r}")
        ensure(f"{model}:4: error: plug-in 'libpump_logic.so' named by the netlist is not "
               "loaded" in p.stderr and "--allow-plugins" in p.stderr, p.stderr)
        ensure(not os.path.exists(out), "an output was written")
    print("ok: refused:", p.stderr.strip().splitlines()[0])
    trusted = {
        "--allow-plugins": ["--allow-plugins"],
        "--plugin-dir": ["--plugin-dir", tmp],
        "--plugin (same file name)": ["--plugin", PUMP],
    }
    for what, extra in trusted.items():
        p = hoplite("run", model, "-o", out, *extra)
        ensure(p.returncode == 0 and os.path.exists(out), f"{what}: exit {p.returncode} "
                                                          f"{p.stderr!r}")
        os.unlink(out)
        print("ok: loads with", what)
    p = subprocess.run([EXE, "run", model, "-o", out], capture_output=True, text=True,
                       timeout=60, env={**env, "HOPLITE_TRUSTED_PLUGINS": tmp})
    ensure(p.returncode == 0, f"HOPLITE_TRUSTED_PLUGINS: exit {p.returncode} {p.stderr!r}")
    # a plug-in folder elsewhere does not cover this one
    other = os.path.join(tmp, "other")
    os.mkdir(other)
    p = hoplite("run", model, "-o", out + "2", "--plugin-dir", other)
    ensure(p.returncode == 3 and "not loaded" in p.stderr, f"other dir: {p.stderr!r}")
    # nor does a link inside the folder to a plug-in outside it
    os.symlink(PUMP, os.path.join(other, "libpump_logic.so"))
    linked = signal_model(other, "libpump_logic.so")
    p = hoplite("check", linked, "--plugin-dir", other)
    ensure(p.returncode == 3 and "not loaded" in p.stderr, f"link: {p.stderr!r}")
    print("ok: a folder elsewhere, a link out of the folder: refused")


def case_trust_check(tmp):
    """check tells which plug-ins a model loads: refused ones as errors at their elements
    (every one), allowed ones on standard output."""
    os.makedirs(os.path.join(tmp, "sub"))
    shutil.copy(PUMP, os.path.join(tmp, "libpump_logic.so"))
    crash = bad("bad_crash")
    shutil.copy(crash, os.path.join(tmp, "sub", "libbad_crash.so"))
    with open(os.path.join(tmp, "sub", "s.xml"), "w") as f:
        f.write('<model name="s" version="1">\n  <plugin path="libbad_crash.so"/>\n'
                '  <component type="signal.constant" name="k"/>\n</model>\n')
    model = signal_model(tmp, "libpump_logic.so").replace("model.xml", "model.xml")
    text = open(model).read().replace('<log var="p.out"/>',
                                      '<subsystem name="s" file="sub/s.xml"/>\n  '
                                      '<log var="p.out"/>')
    open(model, "w").write(text)
    p = hoplite("check", model)
    ensure(p.returncode == 3, f"exit {p.returncode}")
    ensure(p.stderr.count("named by the netlist is not loaded") == 2, p.stderr)
    ensure(f"{os.path.join(tmp, 'sub', 's.xml')}:2: error: plug-in 'libbad_crash.so'" in
           p.stderr, p.stderr)
    p = hoplite("check", model, "--allow-plugins")
    ensure(p.returncode == 0, p.stderr)
    ensure(f"{model}:4: loads plug-in '{os.path.join(tmp, 'libpump_logic.so')}'" in p.stdout
           and "loads plug-in '" + os.path.join(tmp, "sub", "libbad_crash.so") + "'"
           in p.stdout, p.stdout)
    p = hoplite("check", model, "--plugin", PUMP, "--allow-plugins")
    ensure(f"loads plug-in '{PUMP}' (--plugin)" in p.stdout, p.stdout)
    print("ok: check lists", len(p.stdout.splitlines()) - 1, "plug-ins")


CRASH_MODEL = """<model name="crash" version="1">
  <simulation start="0" stop="0.02" step="1e-3" samples="21"/>
  <component type="signal.constant" name="src"/>
  <subsystem name="box">
    <port name="u"/>
    <component type="{type}" name="bad"/>
    <connect from="u" to="bad.in"/>
  </subsystem>
  <connect from="src.out" to="box.u"/>
  <log var="src.out"/>
</model>
"""


def case_crash(tmp):
    """A plug-in that faults, aborts or calls exit() in init or step: run and check fail
    (exit 1) with one line naming the signal (or exit()), the plug-in, the component and
    the phase, and write no results (docs/robustness.md, "Plug-ins that crash")."""
    crash = bad("bad_crash")
    cases = [("test.segv_init", "SIGSEGV", "init", ("run", "check")),
             ("test.segv_step", "SIGSEGV", "step", ("run",)),
             ("test.abort_step", "SIGABRT", "step", ("run",)),
             ("test.exit_init", "exit() called", "init", ("run", "check"))]
    for typ, what, phase, cmds in cases:
        model = os.path.join(tmp, typ + ".xml")
        with open(model, "w") as f:
            f.write(CRASH_MODEL.format(type=typ))
        out = os.path.join(tmp, typ + ".json")
        for cmd in cmds:
            args = [cmd, model, "--plugin", crash] + (["-o", out] if cmd == "run" else [])
            p = hoplite(*args)
            ensure(p.returncode == 1, f"{typ} {cmd}: exit {p.returncode} {p.stderr!r}")
            line = f"plug-in '{crash}', component 'box.bad', in its {phase}"
            ensure(what in p.stderr and line in p.stderr, f"{typ} {cmd}: {p.stderr!r}")
            ensure(not os.path.exists(out), f"{typ}: results written")
        print(f"ok: {typ}: {p.stderr.strip().splitlines()[-1]}")


def case_usage(tmp):
    """Usage errors: a missing or empty PATH (exit 2); after '--' the option is the
    command's own argument."""
    model = signal_model(tmp, None)
    for args in (["run", model, "--plugin"], ["run", model, "--plugin="],
                 ["--plugin", "", "components"]):
        p = hoplite(*args)
        ensure(p.returncode == 2 and "--plugin needs a PATH" in p.stderr,
               f"{args}: exit {p.returncode}, {p.stderr!r}")
    p = hoplite("check", "--", "--plugin")
    ensure(p.returncode == 3 and "--plugin" in p.stderr, f"exit {p.returncode} {p.stderr!r}")
    print("ok: usage errors")


def replay(inputs, p_low, p_high):
    """The documented rule (examples/plugins/pump-logic/pump_logic.c), sample by sample."""
    charged = not inputs[0] < p_high
    out = [0 if charged else 1]
    for p in inputs[1:]:
        if charged:
            if p < p_low:
                charged = False
        elif p >= p_high:
            charged = True
        out.append(0 if charged else 1)
    return out


def case_logic_replay(tmp):
    """The plug-in's output equals the rule replayed on its logged input at every step
    (a sine of 80..280 bar and one of 115..355 bar that starts above p_high), the initial
    rule included; p_low >= p_high fails at init (HL_ERR_RANGE: exit 3) naming the component."""
    shutil.copy(PUMP, os.path.join(tmp, "libpump_logic.so"))
    for amp, offset, first in (("100 bar", "180 bar", 1), ("-120 bar", "235 bar", 0)):
        model = signal_model(tmp, "libpump_logic.so", amp=amp, offset=offset)
        r = os.path.join(tmp, "r.json")
        p = hoplite("run", model, "-o", r, "--allow-plugins")
        ensure(p.returncode == 0, p.stderr)
        res = json.load(open(r))
        u = res["variables"]["p.out"]["values"]
        y = res["variables"]["logic.out"]["values"]
        ensure(len(u) == 6001, f"{len(u)} samples")
        want = replay(u, 130 * BAR, 230 * BAR)
        diff = [i for i in range(len(y)) if y[i] != want[i]]
        ensure(not diff, f"logic.out differs from the rule at {len(diff)} steps, first "
                         f"t = {res['time'][diff[0]] if diff else 0}")
        ensure(y[0] == first, f"initial output {y[0]}, expected {first}")
        switches = sum(1 for i in range(1, len(y)) if y[i] != y[i - 1])
        ensure(switches >= 4, f"only {switches} switches")
        print(f"ok: sine {amp} around {offset}: {switches} switches, initial {y[0]}, "
              "all steps match the rule")
    model = signal_model(tmp, "libpump_logic.so")
    p = hoplite("run", model, "--set", "logic.p_low=240 bar", "--allow-plugins")
    ensure(p.returncode == 3 and "component 'logic'" in p.stderr and "p_low" in p.stderr,
           f"p_low > p_high: exit {p.returncode}, {p.stderr!r}")
    print("ok: p_low >= p_high refused:", p.stderr.strip().splitlines()[-1])


CASES = {name[5:]: fn for name, fn in globals().items() if name.startswith("case_")}


def main():
    if len(sys.argv) != 2 or sys.argv[1] not in CASES:
        print(f"usage: {sys.argv[0]} {'|'.join(CASES)}", file=sys.stderr)
        return 2
    return run_in_tmp(CASES[sys.argv[1]], "hoplite-plugins-")


if __name__ == "__main__":
    sys.exit(main())
