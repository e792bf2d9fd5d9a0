"""hoplite-mpi under mpirun --oversubscribe -n 3 (docs/mpi.md), against the local batch.

    test_mpi.py HOPLITE HOPLITE_MPI MODELS_DIR CASE
CASE identical: the same plan by hoplite batch and by hoplite-mpi; every run's results
  file hashes the same (its wall time aside) and the summaries agree run by run.
CASE resume_after_kill: the whole job (mpirun and every rank) is killed with SIGKILL
  midway; run again, it does only the rest, and ends as the local batch.
CASE rank_killed: one worker rank is killed with SIGKILL midway; the job ends with an
  error; run again, the lost runs are named and done, and it ends as the local batch.
CASE timeout (test_mpi.py ... timeout CRASH_PLUGIN): --timeout with runs that pass, one
  that hangs and one that faults (tests/plugins/bad/crash.c, test.by_input): the hung run
  is stopped and recorded as timed out, the faulting one as killed, the batch goes on on
  every rank; summaries and results as the local batch's with the same --timeout.
"""
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HOPLITE, MPI_EXE, MODELS, CASE = sys.argv[1:5]
PLUGIN = sys.argv[5] if len(sys.argv) > 5 else None
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
if "ASAN_OPTIONS" in ENV:
    # full stacks, so that tests/lsan.supp knows OpenMPI's own allocations by their library
    # (the fast unwinder loses them in OpenMPI's frames)
    ENV["ASAN_OPTIONS"] += ":fast_unwind_on_malloc=0"


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def mpirun(args, **kw):
    return ["mpirun", "--oversubscribe", "-n", "3", MPI_EXE] + args


def results_hash(path):
    d = json.load(open(path))
    d["simulation"].pop("wall_s", None)
    d.pop("run_id", None)
    d["simulation"].pop("run_id", None)
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def comparable(folder, no_message=()):
    d = json.load(open(os.path.join(folder, "summary.json")))
    for k in ("wall_s", "jobs", "output", "reused"):
        d.pop(k, None)
    for r in d["runs"]:
        r.pop("wall_s", None)
        r.pop("reused", None)
        if r["name"] in no_message:
            r.pop("message", None)
    return d


def same_as_local(local, mpi, no_message=()):
    a, b = comparable(local, no_message), comparable(mpi, no_message)
    if a != b:
        for ra, rb in zip(a["runs"], b["runs"]):
            if ra != rb:
                fail(f"run {ra['name']} differs: {ra} / {rb}")
        fail(f"summaries differ: {a} / {b}")
    n = 0
    for r in a["runs"]:
        if r["results"] is None:
            continue
        ha = results_hash(os.path.join(local, r["results"]))
        hb = results_hash(os.path.join(mpi, r["results"]))
        if ha != hb:
            fail(f"results of {r['name']} differ")
        n += 1
    print(f"{n} runs: summaries and results identical to the local batch")


def records(folder):
    try:
        return sum(1 for f in os.listdir(os.path.join(folder, ".hoplite-batch"))
                   if f.endswith(".json"))
    except FileNotFoundError:
        return 0


def rank_pids(mpirun_pid):
    """pid -> rank of the job's ranks (children of mpirun, by OMPI_COMM_WORLD_RANK)."""
    out = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            env = open(f"/proc/{d}/environ", "rb").read().split(b"\0")
            stat = open(f"/proc/{d}/stat").read()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        rank = [e for e in env if e.startswith(b"OMPI_COMM_WORLD_RANK=")]
        if ppid == mpirun_pid and rank:
            out[int(d)] = int(rank[0].split(b"=")[1])
    return out


# 24 runs of ~0.1 s (a 1e-7 s step): long enough to kill the job midway
PLAN = {
    "model": os.path.join(MODELS, "charge.xml"),
    "settings": {"step": 2e-7, "samples": 101},
    "sweeps": [{"name": "u", "random": {"kc": {"min": 1e-11, "max": 4e-11},
                                        "volume": {"min": 0.5, "max": 2, "unit": "L"}},
                "samples": 24, "seed": 9}],
    "metrics": [{"name": "t63", "var": "gauge.out", "stat": "time_to",
                 "threshold": "6358001.8 Pa"}, {"var": "gauge.out", "stat": "max"}],
}

# runs by the input of test.by_input: 0 passes, 1 hangs, 2 faults
BY_INPUT = """<model name="by_input" version="1">
  <simulation start="0" stop="0.02" step="1e-3" samples="21"/>
  <component type="signal.constant" name="src"/>
  <component type="test.by_input" name="bad"/>
  <connect from="src.out" to="bad.in"/>
  <log var="bad.out"/>
</model>
"""
FATES = {"a": 0, "b": 0, "hang": 1, "c": 0, "segv": 2, "d": 0, "e": 0}
TIMEOUT_PLAN = {"model": "by_input.xml",
                "variants": [{"name": k, "set": {"src.y": v}} for k, v in FATES.items()],
                "metrics": [{"var": "bad.out", "stat": "final"}]}

tmp = tempfile.mkdtemp(prefix="hoplite-mpi-")
os.chdir(tmp)
if CASE == "timeout":
    open("by_input.xml", "w").write(BY_INPUT)
    PLAN = TIMEOUT_PLAN
json.dump(PLAN, open("plan.json", "w"))
local = [HOPLITE, "batch", "plan.json", "-o", "local", "--jobs", "2"]
if CASE == "timeout":
    local = [HOPLITE, "--plugin", PLUGIN] + local[1:] + ["--timeout", "1"]
r = subprocess.run(local, capture_output=True, text=True)
if r.returncode != (1 if CASE == "timeout" else 0):
    fail(f"local batch: exit {r.returncode}: {r.stderr}")

if CASE == "timeout":
    t0 = time.time()
    r = subprocess.run(mpirun(["batch", "plan.json", "-o", "mpi", "--timeout", "1",
                               "--plugin", PLUGIN]), env=ENV, capture_output=True, text=True,
                       timeout=120)
    took = time.time() - t0
    print(r.stderr.strip())
    print(f"the job took {took:.1f} s")
    if r.returncode != 1 or "7 runs: 5 passed, 2 failed (0 done before), 3 ranks" not in r.stderr:
        fail(f"exit {r.returncode}: {r.stderr}")
    if "run 'hang' failed: timed out: stopped after 1 s (--timeout)" not in r.stderr:
        fail("the hung run was not reported as timed out")
    # signal 11, or 6 under AddressSanitizer (its handler aborts on the fault)
    if "run 'segv' failed: the worker process was killed by signal" not in r.stderr:
        fail("the faulting run was not reported as killed")
    for name in ("hang", "segv"):
        if os.path.exists(f"mpi/.hoplite-batch/{name}.json"):
            fail(f"run {name} was recorded: the next batch would not do it again")
    if records("mpi") != 5:
        fail(f"{records('mpi')} records, expected the 5 runs that passed")
    # hoplite's crash guard (tools/cli/guard.c) turns a plug-in's fault into exit code 1
    # ("exited with code 1 without recording the run"); hoplite-mpi has none, so the fault
    # is named: the one message that differs
    same_as_local("local", "mpi", no_message=("segv",))
elif CASE == "identical":
    r = subprocess.run(mpirun(["batch", "plan.json", "-o", "mpi"]), env=ENV,
                       capture_output=True, text=True)
    if r.returncode != 0 or "24 runs: 24 passed, 0 failed (0 done before), 3 ranks" not in r.stderr:
        fail(f"exit {r.returncode}: {r.stderr}")
    same_as_local("local", "mpi")
elif CASE in ("resume_after_kill", "rank_killed"):
    p = subprocess.Popen(mpirun(["batch", "plan.json", "-o", "mpi"]), env=ENV,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True)
    t0 = time.time()
    while records("mpi") < 4 and time.time() - t0 < 120:
        time.sleep(0.01)
    ranks = rank_pids(p.pid)
    if len(ranks) != 3:
        fail(f"expected 3 ranks under mpirun, found {ranks}")
    if CASE == "resume_after_kill":
        # mpirun and every rank at once (OpenMPI puts the ranks in groups of their own)
        for pid in [p.pid] + list(ranks):
            os.kill(pid, signal.SIGKILL)
    else:
        os.kill([pid for pid, rk in ranks.items() if rk == 1][0], signal.SIGKILL)
    out = p.communicate()[0]
    done = records("mpi")
    print(f"killed with {done} of 24 runs recorded; mpirun exited {p.returncode}")
    if p.returncode == 0 or done >= 24:
        fail(f"the job was not stopped midway: {out}")
    time.sleep(0.3)
    for pid in ranks:
        if os.path.exists(f"/proc/{pid}") and open(f"/proc/{pid}/stat").read().split()[2] != "Z":
            fail(f"rank process {pid} still alive after the job ended")
    r = subprocess.run(mpirun(["batch", "plan.json", "-o", "mpi"]), env=ENV,
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"again: exit {r.returncode}: {r.stderr}")
    print(r.stderr.strip())
    reused = json.load(open("mpi/summary.json"))["reused"]
    if reused < done - 1 or f"({reused} done before)" not in r.stderr:
        fail(f"{done} runs recorded before, {reused} taken as done")
    if CASE == "rank_killed" and "were lost by an earlier batch" not in r.stderr:
        fail("the runs lost with the rank were not named")
    same_as_local("local", "mpi")
else:
    fail(f"unknown case {CASE}")
shutil.rmtree(tmp)
