#!/usr/bin/python3
"""Benchmark of writing results (issue 18): the Load Sensing System (226 logged variables x
2048 samples, 463k values) run by `hoplite run` with no output file, then with -o r.json,
--csv r.csv and -o r.mat (version 5 and 7.3). Not a test: it prints figures.

  /usr/bin/python3 tests/bench/results_io.py [BUILD_DIR] [--runs N] [--shared DIR]

For each case: the median wall time of N runs (default 21) and the CPU time (user +
system, wait4), the extra over the run without output (the issue's targets: JSON <= 40 ms,
CSV <= 30 ms, MAT <= 15 ms), and the peak RSS (GNU time, %M) and its extra over the run
without output: writing must not hold a second copy of the samples (3.7 MB here).
The load average is printed: on a machine others use, the CPU time is the steadier figure.
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import whole_process  # noqa: E402  (the same measurement as the whole-process benchmark)


def measure(argv, runs):
    """Median wall, CPU and peak RSS (MiB) of runs starts (whole_process.py's measure)."""
    wall, rss, _, cpu = whole_process.measure(argv, runs)
    return wall, cpu, rss


def main(args):
    build, runs, shared = whole_process.parse_args(args, "results_io")
    hoplite = os.path.abspath(os.path.join(build, "tools", "hoplite"))
    lss = os.path.join(shared, "load-sensing-system", "model.hmf")
    tmp = tempfile.mkdtemp(prefix="hoplite-bench-")
    base = [hoplite, "run", lss]
    cases = [("no output (summary)", [], None),
             ("-o r.json", ["-o", os.path.join(tmp, "r.json")], 0.040),
             ("--csv r.csv", ["--csv", os.path.join(tmp, "r.csv")], 0.030),
             ("-o r.mat (v5)", ["-o", os.path.join(tmp, "r.mat")], 0.015),
             ("-o r73.mat (7.3)", ["-o", os.path.join(tmp, "r73.mat"), "--mat-version", "7.3"],
              None)]
    la = os.getloadavg()
    print(f"load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}; {runs} runs each, medians")
    print(f"{'case':22} {'wall s':>8} {'extra ms':>9} {'cpu s':>7} {'extra ms':>9} "
          f"{'peak MiB':>9} {'extra MiB':>9} {'size MB':>8}  target (extra)")
    w0 = c0 = r0 = None
    for name, extra, target in cases:
        w, c, r = measure(base + extra, runs)
        if w0 is None:
            w0, c0, r0 = w, c, r
        size = os.path.getsize(extra[1]) / 1e6 if extra else 0.0
        tgt = f"<= {target * 1000:.0f} ms" if target else ""
        print(f"{name:22} {w:8.4f} {(w - w0) * 1000:9.1f} {c:7.4f} {(c - c0) * 1000:9.1f} "
              f"{r:9.1f} {r - r0:9.1f} {size:8.2f}  {tgt}")
    for f in os.listdir(tmp):
        os.unlink(os.path.join(tmp, f))
    os.rmdir(tmp)


if __name__ == "__main__":
    main(sys.argv[1:])
