"""10,000 runs in a loop without memory growth: the resident set (/proc/self/statm) after
a warm-up and after 10,000 more runs of the step response (each reading its arrays),
1,000 runs failing on a bad value (the error path) and 1,000 loads of new models differ
by less than 1 MiB, i.e. about 100 bytes per run. The sanitizer build runs this under
LeakSanitizer as well.

Not in the loop: a new model compiled each time. Each job whose model evaluates a unit
reads UDUNITS-2's unit database (ut_read_xml), and that library keeps about 6 KB of its
prefix trees per read after ut_free_system (valgrind: "possibly lost" under ut_read_xml;
tests/lsan.supp names it): hoplite's memory does not grow, UDUNITS-2's does."""
import os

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
