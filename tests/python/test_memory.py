"""10,000 runs in a loop without memory growth: the resident set (/proc/self/statm) after
a warm-up and after 10,000 more runs of the step response (each reading its arrays),
1,000 runs failing on a bad value (the error path) and 1,000 loads of new models differ
by less than 1 MiB, i.e. about 100 bytes per run.

In the sanitizer build the resident set says nothing (AddressSanitizer keeps freed memory
in quarantine) and the interpreter itself leaks at exit (about 200 KB in 200 allocations
with numpy imported), so the leak check there is differential: the same loop in a child
interpreter under LeakSanitizer with 100 and with 1,000 runs (and failures) must leak the
same allocations: whatever the binding or the library lost per run would grow tenfold.

Not in the loop: a new model compiled each time. Each job whose model evaluates a unit
reads UDUNITS-2's unit database (ut_read_xml), and that library keeps about 6 KB of its
prefix trees per read after ut_free_system (valgrind: "possibly lost" under ut_read_xml;
tests/lsan.supp names it): hoplite's memory does not grow, UDUNITS-2's does."""
import os
import re
import subprocess
import sys

import pytest

import hoplite
from conftest import ROOT, SANITIZED, STEP

RUNS = 10_000 if not SANITIZED else 1_000
PAGE = os.sysconf("SC_PAGE_SIZE")


def rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE


def loop(m, n):
    finals = set()
    for i in range(n):
        r = m.run(stop=0.1, samples=101)
        finals.add((r["gauge.out"][-1], r.time[-1], len(r.time)))
    return finals


def errors(n):
    bad = hoplite.load(STEP)
    bad.set("chamber.V", "3 bar")
    for _ in range(n):
        try:
            bad.run()
        except hoplite.ParameterError as e:
            assert e.component == "chamber"
        else:
            raise AssertionError("no error")
    path = os.path.join(ROOT, "tests", "cli", "models", "bad_unit.xml")
    for _ in range(n):
        assert hoplite.load(path).path == path


@pytest.mark.skipif(SANITIZED, reason="RSS under AddressSanitizer is its quarantine's")
def test_no_growth():
    m = hoplite.load(STEP)
    first = loop(m, 500)
    errors(100)
    before = rss()
    again = loop(m, RUNS)
    errors(RUNS // 10)
    after = rss()
    print(f"RSS {before / 2**20:.2f} MiB after the warm-up, {after / 2**20:.2f} MiB after "
          f"{RUNS} runs, {RUNS // 10} failures and {RUNS // 10} loads: "
          f"{(after - before) / RUNS:.1f} bytes/run")
    assert len(first) == 1 and again == first  # every run the same
    assert after - before < 2**20


CHILD = """
import sys
sys.path.insert(0, {here!r})
import hoplite, test_memory
m = hoplite.load(test_memory.STEP)
test_memory.loop(m, int(sys.argv[1]))
test_memory.errors(int(sys.argv[1]) // 10)
"""


def leaked(n):
    """Allocations LeakSanitizer reports at the exit of a child making n runs."""
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:exitcode=0",
               LSAN_OPTIONS="suppressions=" + os.path.join(ROOT, "tests", "lsan.supp"))
    p = subprocess.run([sys.executable, "-c", CHILD.format(here=os.path.dirname(__file__)),
                        str(n)], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-3000:]
    m = re.search(r"SUMMARY: AddressSanitizer: (\d+) byte\(s\) leaked in (\d+) allocation",
                  p.stderr)
    return (int(m.group(1)), int(m.group(2))) if m else (0, 0)


@pytest.mark.skipif(not SANITIZED, reason="needs the sanitizer build (LeakSanitizer)")
def test_no_leak_per_run():
    few, many = leaked(100), leaked(1000)
    print(f"LeakSanitizer at exit: {few[0]} bytes in {few[1]} allocations after 100 runs, "
          f"{many[0]} bytes in {many[1]} after 1000")
    assert many[1] == few[1] and many[0] < few[0] + 4096
