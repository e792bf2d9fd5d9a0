#!/usr/bin/python3
"""No output replaces one of the model's inputs: -o or --csv naming the netlist, its
subsystem file or its table (directly, by another path, or through a symbolic link) is
refused before the run (exit 2, a message naming the file and what it is), and every
input is left byte for byte as it was. Through the library (hl_results_write) the same
refusal holds (test_outputs.c).

usage: inputs.py HOPLITE MODELS_DIR
"""
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile


def digest(folder):
    return {n: hashlib.sha256(open(os.path.join(folder, n), "rb").read()).hexdigest()
            for n in sorted(os.listdir(folder)) if os.path.isfile(os.path.join(folder, n))}


def main():
    exe, models = os.path.abspath(sys.argv[1]), sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        for n in ("inputs.xml", "volume.xml", "supply.csv"):
            shutil.copy(os.path.join(models, n), tmp)
        os.symlink("supply.csv", os.path.join(tmp, "link.json"))
        before = digest(tmp)
        cases = [("-o", "volume.xml", "subsystem file"), ("--csv", "supply.csv", "table"),
                 ("-o", "link.json", "table"), ("-o", "./sub/../inputs.xml", "model"),
                 ("--csv", "inputs.xml", "model")]
        os.mkdir(os.path.join(tmp, "sub"))
        for opt, out, what in cases:
            p = subprocess.run([exe, "run", "inputs.xml", opt, out], cwd=tmp,
                               capture_output=True, text=True)
            assert p.returncode == 2, (opt, out, p.returncode, p.stderr)
            assert out in p.stderr and what in p.stderr, (out, p.stderr)
            assert digest(tmp) == before, (out, "an input changed")
        left = sorted(os.listdir(tmp))
        assert left == ["inputs.xml", "link.json", "sub", "supply.csv", "volume.xml"], left
        # an ordinary output next to them is fine
        p = subprocess.run([exe, "run", "inputs.xml", "-o", "r.json"], cwd=tmp,
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
    print("%d outputs naming an input refused, inputs unchanged" % len(cases))


if __name__ == "__main__":
    main()
