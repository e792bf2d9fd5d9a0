#!/usr/bin/env bash
# Run an example model with the hoplite program and its check script:
#   run_example.sh HOPLITE MODEL.xml CHECK.py [hoplite run options...]
# With --threads N and --exact-threads among the options, the run must also say it used N
# threads (the results' simulation.threads), so that a test meant to run threaded does.
set -euo pipefail
exe=$1 model=$2 check=$3
shift 3
threads="" exact=0
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    --threads) threads=${args[i + 1]:-} ;;
    --exact-threads) exact=1 ;;
  esac
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$exe" run "$model" -o "$out/results.json" "$@"
if [ -n "$threads" ] && [ "$exact" = 1 ]; then
  /usr/bin/python3 - "$out/results.json" "$threads" <<'PY'
import json, sys
used = json.load(open(sys.argv[1]))["simulation"]["threads"]
if used != int(sys.argv[2]):
    sys.exit(f"the run used {used} thread(s), not {sys.argv[2]}")
print(f"ran on {used} threads")
PY
fi
/usr/bin/python3 "$check" "$out/results.json"
