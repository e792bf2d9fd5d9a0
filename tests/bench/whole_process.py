#!/usr/bin/python3
"""Whole-process benchmark of the hoplite program (issue 17): what a user feels, start-up,
load, run and exit together. Not a test: it prints figures (median of several runs).

  /usr/bin/python3 tests/bench/whole_process.py [BUILD_DIR] [--runs N] [--shared DIR]

BUILD_DIR defaults to build (its tools/hoplite is run), N to 21, DIR to
../shared/hopsan-validation. Each case is started N times with posix_spawn; the wall time
is from spawn to wait4. The peak memory is measured in separate runs by GNU time (%M, the
child's ru_maxrss): a child spawned from Python would count Python's own pages mapped
before the exec. The CPU time (user + system, from wait4) is printed too: on a machine others
are using, the wall time includes waiting for a processor, the CPU time much less so. The same
is measured for /bin/true, whose time is what starting any program costs here (printed,
not subtracted). The cases and the issue's targets:

  --version                        <= 8 ms, <= 15 MB peak RSS
  run position-servo .hmf          300,000 steps (30 s at its 0.1 ms step), no output: <= 0.040 s
  run load-sensing-system .hmf     300 s at a 1 ms step, no output: <= 0.12 s

"No output": `hoplite run` without -o prints a short summary on standard output, which goes
to /dev/null here. Timings on a loaded machine are noisy: the load average is printed.
"""
import os
import statistics
import subprocess
import sys
import time


def measure(argv, runs):
    devnull = os.open(os.devnull, os.O_WRONLY)
    walls, cpus, rss = [], [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        pid = os.posix_spawn(argv[0], argv, os.environ,
                             file_actions=[(os.POSIX_SPAWN_DUP2, devnull, 1)])
        _, status, ru = os.wait4(pid, 0)
        walls.append(time.perf_counter() - t0)
        cpus.append(ru.ru_utime + ru.ru_stime)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"whole_process: {' '.join(argv)} exited {status}")
        # peak RSS through /usr/bin/time, whose own pages before the exec are few
        r = subprocess.run(["/usr/bin/time", "-f", "%M"] + argv, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True, check=True)
        rss.append(int(r.stderr.strip().splitlines()[-1]) / 1024.0)  # KiB -> MiB
    os.close(devnull)
    return statistics.median(walls), statistics.median(rss), min(walls), statistics.median(cpus)


def parse_args(args, prog):
    """[BUILD_DIR] [--runs N] [--shared DIR] of the benchmark scripts: (build, runs, shared)."""
    build, runs = "build", 21
    shared = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                          "shared", "hopsan-validation")
    i = 0
    while i < len(args):
        if args[i] == "--runs":
            runs = int(args[i + 1])
            i += 2
        elif args[i] == "--shared":
            shared = args[i + 1]
            i += 2
        elif args[i].startswith("-"):
            sys.exit(f"{prog}: unknown option {args[i]}")
        else:
            build = args[i]
            i += 1
    return build, runs, shared


def main(args):
    build, runs, shared = parse_args(args, "whole_process")
    hoplite = os.path.abspath(os.path.join(build, "tools", "hoplite"))
    servo = os.path.join(shared, "position-servo", "model.hmf")
    lss = os.path.join(shared, "load-sensing-system", "model.hmf")
    cases = [
        ("/bin/true (start-up floor)", ["/bin/true"], None, None),
        ("hoplite --version", [hoplite, "--version"], 0.008, 15.0),
        ("run position-servo 300k steps", [hoplite, "run", servo, "--stop", "30"], 0.040,
         None),
        ("run load-sensing 300 s, 1 ms",
         [hoplite, "run", lss, "--stop", "300", "--step", "1e-3"], 0.12, None),
    ]
    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f}, "
          f"{runs} runs each, median (best)")
    print(f"{'case':34} {'wall s':>16} {'cpu s':>7} {'peak MiB':>9}  target (wall)")
    for name, argv, t_max, m_max in cases:
        wall, mib, best, cpu = measure(argv, runs)
        target = []
        if t_max is not None:
            target.append(f"<= {t_max:g} s " + ("ok" if wall <= t_max else "MISSED"))
        if m_max is not None:
            target.append(f"<= {m_max:g} MB " + ("ok" if mib * 1.048576 <= m_max else "MISSED"))
        print(f"{name:34} {wall:9.4f} ({best:.4f}) {cpu:7.4f} {mib:9.1f}  {', '.join(target)}")


if __name__ == "__main__":
    main(sys.argv[1:])
