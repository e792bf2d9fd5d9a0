#!/usr/bin/python3
"""The library installed, and the pump-logic plug-in and the embedding example built the
way a user would (issues 5 and 17, "What it must show").

1. `meson install` the project's build into a temporary staging folder (DESTDIR);
2. check that the installed headers are the source's public headers (every library
   folder's include/hoplite/), that libhoplite.so.0 (its SONAME) and libhoplite-draw.so.0
   are installed, and that `pkg-config hoplite` (PKG_CONFIG_PATH + PKG_CONFIG_SYSROOT_DIR
   at the staged prefix) gives their include path, -lhoplite and the program's version;
3. copy examples/plugins/pump-logic/ to a user folder and build the plug-in there with its
   own Makefile, and again with its own meson.build: it links libhoplite (DT_NEEDED) and
   exports its entry point only;
4. run demo.xml with the INSTALLED hoplite, which loads the Makefile-built plug-in from
   the netlist's <plugin path="libpump_logic.so"/>, and check the switching criteria
   (examples/plugins/pump-logic/check.py): on within 1 bar of p_low on every falling
   crossing, off within 1 bar of p_high on every rising one, >= 3 full cycles, never on
   while falling between the thresholds;
5. the same with --set logic.p_low=150 bar --set logic.p_high=200 bar: the switching
   points move to the new thresholds;
6. the meson-built plug-in (--plugin, standing in for the netlist's) gives the same
   results;
7. copy examples/embed/ and build it with its Makefile against the installed library; run
   it on examples/step-response with the user's plug-in: it lists the plug-in's type (the
   plug-in loads in the embedding program too) and finds both time constants within 1 %;
8. the installed program draws (it finds the installed drawing library) and runs;
9. copy examples/plugins/rated-orifice/ (a Q component on the TLM laws of <hoplite/tlm.h>)
   and build it with its Makefile: the compiler reads hoplite/tlm.h from the staged
   install and from nowhere else; run its demo.xml with the installed hoplite and check it
   (examples/plugins/rated-orifice/check.py): its branch equals the built-in turbulent
   orifice's bit for bit, q = Ks*sqrt(dp) at every sample, the steady state.

Environment: HOPLITE_BUILD_ROOT, HOPLITE_SOURCE_ROOT (tests/plugins/meson.build).
"""
import filecmp
import glob
import importlib.util
import json
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
from plugtest import Fail, ensure, run_in_tmp  # noqa: E402  (tests/plugins/plugtest.py)

SRC = os.environ["HOPLITE_SOURCE_ROOT"]
BUILD = os.environ["HOPLITE_BUILD_ROOT"]
EXAMPLE = os.path.join(SRC, "examples", "plugins", "pump-logic")
ORIFICE = os.path.join(SRC, "examples", "plugins", "rated-orifice")
BAR = 1e5

sys.path.insert(0, EXAMPLE)
import check  # noqa: E402  (examples/plugins/pump-logic/check.py)

_spec = importlib.util.spec_from_file_location("orifice_check",
                                               os.path.join(ORIFICE, "check.py"))
orifice_check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(orifice_check)  # examples/plugins/rated-orifice/check.py


def sh(args, env=None, cwd=None):
    p = subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True, timeout=170)
    if p.returncode != 0:
        raise Fail(f"{' '.join(args)}: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def switch_pressures(res, rising):
    p = res["variables"]["acc.P1.p"]["values"]
    u = res["variables"]["logic.out"]["values"]
    a, b = (1, 0) if rising else (0, 1)
    return [p[i] for i in range(1, len(u)) if u[i - 1] == a and u[i] == b]


def run_demo(hoplite, user, extra, out):
    # the demo names its plug-in (<plugin>): a user allows it, as docs/plugins.md says
    p = sh([hoplite, "run", os.path.join(user, "demo.xml"), "-o", out, "--allow-plugins",
            *extra])
    with open(out) as f:
        return json.load(f), p.stderr


def public_headers():
    """The public headers of the source, by file name: core, components, netlist, tools/*."""
    found = {}
    for d in ["core", "components", "netlist"] + [os.path.join("tools", t)
                                                  for t in sorted(os.listdir(
                                                      os.path.join(SRC, "tools")))]:
        inc = os.path.join(SRC, d, "include", "hoplite")
        if os.path.isdir(inc):
            for f in os.listdir(inc):
                found[f] = os.path.join(inc, f)
    return found


def needed(so):
    dyn = sh(["readelf", "-d", so]).stdout
    return [line.split("[")[1].split("]")[0] for line in dyn.splitlines() if "(NEEDED)" in line]


def main_checks(tmp):
    stage = os.path.join(tmp, "stage")
    sh(["meson", "install", "-C", BUILD, "--no-rebuild", "--quiet", "--destdir", stage])
    libs = glob.glob(os.path.join(stage, "**", "libhoplite.so.0"), recursive=True)
    draws = glob.glob(os.path.join(stage, "**", "libhoplite-draw.so.0"), recursive=True)
    ensure(len(libs) == 1 and len(draws) == 1, f"installed libraries: {libs} {draws}")
    soname = sh(["readelf", "-d", libs[0]]).stdout
    ensure("Library soname: [libhoplite.so.0]" in soname, f"SONAME of {libs[0]}:\n{soname}")
    pcs = glob.glob(os.path.join(stage, "**", "pkgconfig", "hoplite.pc"), recursive=True)
    ensure(len(pcs) == 1, f"installed hoplite.pc: {pcs}")
    exes = glob.glob(os.path.join(stage, "**", "bin", "hoplite"), recursive=True)
    ensure(len(exes) == 1, f"installed hoplite: {exes}")
    hoplite = exes[0]
    env = dict(os.environ, PKG_CONFIG_PATH=os.path.dirname(pcs[0]),
               PKG_CONFIG_SYSROOT_DIR=stage)
    env.pop("PKG_CONFIG_LIBDIR", None)

    # 2. headers and pkg-config
    cflags = sh(["pkg-config", "--cflags", "hoplite"], env=env).stdout.split()
    incs = [f[2:] for f in cflags if f.startswith("-I")]
    ensure(len(incs) == 1 and incs[0].startswith(stage), f"pkg-config --cflags: {cflags}")
    src_headers = public_headers()
    want = sorted(src_headers)
    have = sorted(os.listdir(os.path.join(incs[0], "hoplite")))
    ensure(want == have, f"installed headers {have}, source {want}")
    for name, path in src_headers.items():
        ensure(filecmp.cmp(path, os.path.join(incs[0], "hoplite", name), shallow=False),
               f"installed {name} differs from {path}")
    version = sh(["pkg-config", "--modversion", "hoplite"], env=env).stdout.strip()
    shown = sh([hoplite, "--version"]).stdout.strip()
    ensure(shown == f"hoplite {version}", f"pkg-config {version}, program '{shown}'")
    lflags = sh(["pkg-config", "--libs", "hoplite"], env=env).stdout.split()
    ensure("-lhoplite" in lflags and any(f.startswith("-L" + stage) for f in lflags),
           f"pkg-config --libs hoplite: {lflags}")
    print(f"installed: {len(have)} headers, hoplite.pc {version}, Cflags {' '.join(cflags)}")

    # 3. the user's copy, built with make and with meson
    user = os.path.join(tmp, "user", "pump-logic")
    shutil.copytree(EXAMPLE, user, ignore=shutil.ignore_patterns("*.so", "build*",
                                                                 "__pycache__"))
    sh(["make"], env=env, cwd=user)
    so = os.path.join(user, "libpump_logic.so")
    ensure(os.path.exists(so), "make built no libpump_logic.so")
    sh(["meson", "setup", "build"], env=env, cwd=user)
    sh(["ninja", "-C", "build"], env=env, cwd=user)
    so_meson = os.path.join(user, "build", "libpump_logic.so")
    ensure(os.path.exists(so_meson), "meson built no libpump_logic.so")
    nm = sh(["nm", "-D", "--defined-only", so]).stdout.split()
    ensure("hoplite_plugin_entry" in nm, "the entry point is not exported")
    for built in (so, so_meson):
        ensure("libhoplite.so.0" in needed(built), f"{built} does not link libhoplite: "
                                                   f"{needed(built)}")
    ensure(not [s for s in nm if s.startswith("pump_logic")],
           "internal symbols are exported (build with -fvisibility=hidden)")
    print("built:", so, "and", so_meson)

    # 4. demo.xml with the installed program and the Makefile-built plug-in
    desc = sh([hoplite, "--plugin", so, "components", "forklift.pump_logic"]).stdout
    ensure(f"origin: {so}" in desc, desc)
    res, err = run_demo(hoplite, user, [], os.path.join(tmp, "default.json"))
    ensure("loaded before under the same file name" not in err, err)
    fails = check.check(res)
    ensure(not fails, "; ".join(fails))
    on_default = switch_pressures(res, rising=False)

    # 5. overridden thresholds move the switching points
    res2, _ = run_demo(hoplite, user, ["--set", "logic.p_low=150 bar",
                                       "--set", "logic.p_high=200 bar"],
                       os.path.join(tmp, "set.json"))
    par = {k: v.get("value") for k, v in res2["parameters"].items()}
    ensure(par["logic.p_low"] == 150 * BAR and par["logic.p_high"] == 200 * BAR,
           f"overrides not applied: {par['logic.p_low']}, {par['logic.p_high']}")
    fails = check.check(res2)
    ensure(not fails, "; ".join(fails))
    on_set, off_set = switch_pressures(res2, False), switch_pressures(res2, True)
    ensure(all(abs(p - 150 * BAR) <= BAR for p in on_set) and
           all(abs(p - 200 * BAR) <= BAR for p in off_set), "switching did not move")
    ensure(all(abs(p - 130 * BAR) <= BAR for p in on_default), "default switch-ons moved")
    print(f"--set: switch-on at {min(on_set) / BAR:.2f}..{max(on_set) / BAR:.2f} bar "
          f"(default {min(on_default) / BAR:.2f}..{max(on_default) / BAR:.2f} bar), "
          f"switch-off at {min(off_set) / BAR:.2f}..{max(off_set) / BAR:.2f} bar")

    # 6. the meson-built plug-in stands in for the netlist's and computes the same
    res3, err3 = run_demo(hoplite, user, ["--plugin", so_meson],
                          os.path.join(tmp, "meson.json"))
    ensure("loaded before under the same file name" in err3, err3)
    ensure(res3["variables"] == res["variables"], "the meson build computes other results")
    print("meson-built plug-in: identical results")

    # 7. the embedding example, built against the installed library, with the plug-in
    embed = os.path.join(tmp, "user", "embed")
    shutil.copytree(os.path.join(SRC, "examples", "embed"), embed,
                    ignore=shutil.ignore_patterns("embed", "build*"))
    embed_env = dict(env)
    sanitize = os.environ.get("HOPLITE_SANITIZE", "none")
    if sanitize not in ("", "none"):
        # the installed library is instrumented: its program must load the runtime first
        embed_env["CFLAGS"] = f"-O1 -g -fsanitize={sanitize}"
    sh(["make"], env=embed_env, cwd=embed)
    ensure(any(n.startswith("libhoplite.so.0") for n in needed(os.path.join(embed, "embed"))),
           "the embedding example does not link libhoplite")
    model = os.path.join(SRC, "examples", "step-response", "model.xml")
    out = sh([os.path.join(embed, "embed"), model, "--plugin", so]).stdout
    ensure(f"plug-in type forklift.pump_logic from {so}" in out, out)
    taus = [line for line in out.splitlines() if line.startswith("kc = ")]
    ensure(len(taus) == 2 and "0.10000 s analytic" in taus[0] and
           "0.05000 s analytic" in taus[1], out)
    print("embedding example:", *out.splitlines(), sep="\n  ")

    # 8. the installed program finds the installed drawing library
    png = os.path.join(tmp, "diagram.png")
    sh([hoplite, "render", model, "-o", png])
    with open(png, "rb") as f:
        ensure(f.read(8) == b"\x89PNG\r\n\x1a\n", "render wrote no PNG")
    print("installed render: drew", png)

    # 9. a Q component on <hoplite/tlm.h>, built against the installed header only
    ro = os.path.join(tmp, "user", "rated-orifice")
    shutil.copytree(ORIFICE, ro, ignore=shutil.ignore_patterns("*.so", "build*",
                                                               "__pycache__"))
    # -H: the compiler lists every header it reads, one per line ("." per nesting level)
    made = sh(["make", "CFLAGS=-O2 -g -H"], env=env, cwd=ro)
    tlm = [line.lstrip(". ") for line in made.stderr.splitlines()
           if line.startswith(".") and line.endswith(os.path.join("hoplite", "tlm.h"))]
    ensure(tlm and all(os.path.realpath(h).startswith(os.path.realpath(stage)) for h in tlm),
           f"hoplite/tlm.h read from {tlm}, not from the staged install {stage}")
    out = os.path.join(tmp, "orifice.json")
    sh([hoplite, "run", os.path.join(ro, "demo.xml"), "-o", out, "--allow-plugins"])
    with open(out) as f:
        fails = orifice_check.check(json.load(f))
    ensure(not fails, "; ".join(fails))
    print("rated-orifice plug-in: hoplite/tlm.h from", tlm[0])


def main():
    return run_in_tmp(main_checks, "hoplite-userbuild-")


if __name__ == "__main__":
    sys.exit(main())
