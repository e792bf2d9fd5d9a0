#!/usr/bin/python3
"""hoplite's own readers take what hoplite writes: `hoplite plot` draws a variable from
results as JSON, CSV, MAT-file 5 and MAT-file 7.3, and `hoplite diagnose` takes hoplite's
CSV results (with its comment line) as measured data.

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
        rep = os.path.join(tmp, "dx")
        p = run([exe, "diagnose", model, files[1], "-o", rep])
        assert "nothing significant" in p.stdout + p.stderr, p.stdout + p.stderr
    print("plot read JSON, CSV, MAT 5 and 7.3; diagnose read the CSV results")


if __name__ == "__main__":
    main()
