#!/usr/bin/python3
"""MAT-files of version 5 are written by hoplite itself (results_mat5.c), without matio:

- `hoplite run -o r.mat` opens no libmatio and no libhdf5 (the dynamic loader's report of
  every file it opens, LD_DEBUG=files), while `--mat-version 7.3` opens libmatio, so the
  check can see it;
- the file is read by scipy.io.loadmat with every column bit-identical to the JSON results
  of the same run settings, and its header says version 5 and no date (the same run writes
  the same bytes but for the run id and the wall time);
- written to a FIFO it arrives front to back, with no seek: the bytes read from the pipe
  are a MAT-file scipy reads, with the same time column;
- a CSV file to a FIFO (`--csv FIFO`) arrives whole too: the output that could take the
  samples as the run goes is opened only when the run streams (before, the FIFO was opened
  and closed before the run, its reader saw an end of file, and the final write blocked).

usage: mat5.py HOPLITE MODEL
"""
import io
import json
import os
import struct
import subprocess
import sys
import tempfile
import threading

import scipy.io

EXE, MODEL = sys.argv[1], sys.argv[2]


def fail(what):
    print("FAIL:", what, file=sys.stderr)
    sys.exit(1)


def opened(args):
    env = dict(os.environ, LD_DEBUG="files")
    p = subprocess.run([EXE] + args, capture_output=True, text=True, env=env, timeout=120)
    if p.returncode != 0:
        fail(f"{args}: exit {p.returncode}: {p.stderr[-2000:]}")
    return {line.split("file=")[1].split()[0] for line in p.stderr.splitlines()
            if "file=" in line}


def bits(values):
    return struct.pack("<%dd" % len(values), *[float(v) for v in values])


def main():
    with tempfile.TemporaryDirectory(prefix="hoplite-mat5-") as tmp:
        m5, m73, js = (os.path.join(tmp, n) for n in ("r.mat", "r73.mat", "r.json"))
        files = opened(["run", MODEL, "-o", m5])
        if not any("libhoplite.so" in f for f in files):
            fail("LD_DEBUG reports no libhoplite.so: the check sees nothing")
        heavy = sorted(f for f in files if "libmatio" in f or "libhdf5" in f)
        if heavy:
            fail(f"a version 5 MAT-file loaded {heavy}")
        if not any("libmatio" in f for f in opened(["run", MODEL, "-o", m73,
                                                    "--mat-version", "7.3"])):
            fail("a version 7.3 MAT-file opened no libmatio: the check could not see it")
        print(f"ok: -o r.mat opens {len(files)} files, no libmatio or libhdf5; 7.3 opens matio")

        with open(m5, "rb") as f:
            head = f.read(128)
        text = head[:116].decode("ascii")
        if not text.startswith("MATLAB 5.0 MAT-file") or ":" in text.split("hoplite")[-1]:
            fail(f"header text {text!r}: not version 5, or a time in it")
        if head[124:128] != b"\x00\x01IM":
            fail(f"version and endian indicator {head[124:128]!r}")
        subprocess.run([EXE, "run", MODEL, "-o", js], check=True, capture_output=True)
        with open(js) as f:
            doc = json.load(f)
        mat = scipy.io.loadmat(m5, squeeze_me=True, struct_as_record=False)
        if bits(mat["time"]) != bits(doc["time"]):
            fail("time column differs from the JSON's")
        sig = mat["hoplite"].signals
        for var, name in zip(list(sig.variable), list(sig.name)):
            if bits(mat[var]) != bits(doc["variables"][name]["values"]):
                fail(f"column {var} ({name}) differs from the JSON's")
        print(f"ok: scipy reads {len(list(sig.name))} columns bit-identical to the JSON's")

        def through_fifo(name, args):
            fifo = os.path.join(tmp, name)
            os.mkfifo(fifo)
            got = {}

            def reader():
                with open(fifo, "rb") as f:
                    got["bytes"] = f.read()
            t = threading.Thread(target=reader, daemon=True)
            t.start()
            try:
                p = subprocess.run([EXE, "run", MODEL] + args + [fifo], capture_output=True,
                                   text=True, timeout=60)
            except subprocess.TimeoutExpired:
                fail(f"run {' '.join(args)} FIFO: still writing after 60 s")
            t.join(60)
            if p.returncode != 0 or "bytes" not in got:
                fail(f"{args} FIFO: exit {p.returncode}: {p.stderr}")
            return got["bytes"]

        b = through_fifo("pipe.mat", ["-o"])
        piped = scipy.io.loadmat(io.BytesIO(b), squeeze_me=True)
        if bits(piped["time"]) != bits(doc["time"]):
            fail("the MAT-file read from the FIFO has another time column")
        print(f"ok: {len(b)} bytes of MAT-file through a FIFO, read by scipy")
        rows = through_fifo("pipe.csv", ["--csv"]).decode().splitlines()
        data = [r for r in rows[3:] if not r.startswith("#")]
        if bits([float(r.split(",")[0]) for r in data]) != bits(doc["time"]):
            fail(f"the CSV read from the FIFO has {len(data)} rows, not the run's")
        print(f"ok: {len(data)} CSV rows through a FIFO")
    return 0


if __name__ == "__main__":
    sys.exit(main())
