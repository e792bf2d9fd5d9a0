#!/usr/bin/python3
"""Benchmark (issue 18): a streamed run of 10^8 samples of a small model keeps peak RSS
under 100 MB. Not a test (tests/results/stream.py is the small version): it prints the
peak RSS (GNU time, %M), the wall time and the samples written.

  /usr/bin/python3 tests/bench/stream_memory.py [BUILD_DIR] [--samples N] [--out FILE]

The model is examples/step-response (3 logged variables) at its 0.1 ms step, run for N
steps with a sample at every step (N = 10^8 by default: 10^4 s), streamed as CSV to FILE
(default /dev/null, written in place: every number is still formatted and written; a
file of 10^8 rows takes about 7 GB).
"""
import os
import subprocess
import sys
import time


def main(args):
    build, n, out = "build", 10 ** 8, "/dev/null"
    i = 0
    while i < len(args):
        if args[i] == "--samples":
            n, i = int(float(args[i + 1])), i + 2
        elif args[i] == "--out":
            out, i = args[i + 1], i + 2
        else:
            build, i = args[i], i + 1
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    hoplite = os.path.abspath(os.path.join(build, "tools", "hoplite"))
    model = os.path.join(root, "examples", "step-response", "model.xml")
    step = 1e-4
    la = os.getloadavg()
    t0 = time.perf_counter()
    r = subprocess.run(["/usr/bin/time", "-f", "%M", hoplite, "run", model,
                        "--stop", repr((n - 1) * step), "--step", repr(step),
                        "--samples", str(n), "--stream", "--csv", out],
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit("stream_memory: hoplite failed:\n" + r.stderr)
    lines = r.stderr.strip().splitlines()
    rss = int(lines[-1]) / 1024.0
    info = [l for l in lines if "streamed" in l]
    print(f"load average {la[0]:.2f} {la[1]:.2f}; {n} samples streamed to {out}: "
          f"peak RSS {rss:.1f} MiB (target < 100 MB), wall {wall:.1f} s")
    for l in info:
        print("  " + l)


if __name__ == "__main__":
    main(sys.argv[1:])
