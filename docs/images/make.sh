#!/bin/sh
# Regenerate the README images with the commands that made them (issue 6):
#   sh docs/images/make.sh [HOPLITE]     (default: build/tools/hoplite)
# Run from the repository root. The PNGs are deterministic: the same hoplite and inputs
# give the same bytes.
set -eu
H=${1:-build/tools/hoplite}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$H" run examples/step-response/model.xml -o "$tmp/kc=1e-11.json"
"$H" run examples/step-response/model.xml --set kc=2e-11 -o "$tmp/kc=2e-11.json"
"$H" plot "$tmp/kc=1e-11.json" "$tmp/kc=2e-11.json" \
    --panel gauge.out --unit bar --panel orifice.P2.q --unit L/min \
    --size 900x560 --title "step-response: chamber pressure and orifice flow, two orifice sizes" \
    -o docs/images/step-response-plot.png
"$H" render tests/render/models/circuit.xml -o docs/images/circuit-diagram.png
# docs/tutorial.md: the crane circuit at its step and at a step 1000 times too large
"$H" run examples/crane/model.xml -o "$tmp/step1e-4.json"
"$H" run examples/crane/model.xml --step 0.1 --samples 51 -o "$tmp/step0.1.json" 2>/dev/null
"$H" plot "$tmp/step1e-4.json" --panel load.P2.x --unit mm \
    --panel 'pline.P1[1].p,cyl.P1[1].p' --unit bar --panel pump.P2.q,relief.P2.q --unit L/min \
    --panel valve.xv --unit mm --title "crane: lift 0.5-2.5 s, hold, lower 3.5-5 s (step 0.1 ms)" \
    -o docs/images/crane-response.png
"$H" plot "$tmp/step1e-4.json" "$tmp/step0.1.json" --panel load.P2.x --unit mm \
    --panel 'pline.P1[1].p' --unit bar --title "crane: step 0.1 ms against 0.1 s" \
    -o docs/images/crane-step.png
