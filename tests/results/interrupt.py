#!/usr/bin/python3
"""SIGINT and SIGTERM in the middle of a long `hoplite run`: the run stops at once, what
was computed is written (JSON and CSV, one run id) and marked incomplete, one line on
stderr says where it stopped, the exit code is 128 + the signal (130, 143), and no
temporary file is left in the output folder.

usage: interrupt.py HOPLITE MODEL SIGNAL [tty]   (SIGNAL: INT or TERM)
With "tty", stderr is a terminal (a pseudo-terminal): the progress line is drawn, and must
be cleared before the message.
"""
import json
import os
import pty
import signal
import subprocess
import sys
import tempfile
import time


def main():
    exe, model, name = sys.argv[1], sys.argv[2], sys.argv[3]
    tty = sys.argv[4:] == ["tty"]
    sig = getattr(signal, "SIG" + name)
    with tempfile.TemporaryDirectory() as tmp:
        js, cs = os.path.join(tmp, "r.json"), os.path.join(tmp, "r.csv")
        # about 10^8 steps: minutes, far longer than the test waits
        args = [exe, "run", model, "--stop", "1e4", "--samples", "1001", "-o", js, "--csv", cs]
        if tty:
            master, slave = pty.openpty()
            p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=slave)
            os.close(slave)
        else:
            p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True)
        time.sleep(2.5 if tty else 1.5)  # the progress line shows after one second
        assert p.poll() is None, "the run ended before the signal"
        t0 = time.monotonic()
        p.send_signal(sig)
        if tty:
            raw = b""
            while True:
                try:
                    chunk = os.read(master, 65536)
                except OSError:
                    break
                if not chunk:
                    break
                raw += chunk
            p.wait(timeout=60)
            os.close(master)
            err = raw.decode()
            # the progress line was drawn, then cleared, then the message
            assert " % " in err and "steps/s" in err, repr(err)
            clear = "\r" + " " * 70 + "\r"
            assert clear in err, repr(err)
            err = err.rsplit(clear, 1)[1]
        else:
            out, err = p.communicate(timeout=60)
        took = time.monotonic() - t0
        assert p.returncode == 128 + sig, (p.returncode, err)
        # a slow build (sanitizers) may first be told how long the whole run would take
        lines = [l for l in err.splitlines()
                 if l.strip() and not l.startswith("this run will take about")]
        assert len(lines) == 1, err
        assert ("interrupted by SIG" + name + " at t = ") in lines[0], lines[0]
        assert "marked incomplete" in lines[0], lines[0]
        with open(js) as f:
            doc = json.load(f)
        sim = doc["simulation"]
        assert sim["complete"] is False
        assert 0 < sim["steps"] < 10 ** 8, sim
        n = sim["samples"]
        assert 1 <= n < 1001 and len(doc["time"]) == n
        with open(cs) as f:
            first = f.readline()
            rows = f.read().splitlines()
        assert first.endswith(" complete=false\n"), first
        assert ("run_id=" + sim["run_id"] + " ") in first, (first, sim["run_id"])
        assert len(rows) == 2 + n, (len(rows), n)
        left = sorted(os.listdir(tmp))
        assert left == ["r.csv", "r.json"], left
    print("SIG%s: exit %d after %.2f s, %d steps and %d samples written, marked incomplete"
          % (name, 128 + sig, took, sim["steps"], n))


if __name__ == "__main__":
    main()
