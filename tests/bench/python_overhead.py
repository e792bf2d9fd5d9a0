#!/usr/bin/python3
"""Benchmark of the Python package (issue 19): not a test, it prints figures (medians).

  PYTHONPATH=build/tools/python:tools/python /usr/bin/python3 tests/bench/python_overhead.py \
      [BUILD_DIR] [--runs N]

1. Overhead per run() beyond the simulation: Model.run() on the step response (6,000
   steps, 3 logged variables) N times (default 2,000); per call, its wall time minus the
   wall time of the library's own calls inside it (hl_job_load_with, hl_model_init,
   hl_job_run, timed in C: Results.info load_s, init_s, run_s). What is left is the
   binding: arguments, the Run and Results objects, the GIL, the arrays. Target: <= 50 us.
   Then the same for reading every array (r[name] for each variable, r.time).
2. The signal check between chunks (interruptible=True, the default, takes the GIL every
   ~10 ms on the main thread): run_s of the Load Sensing System over 300 s (300,000
   steps), interruptible on and off, medians of 7 each, alternating.
3. Loading the Load Sensing System .hmf from Python no slower than from the CLI:
   hoplite.load(path) (job, registry, import), and load + check() (checked as `hoplite
   check` checks it),
   in-process, medians of N/100 (at least 11); against `hoplite check model.hmf` as a
   whole process (posix_spawn to wait4, which includes starting the program; /bin/true is
   printed for what starting any program costs).
The load average is printed: on a shared machine the wall times are noisy.
"""
import os
import statistics
import sys
import time

import hoplite

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
STEP = os.path.join(ROOT, "examples", "step-response", "model.xml")
LSS = os.path.normpath(os.path.join(ROOT, "..", "shared", "hopsan-validation",
                                    "load-sensing-system", "model.hmf"))


def med_us(xs):
    return 1e6 * statistics.median(xs)


def spawn(argv, runs):
    devnull = os.open(os.devnull, os.O_WRONLY)
    walls = []
    for _ in range(runs):
        t0 = time.perf_counter()
        pid = os.posix_spawn(argv[0], argv, os.environ,
                             file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1),
                                           (os.POSIX_SPAWN_DUP2, devnull, 2)])
        _, status, _ = os.wait4(pid, 0)
        walls.append(time.perf_counter() - t0)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"{argv}: failed")
    os.close(devnull)
    return walls


def main():
    args = sys.argv[1:]
    runs = 2000
    if "--runs" in args:
        i = args.index("--runs")
        runs = int(args[i + 1])
        del args[i:i + 2]
    build = args[0] if args else os.path.join(ROOT, "build")
    cli = os.path.join(build, "tools", "hoplite")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")

    # 1. overhead per run()
    m = hoplite.load(STEP)
    for _ in range(100):
        m.run()
    over, lib, over_read = [], [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        r = m.run()
        w = time.perf_counter() - t0
        i = r.info
        c = i["load_s"] + i["init_s"] + i["run_s"]
        over.append(w - c)
        lib.append(c)
    for _ in range(runs):
        t0 = time.perf_counter()
        r = m.run()
        arrays = [r[n] for n in r.names] + [r.time]
        w = time.perf_counter() - t0
        i = r.info
        over_read.append(w - i["load_s"] - i["init_s"] - i["run_s"])
    print(f"1. run() of the step response, {runs} calls: library {med_us(lib):.1f} us "
          f"(load + init + run), binding overhead {med_us(over):.1f} us median "
          f"(mean {1e6 * statistics.mean(over):.1f}, 90th pct "
          f"{1e6 * sorted(over)[int(0.9 * len(over))]:.1f}); with every array read "
          f"{med_us(over_read):.1f} us")
    assert len(arrays) == 4

    # 2. the signal check's cost
    m = hoplite.load(LSS)
    on, off = [], []
    for _ in range(7):
        on.append(m.run(stop=300.0, interruptible=True).info["run_s"])
        off.append(m.run(stop=300.0, interruptible=False).info["run_s"])
    d = statistics.median(on) / statistics.median(off) - 1
    print(f"2. Load Sensing System, 300,000 steps: run {1e3 * statistics.median(on):.1f} ms "
          f"checking signals, {1e3 * statistics.median(off):.1f} ms without "
          f"({100 * d:+.1f} %; per-run spread on {1e3 * min(on):.1f}..{1e3 * max(on):.1f}, "
          f"off {1e3 * min(off):.1f}..{1e3 * max(off):.1f} ms)")

    # 3. loading the Load Sensing System
    n = max(11, runs // 100)
    loads, checks = [], []
    for _ in range(n):
        t0 = time.perf_counter()
        mm = hoplite.load(LSS)
        t1 = time.perf_counter()
        mm.check()
        t2 = time.perf_counter()
        loads.append(t1 - t0)
        checks.append(t2 - t0)
    cli_w = spawn([cli, "check", LSS], n)
    true_w = spawn(["/bin/true"], n)
    print(f"3. Load Sensing System .hmf, medians of {n}: Python hoplite.load "
          f"{1e3 * statistics.median(loads):.2f} ms, load + check() "
          f"{1e3 * statistics.median(checks):.2f} ms; CLI `hoplite check` whole process "
          f"{1e3 * statistics.median(cli_w):.2f} ms (/bin/true "
          f"{1e3 * statistics.median(true_w):.2f} ms)")


if __name__ == "__main__":
    main()
