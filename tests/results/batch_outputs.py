#!/usr/bin/python3
"""Batch outputs: --format csv|mat writes each run's results in that format (read back by
the same reader as JSON), and a batch removes only the temporary files its own workers
marked (.hoplite-batch/RUN.writing.PID), never another file that looks like one.

usage: batch_outputs.py HOPLITE PLAN
"""
import os
import subprocess
import sys
import tempfile

import scipy.io


def batch(exe, plan, out, *extra):
    p = subprocess.run([exe, "batch", plan, "-o", out, "--jobs", "2"] + list(extra),
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


def main():
    exe, plan = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out")
        batch(exe, plan, out, "--format", "mat")
        mats = sorted(f for f in os.listdir(out) if f.endswith(".mat"))
        assert mats, os.listdir(out)
        m = scipy.io.loadmat(os.path.join(out, mats[0]), squeeze_me=True,
                             struct_as_record=False)
        assert m["hoplite"].format == "hoplite-results" and m["time"].size > 1
        run = mats[0][:-4]
        # a killed worker's leftovers, marked; and files that only look like them
        state = os.path.join(out, ".hoplite-batch")
        open(os.path.join(state, run + ".writing.4242"), "w").close()
        stale = os.path.join(out, run + ".mat.tmp.4242")
        open(stale, "w").close()
        stale_rec = os.path.join(state, run + ".json.tmp.4242")
        open(stale_rec, "w").close()
        foreign = [os.path.join(out, run + ".mat.tmp.999"), os.path.join(out, "x.json.tmp.7"),
                   os.path.join(state, "notes.json.tmp.5")]
        for f in foreign:
            with open(f, "w") as fh:
                fh.write("not the batch's")
        p = batch(exe, plan, out, "--format", "mat")
        assert "done before" in p.stderr, p.stderr
        assert not os.path.exists(stale) and not os.path.exists(stale_rec)
        assert not os.path.exists(os.path.join(state, run + ".writing.4242"))
        for f in foreign:
            assert open(f).read() == "not the batch's", f
        left = [f for f in os.listdir(state) if ".writing." in f]
        assert left == [], left
    print("batch --format mat; the marked temporary files removed, %d others kept"
          % len(foreign))


if __name__ == "__main__":
    main()
