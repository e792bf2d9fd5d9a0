#!/usr/bin/python3
"""Opening a model reads only files the user chose (docs/robustness.md, "Trust").

    trust_cli.py HOPLITE CASE

Cases:
  data       a signal.table / signal.lookup naming a file outside the model's folder tree
             (by '../', by an absolute path, by a link inside the tree) is refused (exit 3,
             the path and --allow-paths in the message, no output); a file inside it is read;
             --allow-paths reads the outside one.
  subsystem  the same for a netlist's <subsystem file> and a Hopsan model's external_path.
  quote      a table or lookup pointed at a file of secrets (with --allow-paths) fails with
             the line and column and a description, never the file's content; lookups with
             every numlineskip do not quote it line by line either.
"""
import os
import shutil
import subprocess
import sys
import tempfile

EXE = sys.argv[1]
SECRET = "SECRET_TOKEN_4711"


class Fail(Exception):
    pass


def ensure(cond, what):
    if not cond:
        raise Fail(what)


def hoplite(*args, cwd=None):
    p = subprocess.run([EXE, *args], capture_output=True, text=True, timeout=60, cwd=cwd)
    ensure(0 <= p.returncode < 128, f"hoplite {args} died of a signal ({p.returncode})")
    return p


TABLE_MODEL = """<model name="t" version="1">
  <simulation start="0" stop="0.01" step="1e-3" samples="11"/>
  <component type="signal.table" name="trace">
    <param name="file" value="{file}"/>
    <param name="column" value="2"/>
  </component>
  <component type="signal.time" name="clock"/>
  <component type="signal.lookup" name="lk">
    <param name="filename" value="{lfile}"/>
    <param name="numlineskip" value="{skip}"/>
  </component>
  <connect from="clock.out" to="lk.in"/>
  <log var="trace.out"/>
</model>
"""


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)
    return path


def table_model(folder, file, lfile=None, skip=0):
    return write(os.path.join(folder, "model.xml"),
                 TABLE_MODEL.format(file=file, lfile=lfile or file, skip=skip))


def refused(p, shown, what):
    ensure(p.returncode == 3, f"{what}: exit {p.returncode}, {p.stderr!r}")
    ensure(f"'{shown}' is outside the model's folder tree" in p.stderr and
           "--allow-paths" in p.stderr, f"{what}: {p.stderr!r}")


def case_data(tmp):
    good = "time,y\n0,1\n1,2\n"
    write(os.path.join(tmp, "outside", "d.csv"), good)
    model_dir = os.path.join(tmp, "model")
    write(os.path.join(model_dir, "data", "d.csv"), good)
    out = os.path.join(tmp, "r.json")
    m = table_model(model_dir, "data/d.csv")
    p = hoplite("run", m, "-o", out)
    ensure(p.returncode == 0, f"inside: {p.stderr!r}")
    os.unlink(out)
    print("ok: a table inside the folder tree is read")
    os.symlink(os.path.join(tmp, "outside", "d.csv"), os.path.join(model_dir, "link.csv"))
    for file in ("../outside/d.csv", os.path.join(tmp, "outside", "d.csv"), "link.csv",
                 "data/../../outside/d.csv"):
        m = table_model(model_dir, file, lfile="data/d.csv")
        for cmd in (["run", m, "-o", out], ["check", m]):
            p = hoplite(*cmd)
            refused(p, file, f"{cmd[0]} table {file}")
            ensure(not os.path.exists(out), "an output was written")
        p = hoplite("run", m, "-o", out, "--allow-paths")
        ensure(p.returncode == 0, f"--allow-paths {file}: {p.stderr!r}")
        os.unlink(out)
        m = table_model(model_dir, "data/d.csv", lfile=file)
        refused(hoplite("check", m), file, f"lookup {file}")
        print(f"ok: {file}: refused, read with --allow-paths")
    # a model read from standard input ... is not a case: the folder tree of a model in
    # memory is the current directory's (hl_job_opts.model_text), tested by the library


SUB = """<model name="s" version="1">
  <component type="signal.constant" name="k"/>
</model>
"""
TOP = """<model name="top" version="1">
  <simulation start="0" stop="0.01" step="1e-3" samples="11"/>
  <subsystem name="s" file="{file}"/>
  <component type="signal.constant" name="c"/>
  <log var="c.out"/>
</model>
"""
HMF_TOP = """<hopsanmodelfile hmfversion="0.4">
<system typename="Subsystem" name="top"><objects>
<system name="a" external_path="{file}"/>
</objects></system></hopsanmodelfile>
"""
HMF_SUB = """<hopsanmodelfile hmfversion="0.4">
<system typename="Subsystem" name="s"><objects/></system></hopsanmodelfile>
"""


def case_subsystem(tmp):
    write(os.path.join(tmp, "lib", "s.xml"), SUB)
    write(os.path.join(tmp, "lib", "s.hmf"), HMF_SUB)
    model_dir = os.path.join(tmp, "model")
    write(os.path.join(model_dir, "sub", "s.xml"), SUB)
    m = write(os.path.join(model_dir, "top.xml"), TOP.format(file="sub/s.xml"))
    p = hoplite("check", m)
    ensure(p.returncode == 0, f"inside: {p.stderr!r}")
    for file in ("../lib/s.xml", os.path.join(tmp, "lib", "s.xml")):
        m = write(os.path.join(model_dir, "top.xml"), TOP.format(file=file))
        p = hoplite("check", m)
        refused(p, file, f"subsystem {file}")
        ensure(f"{m}:3: error: subsystem file" in p.stderr, p.stderr)
        p = hoplite("check", m, "--allow-paths")
        ensure(p.returncode == 0, f"--allow-paths: {p.stderr!r}")
        print(f"ok: <subsystem file=\"{file}\">: refused, read with --allow-paths")
    # one level down: a subsystem file inside the tree naming one outside it
    write(os.path.join(model_dir, "sub", "t.xml"),
          TOP.format(file="../../lib/s.xml").replace('name="top"', 'name="t"'))
    m = write(os.path.join(model_dir, "top.xml"), TOP.format(file="sub/t.xml"))
    refused(hoplite("check", m), "../../lib/s.xml", "nested subsystem")
    h = write(os.path.join(model_dir, "top.hmf"), HMF_TOP.format(file="../lib/s.hmf"))
    p = hoplite("check", h)
    refused(p, "../lib/s.hmf", "hmf external_path")
    p = hoplite("check", h, "--allow-paths")
    ensure("outside the model's folder tree" not in p.stderr, p.stderr)
    print("ok: nested subsystem file and .hmf external_path: refused")


def case_quote(tmp):
    secrets = write(os.path.join(tmp, "secrets"),
                    f"0,0\n1,{SECRET}=abc\nuser:{SECRET}x:19000:0\n{SECRET},{SECRET}y\n")
    model_dir = os.path.join(tmp, "model")
    for skip in range(4):
        m = table_model(model_dir, secrets, skip=skip)
        # both components read it (every component's init is tried)
        p = hoplite("check", m, "--allow-paths")
        ensure(p.returncode != 0, f"numlineskip {skip}: accepted the secrets")
        ensure("component 'trace'" in p.stderr and "component 'lk'" in p.stderr, p.stderr)
        ensure(SECRET not in p.stderr and "abc" not in p.stderr and "19000" not in p.stderr,
               f"numlineskip {skip} quotes the file: {p.stderr!r}")
    for line in p.stderr.strip().splitlines():
        print("ok: no message quotes the file:", line)


CASES = {n[5:]: f for n, f in dict(globals()).items() if n.startswith("case_")}


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in CASES:
        print(f"usage: {sys.argv[0]} HOPLITE {'|'.join(CASES)}", file=sys.stderr)
        return 2
    tmp = tempfile.mkdtemp(prefix="hoplite-trust-")
    try:
        CASES[sys.argv[2]](tmp)
    except Fail as e:
        print(f"FAIL: {e}\n(kept {tmp})", file=sys.stderr)
        return 1
    shutil.rmtree(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
