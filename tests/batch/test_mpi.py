"""hoplite-mpi under mpirun --oversubscribe -n 3 (docs/mpi.md), against the local batch.

    test_mpi.py HOPLITE HOPLITE_MPI MODELS_DIR CASE
CASE identical: the same plan by hoplite batch and by hoplite-mpi; every run's results
  file hashes the same (its wall time aside) and the summaries agree run by run.
CASE resume_after_kill: the whole job (mpirun and every rank) is killed with SIGKILL
  midway; run again, it does only the rest, and ends as the local batch.
CASE rank_killed: one worker rank is killed with SIGKILL midway; the job ends with an
  error; run again, the lost runs are named and done, and it ends as the local batch.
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


def comparable(folder):
    d = json.load(open(os.path.join(folder, "summary.json")))
    for k in ("wall_s", "jobs", "output", "reused"):
        d.pop(k, None)
    for r in d["runs"]:
        r.pop("wall_s", None)
        r.pop("reused", None)
    return d


def same_as_local(local, mpi):
    a, b = comparable(local), comparable(mpi)
    if a != b:
        for ra, rb in zip(a["runs"], b["runs"]):
            if ra != rb:
                fail(f"run {ra['name']} differs: {ra} / {rb}")
        fail(f"summaries differ: {a} / {b}")
    n = 0
    for r in a["runs"]:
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

tmp = tempfile.mkdtemp(prefix="hoplite-mpi-")
os.chdir(tmp)
json.dump(PLAN, open("plan.json", "w"))
r = subprocess.run([HOPLITE, "batch", "plan.json", "-o", "local", "--jobs", "2"],
                   capture_output=True, text=True)
if r.returncode != 0:
    fail(f"local batch: {r.stderr}")

if CASE == "identical":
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
