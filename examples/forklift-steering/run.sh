#!/usr/bin/env bash
# Run every scenario and variant of the forklift steering example, check the thesis'
# findings, and draw the figures of README.md.
#   examples/forklift-steering/run.sh [HOPLITE] [OUTDIR]
# HOPLITE defaults to build/tools/hoplite, OUTDIR to examples/forklift-steering/results; the
# pump-logic plug-in is taken from the same build (or $PUMP_LOGIC).
# The runs and checks are in forklift.py (the plan: 'forklift.py list'); two run at a time.
# Prints the wall time of each run and of all of them.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
hoplite=${1:-$here/../../build/tools/hoplite}
out=${2:-$here/results}
# the pump-logic plug-in of the same build (examples/plugins/pump-logic)
plugin=${PUMP_LOGIC:-$(dirname "$hoplite")/../examples/plugins/libpump_logic.so}
mkdir -p "$out"
start=$(date +%s%N)
status=0
/usr/bin/python3 "$here/forklift.py" run "$hoplite" "$out" --jobs 2 --plugin "$plugin" || status=$?
runs_done=$(date +%s%N)

# Figures (hoplite plot); a results file per run is in $out.
fig() { "$hoplite" plot "$@"; }
r=$out
"$hoplite" render "$here/model.xml" --plugin "$plugin" -o "$r/diagram.png"
fig "$r/test1.json" -o "$r/test1.png" --title "Test 1: stationary steering, accumulator reloads" \
    --panel geom.theta --unit deg --panel acc.P1.p,pump.P2.p --unit bar \
    --panel logic.out --panel valve.PA.p,valve.PB.p --unit bar
fig "$r/test11.json" -o "$r/test11.png" --title "Test 11: maximum steering signal, right then left" \
    --panel in_y3.out,in_y4.out --panel geom.theta --unit deg \
    --panel valve.PA.q,valve.PB.q,pump.P2.q --unit L/min --panel acc.P1.p --unit bar
fig "$r/speed_220.json" "$r/speed_140.json" "$r/speed_nocomp_220.json" "$r/speed_nocomp_140.json" \
    -o "$r/compensator.png" --title "Constant signal 0.5 from 240 and 160 bar, with and without the compensator" \
    --panel artic.P2.v --unit mm/s --panel acc.P1.p --unit bar
fig "$r/test6.json" "$r/test6_leak.json" -o "$r/leakage.png" \
    --title "Test 6, wire guidance: zero-lap valve and valve with P-A/P-B leakage" \
    --panel in_y3.out,in_y4.out --panel valve.PA.p,valve.PB.p --unit bar --panel geom.theta --unit deg
fig "$r/test4_double.json" -o "$r/double_test4.png" --title "Double valves, test 4 (free manoeuvring)" \
    --panel valve.PA.q,valve.PB.q,valve_s.PA.q,valve_s.PB.q --unit L/min
fig "$r/test6_double.json" -o "$r/double_test6.png" --title "Double valves, test 6 (wire guidance)" \
    --panel valve.PA.q,valve.PB.q,valve_s.PA.q,valve_s.PB.q --unit L/min
fig "$r/test4.json" "$r/test4_double.json" -o "$r/double_piston.png" \
    --title "Piston position, single valve and double valves, test 4" --panel artic.P2.x --unit mm
fig "$r/valve_char.json" "$r/valve_char_linear.json" -o "$r/valve.png" \
    --title "Valve characteristic: spool position against Y3 - Y4, thesis' shape and linear" \
    --xy y3_y4.out,valve.xv --unit mm
fig "$r/test7.json" -o "$r/test7.png" \
    --title "Test 7 in closed loop: pivot angle, lateral offsets of the axles (m), coils, pressures" \
    --panel geom.theta --unit deg --panel veh_yf.out,veh_yr.out --panel y3_src.out,y4_src.out \
    --panel valve.PA.p,valve.PB.p,pump.P2.p --unit bar
fig "$r/test7.json" "$r/test7_linear.json" -o "$r/zigzag.png" \
    --title "Test 7 in closed loop: the thesis' valve characteristic and the linear valve" \
    --panel geom.theta --unit deg --panel veh_yf.out
fig "$r/test6.json" -o "$r/test6.png" --title "Test 6: wire guidance signals, spool and accumulator" \
    --panel in_y3.out,in_y4.out --panel valve.xv --unit mm --panel acc.P1.p,pump.P2.p --unit bar
end=$(date +%s%N)
ms() { echo "$(( ($2 - $1) / 1000000 ))"; }
echo "forklift-steering: runs and checks $(ms "$start" "$runs_done") ms, figures" \
    "$(ms "$runs_done" "$end") ms, total $(ms "$start" "$end") ms (wall)"
exit $status
