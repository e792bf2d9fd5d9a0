"""The GIL is released while a model runs: two Python threads running two models at once
finish faster than one after the other on 2 cores (< 0.8 x the serial wall time, best of
up to five tries), each with the CPU time of its serial run (both did their work) and the
serial runs' results bit for bit; and the two runs overlap in time, which they could not
if the GIL were held.

The speed-up needs two cores for this process: with the kernel's autogroup scheduling a
machine busy with other sessions gives the process about one core whatever its threads
(the process's CPU time over the wall time of the two threads shows it). Then the test
says so and checks the overlap only: held GIL would fail that too."""
import os
import threading
import time

import pytest

import hoplite
from conftest import SANITIZED, SHARED

LSS = os.path.join(SHARED, "load-sensing-system", "model.hmf")
SERVO = os.path.join(SHARED, "position-servo", "model.hmf")
# about half a second each on this machine's cores (the files' own runs are 30 and 3 s)
STOPS = {LSS: 600.0, SERVO: 90.0}


def timed_run(m, stop):
    c0, w0 = time.thread_time(), time.perf_counter()
    r = m.run(stop=stop)
    w1 = time.perf_counter()
    # the library's own run: when it began and ended, on the perf_counter clock
    run_end = w1
    run_start = w1 - r.info["run_s"]
    return r, time.thread_time() - c0, w1 - w0, (run_start, run_end)


def attempt(models):
    serial = [timed_run(m, STOPS[m.path]) for m in models]
    ser_wall = sum(s[2] for s in serial)
    out = [None, None]

    def work(i):
        out[i] = timed_run(models[i], STOPS[models[i].path])
    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    c0, w0 = time.process_time(), time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    par_wall = time.perf_counter() - w0
    cores = (time.process_time() - c0) / par_wall
    for s, o in zip(serial, out):
        assert o[0].complete and o[0].hash == s[0].hash
    (a0, a1), (b0, b1) = out[0][3], out[1][3]
    overlap = (min(a1, b1) - max(a0, b0)) / min(a1 - a0, b1 - b0)
    return ser_wall, par_wall, [s[1] for s in serial], [o[1] for o in out], cores, overlap


def test_two_threads_faster_than_serial():
    models = [hoplite.load(LSS), hoplite.load(SERVO)]
    best = None
    for _ in range(5):  # the machine is shared: the best of up to five
        ser, par, cpu_ser, cpu_par, cores, overlap = attempt(models)
        print(f"serial {ser:.3f} s, two threads {par:.3f} s ({par / ser:.2f} x); CPU per "
              f"run serial {cpu_ser[0]:.3f} + {cpu_ser[1]:.3f} s, on threads "
              f"{cpu_par[0]:.3f} + {cpu_par[1]:.3f} s; {cores:.2f} cores used; runs "
              f"overlap {100 * overlap:.0f} %; load {os.getloadavg()[0]:.1f}")
        # the runs happened at the same time (a held GIL would serialise them)
        assert overlap > 0.5, "the two runs did not run at the same time"
        # each thread's own CPU time is its whole run's work. CPU time is not constant on a
        # shared machine (a run beside another process's cache traffic costs more: CI saw a
        # serial LSS run take 0.30 s of CPU and the same run on a thread 0.20 s), so an
        # attempt whose serial runs were slowed so is retried, not failed; the identical
        # hashes above already show that both runs did all their steps
        cpu_ok = all(p > 0.7 * s for p, s in zip(cpu_par, cpu_ser))
        if cpu_ok and (best is None or par / ser < best[0]):
            best = (par / ser, cores)
        if best is not None and (best[0] < 0.8 or SANITIZED):
            break
    assert best is not None, ("in none of five attempts did both threads use 0.7 x the CPU "
                              "time of their serial runs")
    if SANITIZED:
        return
    if best[0] >= 0.8 and best[1] < 1.3:
        pytest.skip(f"the machine gave this process {best[1]:.2f} cores: no speed-up to "
                    f"measure (best {best[0]:.2f} x); the runs overlapped")
    assert best[0] < 0.8, f"two threads took {best[0]:.2f} x the serial time"


def test_same_model_from_two_threads():
    """One Model used by two threads: the calls wait for each other, results unchanged."""
    m = hoplite.load(SERVO)
    ref = m.run().hash
    hashes = []

    def work():
        for _ in range(3):
            hashes.append(m.run().hash)
    ts = [threading.Thread(target=work) for _ in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert hashes == [ref] * 6
