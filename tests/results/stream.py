#!/usr/bin/python3
"""Streamed runs (--stream, or by themselves past --max-memory): the samples go to the CSV
file or the MAT-file (7.3) as the run makes them, with peak memory flat, and the files
hold exactly what a run in memory writes (bit-identical rows); a streamed run interrupted
by SIGINT is written and marked incomplete.

usage: stream.py HOPLITE MODEL
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

SAMPLES = 200001  # 52 variables: 166 MB in memory (rows and columns), 83 MB as the CSV


def peak_kib(args, **kw):
    r = subprocess.run(["/usr/bin/time", "-f", "%M"] + args, capture_output=True, text=True,
                       **kw)
    assert r.returncode == 0, r.stderr
    return int(r.stderr.strip().splitlines()[-1]), r.stderr


def main():
    exe, model = os.path.abspath(sys.argv[1]), sys.argv[2]
    run = [exe, "run", model, "--stop", "20", "--samples", str(SAMPLES)]
    with tempfile.TemporaryDirectory() as tmp:
        mem_csv, st_csv = os.path.join(tmp, "mem.csv"), os.path.join(tmp, "st.csv")
        auto_csv, st_mat = os.path.join(tmp, "auto.csv"), os.path.join(tmp, "st.mat")
        rss_mem, _ = peak_kib(run + ["--csv", mem_csv])
        rss_st, err = peak_kib(run + ["--stream", "--csv", st_csv])
        assert "streamed to" in err and "%d samples" % SAMPLES in err, err
        rss_auto, err = peak_kib(run + ["--max-memory", "8MiB", "--csv", auto_csv])
        assert "would not fit in --max-memory" in err, err
        rss_mat, err = peak_kib(run + ["--stream", "-o", st_mat])
        with open(mem_csv) as f:
            mem = f.read().split("\n", 1)
        for path in (st_csv, auto_csv):
            with open(path) as f:
                first, rows = f.read().split("\n", 1)
            assert first.endswith(" complete=true "), first
            assert rows == mem[1], path + ": rows differ from the run in memory"
        # the MAT-file's columns are the CSV's numbers, bit for bit
        lines = mem[1].splitlines()
        names = lines[0].split(",")
        data = np.array([[float(x) for x in l.split(",")] for l in lines[2:]])
        with h5py.File(st_mat, "r") as f:
            assert bool(np.array(f["hoplite"]["complete"]).ravel()[0])
            t = np.array(f["time"]).ravel()
            assert t.tobytes() == data[:, 0].tobytes()
            refs = np.array(f["hoplite"]["signals"]["name"]).ravel()
            var = np.array(f["hoplite"]["signals"]["variable"]).ravel()
            for k in (0, len(refs) // 2, len(refs) - 1):
                n = "".join(chr(c) for c in np.array(f[refs[k]]).ravel())
                v = "".join(chr(c) for c in np.array(f[var[k]]).ravel())
                col = np.array(f[v]).ravel()
                assert col.tobytes() == data[:, names.index(n)].tobytes(), n
        # flat memory: far below the run in memory (not measured under AddressSanitizer,
        # whose shadow memory and quarantine are most of any process's size)
        if "ASAN_OPTIONS" not in os.environ:
            assert rss_st < rss_mem / 3 and rss_st < 40 * 1024, (rss_st, rss_mem)
            assert rss_auto < rss_mem / 3, (rss_auto, rss_mem)
            assert rss_mat < rss_mem / 2, (rss_mat, rss_mem)
        # interrupted while streaming
        p = subprocess.Popen([exe, "run", model, "--stop", "1e4", "--samples", "10000001",
                              "--stream", "--csv", st_csv], stderr=subprocess.PIPE, text=True)
        time.sleep(1.5)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
        assert p.returncode == 130, (p.returncode, err)
        with open(st_csv) as f:
            first = f.readline()
            nrows = sum(1 for _ in f) - 2
        assert first.endswith(" complete=false\n") and nrows > 0, (first, nrows)
        assert sorted(os.listdir(tmp)) == ["auto.csv", "mem.csv", "st.csv", "st.mat"]
    print("peak RSS: in memory %.1f MiB, streamed CSV %.1f MiB (by itself past --max-memory "
          "%.1f MiB), streamed MAT 7.3 %.1f MiB; rows identical; SIGINT kept %d rows"
          % (rss_mem / 1024, rss_st / 1024, rss_auto / 1024, rss_mat / 1024, nrows))


if __name__ == "__main__":
    main()
