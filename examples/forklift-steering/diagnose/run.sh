#!/usr/bin/env bash
# The forklift diagnosis example (README.md): wire-guidance "measurements" with a hidden
# valve leakage, made by `hoplite synth`; `hoplite diagnose` finds it; the findings are
# checked (fkdiag.py check) and the report's plots copied to OUTDIR.
#   examples/forklift-steering/diagnose/run.sh [HOPLITE] [OUTDIR]
# HOPLITE defaults to build/tools/hoplite, OUTDIR to examples/forklift-steering/diagnose/results
# (the figures of README.md; the data and the report go to OUTDIR/work). The pump-logic
# plug-in is taken from the same build (or $PUMP_LOGIC). STOP (default 6 s) is the part
# of the wire-guidance scenario (test 6) that is simulated, SEED (default 1) the seed of
# synth and diagnose, JOBS (default 2) diagnose's worker processes.
# Exit status: that of the checks (1 if one fails), or of the first command that fails.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
hoplite=${1:-$here/../../../build/tools/hoplite}
out=${2:-$here/results}
plugin=${PUMP_LOGIC:-$(dirname "$hoplite")/../examples/plugins/libpump_logic.so}
stop=${STOP:-6}
seed=${SEED:-1}
jobs=${JOBS:-2}
work=$out/work
mkdir -p "$work"

# The diagnosing model: ../model.xml for the first $stop s of test 6 at 50 samples/s, the
# accumulator charged to 230 bar as in the example's test-6 runs (forklift.py).
/usr/bin/python3 "$here/fkdiag.py" model "$here/../model.xml" "$work/model.xml" --stop "$stop" \
    --samples "$(( ${stop%.*} * 50 + 1 ))" --scenario "$here/../scenarios/test6.csv"
# the written model reads the example's scenario table, outside its work folder: allowed
# (docs/robustness.md, "Trust")
common=(--set "p_acc0=230 bar" --plugin "$plugin" --allow-paths)
channels=valve.PA.p,valve.PB.p,acc.P1.p,geom.theta

# "Measured" data: the valve's P-A/P-B overlap -2 um (the example's leakage fault,
# ov_p = -0.002 mm), hidden; the articulation mass off by up to +-10 %; a 4x finer time
# step; noise, quantisation, sensor offsets and gains, a 4 ms lag (synth's defaults).
t0=$(date +%s%N)
"$hoplite" synth "$work/model.xml" -o "$work/measured.csv" --log "$channels" \
    --effect valve_leakage@valve --size -2e-6 --perturb-param m_art \
    --seed "$seed" --truth "$work/truth.json" "${common[@]}"
t1=$(date +%s%N)

# The diagnosis: every effect of the catalogue that applies to a component of the model;
# the 2 best of the screening fitted per round with 40 simulations each (diagnose's
# defaults, 4 and 60, give the same answer here with 474 instead of 325 simulations).
"$hoplite" diagnose "$work/model.xml" "$work/measured.csv" -o "$work/report" --quiet \
    --jobs "$jobs" --seed "$seed" --fit 2 --budget 40 "${common[@]}" | tee "$work/summary.txt"
t2=$(date +%s%N)

status=0
/usr/bin/python3 "$here/fkdiag.py" check "$work" || status=$?
for v in valve.PA.p valve.PB.p acc.P1.p geom.theta; do
    cp "$work/report/plot_$v.png" "$out/plot_$v.png"
done
ms() { echo "$(( ($2 - $1) / 1000000 ))"; }
echo "forklift diagnose: synth $(ms "$t0" "$t1") ms, diagnose $(ms "$t1" "$t2") ms (wall)"
exit $status
