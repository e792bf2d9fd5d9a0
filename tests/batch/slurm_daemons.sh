#!/usr/bin/env bash
# A Slurm array job of `hoplite batch --slurm` on a single-node Slurm started here: munged,
# slurmctld and slurmd from Debian (packages munge, slurmctld, slurmd, slurm-client), with
# their own configuration, sockets, spool and logs in a temporary folder, stopped at the
# end. The plan's 4 shards run as array tasks 1-4; their merged summary must be the one a
# local batch of the whole plan writes (the wall times, jobs and output folder aside).
#   slurm_daemons.sh HOPLITE_EXE MODEL.xml
# Exit 77 (skipped) when the daemons are not installed or cannot run here (not root).
set -uo pipefail
exe=$1 model=$(realpath "$2")
for c in munged slurmctld slurmd sbatch squeue; do
  command -v "$c" >/dev/null || { echo "skip: $c not installed"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "skip: the daemons need root here"; exit 77; }
t=$(mktemp -d "${TMPDIR:-/tmp}/hoplite-slurm-XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  [ "${keep:-0}" = 1 ] || rm -rf "$t"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; keep=1; for f in "$t"/*.log; do echo "--- $f"; tail -20 "$f"; done; exit 1; }
host=$(hostname -s)
# ports above the usual ones, per run, so that two runs do not collide
port=$((20000 + $$ % 20000))
mkdir -p "$t/state" "$t/spool" "$t/munge"
chmod 700 "$t/munge"
# munged: its own key, socket and files
dd if=/dev/urandom of="$t/munge/key" bs=1024 count=1 status=none
chmod 400 "$t/munge/key"
munged --force --socket="$t/munge/sock" --key-file="$t/munge/key" \
  --log-file="$t/munge.log" --pid-file="$t/munge/pid" --seed-file="$t/munge/seed" -F \
  > "$t/munged.out" 2>&1 &
pids+=($!)
cat > "$t/slurm.conf" <<CONF
ClusterName=hoplite-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$t/munge/sock
CredType=cred/munge
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$t/slurm.conf
for i in $(seq 50); do [ -S "$t/munge/sock" ] && break; sleep 0.1; done
[ -S "$t/munge/sock" ] || fail "munged did not start"
slurmctld -D -f "$SLURM_CONF" -i > "$t/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$t/slurmd.out" 2>&1 &
pids+=($!)
ok=0
for i in $(seq 100); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then ok=1; break; fi
  sleep 0.2
done
[ $ok = 1 ] || fail "the node did not come up: $(sinfo 2>&1)"

cat > "$t/plan.json" <<PLAN
{"model": "$model", "settings": {"stop": 0.1, "samples": 101},
 "sweeps": [{"name": "u", "random": {"kc": {"min": 1e-11, "max": 4e-11},
   "volume": {"min": 0.5, "max": 2, "unit": "L"}}, "samples": 40, "seed": 11}],
 "metrics": [{"var": "gauge.out", "stat": "max"}, {"name": "t63", "var": "gauge.out",
   "stat": "time_to", "threshold": "6358001.8 Pa"}]}
PLAN
"$exe" batch "$t/plan.json" -o "$t/whole" 2>/dev/null || fail "the local batch failed"
"$exe" batch "$t/plan.json" -o "$t/out" --slurm --shards 4 > "$t/job.sh" || fail "--slurm failed"
job=$(cd "$t" && sbatch --parsable job.sh) || fail "sbatch refused the script"
echo "array job $job submitted"
for i in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "the array job did not finish: $(squeue)"
ls "$t"/out/summary-*-of-4.json
"$exe" batch --merge "$t/out" || fail "merge failed"
/usr/bin/python3 - "$t/whole/summary.json" "$t/out/summary.json" <<'PY' || fail "summaries differ"
import json, sys
def load(p):
    d = json.load(open(p))
    for k in ("wall_s", "jobs", "output"):
        d.pop(k, None)
    for r in d["runs"]:
        r.pop("wall_s", None)
    return d
a, b = load(sys.argv[1]), load(sys.argv[2])
print("runs:", b["total"], "passed:", b["passed"], "identical:", a == b)
sys.exit(0 if a == b and b["total"] == 40 and b["complete"] else 1)
PY
echo "ok: 4 array tasks under slurmctld + slurmd, merged summary identical to the local batch"
