#!/usr/bin/python3
"""hoplite's own readers take what hoplite writes: `hoplite plot` draws a variable from
results as JSON, CSV, MAT-file 5 and MAT-file 7.3, and `hoplite diagnose` takes each of
them as measured data (the model's own results: "nothing significant").

usage: own_readers.py HOPLITE MODEL VARIABLE
"""
import os
import subprocess
import sys
import tempfile


def run(args, **kw):
    p = subprocess.run(args, capture_output=True, text=True, **kw)
    assert p.returncode == 0, (args, p.returncode, p.stderr)
    return p


def main():
    exe, model, var = os.path.abspath(sys.argv[1]), sys.argv[2], sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for name, extra in (("r.json", []), ("r.csv", []), ("r5.mat", []),
                            ("r73.mat", ["--mat-version", "7.3"])):
            path = os.path.join(tmp, name)
            run([exe, "run", model, "-o", path] + extra)
            files.append(path)
        for path in files:
            svg = path + ".svg"
            run([exe, "plot", path, "--panel", var, "-o", svg])
            assert os.path.getsize(svg) > 1000, path
        # the model's own results as measured data: nothing to diagnose, in every format
        for path in files:
            rep = path + ".dx"
            p = run([exe, "diagnose", model, path, "-o", rep])
            assert "nothing significant" in p.stdout + p.stderr, (path, p.stdout + p.stderr)
    print("plot and diagnose read JSON, CSV, MAT 5 and 7.3")


if __name__ == "__main__":
    main()
