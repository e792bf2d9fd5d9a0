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
