#!/usr/bin/env bash
# The main job: install what is needed, build, and run the example model
# examples/step-response/ — writes its results (JSON and CSV) and plots of them (PNG and
# SVG) into out/step-response/ and prints a summary and the comparison with the analytic
# response.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
mkdir -p out/step-response
./build/tools/hoplite run examples/step-response/model.xml \
  -o out/step-response/results.json --csv out/step-response/results.csv
./build/tools/hoplite run examples/step-response/model.xml
/usr/bin/python3 examples/step-response/check.py out/step-response/results.json
for fmt in png svg; do
  ./build/tools/hoplite plot out/step-response/results.json \
    -o out/step-response/response.$fmt --title "step response: a 1 to 100 bar step charging a 1 L volume through an orifice" \
    --panel gauge.out --unit bar --panel orifice.P2.q --unit L/min --panel command.out
done
# the mission: the forklift's steering, its accumulator reloaded between about 130 and
# 230 bar by the pump-logic plug-in its netlist names (--allow-plugins: native code)
mkdir -p out/forklift
./build/tools/hoplite run examples/forklift-steering/model.xml --allow-plugins --stop 34 \
  -o out/forklift/results.json
./build/tools/hoplite plot out/forklift/results.json -o out/forklift/reload.png \
  --title "forklift steering: accumulator reload cycle" \
  --panel geom.theta --unit deg --panel acc.P1.p,pump.P2.p --unit bar --panel logic.out
echo "results: out/step-response/results.json, out/step-response/results.csv, out/forklift/results.json"
echo "plots:   out/step-response/response.png, out/step-response/response.svg, out/forklift/reload.png"
