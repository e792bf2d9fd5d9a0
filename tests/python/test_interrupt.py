"""Ctrl-C stops a run: SIGINT during a long run (the main thread) stops it within a chunk
of steps (about 10 ms, HL_JOB_CHUNK_SECONDS); run() raises hoplite.Interrupted, a
KeyboardInterrupt, whose .results hold the samples so far marked incomplete, or returns
them with interrupt="return". A run on another thread ignores signals (Python handles
them on the main thread only)."""
import os
import signal
import threading
import time

import pytest

import hoplite
from conftest import SHARED

LSS = os.path.join(SHARED, "load-sensing-system", "model.hmf")
LONG = 1e4  # s: about 10 s of computing (ends the test should the signal be missed)


def sigint_after(delay):
    t = threading.Timer(delay, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


def test_ctrl_c_raises_with_partial_results():
    m = hoplite.load(LSS)
    sigint_after(0.3)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt) as ei:
        m.run(stop=LONG)
    took = time.perf_counter() - t0
    assert isinstance(ei.value, hoplite.Interrupted)
    r = ei.value.results
    assert not r.complete and r.info["interrupted"]
    assert 0 < len(r.time) < r.info["samples"] and r.time[-1] < LONG
    assert r.info["steps_done"] < r.info["steps_total"]
    assert any("the run was stopped after" in msg.text for msg in r.messages)
    # stopped soon after the signal: well under a second of the run past it
    assert took < 0.3 + 1.0, took


def test_ctrl_c_returns_partial_results():
    m = hoplite.load(LSS)
    sigint_after(0.2)
    r = m.run(stop=LONG, interrupt="return")
    assert not r.complete and 0 < len(r.time) and len(r["LoadSensingPump.P1.p"]
                                                      if "LoadSensingPump.P1.p" in r
                                                      else r[r.names[0]]) == len(r.time)
    # the model is usable again afterwards
    assert m.run().complete


def test_not_interruptible():
    m = hoplite.load(LSS)
    t = sigint_after(0.05)
    with pytest.raises(KeyboardInterrupt) as ei:
        r = m.run(stop=60.0, interruptible=False)
        assert r.complete  # the run went to its end; the signal is handled after it
        time.sleep(1.0)    # Python raises it here, in the interpreter
    assert not isinstance(ei.value, hoplite.Interrupted)
    t.join()
