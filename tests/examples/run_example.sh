#!/usr/bin/env bash
# Run an example model with the hoplite program and its check script:
#   run_example.sh HOPLITE MODEL.xml CHECK.py [hoplite run options...]
set -euo pipefail
exe=$1 model=$2 check=$3
shift 3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" run "$model" -o "$out/results.json" "$@"
/usr/bin/python3 "$check" "$out/results.json"
