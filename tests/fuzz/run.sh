#!/usr/bin/env bash
# Build the libFuzzer targets (clang, AddressSanitizer + UndefinedBehaviorSanitizer) in
# ./build-fuzz and run each for SECONDS (default 60), one after the other.
#   bash tests/fuzz/run.sh [SECONDS] [TARGET...]
#   targets: netlist netlist_files model_json hmf hvc signal_csv expr batch_plan measured
# Per target it prints the executions and the crashes found (inputs kept under
# build-fuzz/artifacts/<target>/; copy one into tests/fuzz/regressions/<target>/ to make it
# a regression test), and ends with "N passed, N failed" (a target that crashed, or did not
# build or run, is one failure). The corpus grows in build-fuzz/corpus/<target>/ and is
# reused by the next run. FUZZ_JOBS=N runs N processes per target (libFuzzer -fork), and
# FUZZ_NICE (default 19) is the nice level; FUZZ_BUILD_DIR=DIR builds and runs in DIR
# instead of build-fuzz. docs/robustness.md, "Fuzzing".
set -uo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(netlist netlist_files model_json hmf hvc signal_csv expr batch_plan measured)
dir=${FUZZ_BUILD_DIR:-build-fuzz}
shared=/work/shared/hopsan-validation

# Seed folders of each target: the repository's own models, tests and examples, and the
# Hopsan validation cases when they are on this machine.
seeds() {
  case "$1" in
    netlist) echo tests/netlist/models examples ;;
    netlist_files) echo tests/fuzz/seeds/netlist_files tests/netlist/models ;;
    model_json) echo tests/fuzz/seeds/model_json ;;
    hmf|hvc) echo tests/import/models; [ -d "$shared" ] && echo "$shared" ;;
    signal_csv) echo tests/fuzz/seeds/signal_csv ;;
    expr) echo tests/fuzz/seeds/expr ;;
    batch_plan) echo examples/step-response tests/fuzz/seeds/batch_plan ;;
    measured) echo tests/fuzz/seeds/measured tests/fuzz/seeds/signal_csv \
      examples/forklift-steering/scenarios ;;
  esac
  echo "tests/fuzz/regressions/$1"
}

if [ ! -f "$dir/build.ninja" ]; then
  CC=clang meson setup "$dir" -Dfuzz=true -Db_sanitize=address,undefined -Db_lundef=false \
    -Dbuildtype=debugoptimized -Dwerror=true >/dev/null \
    || { echo "fuzz: configure failed (needs clang and libclang-rt-14-dev)"; echo "0 passed, ${#targets[@]} failed"; exit 1; }
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export LSAN_OPTIONS=suppressions=$root/tests/lsan.supp

ok=0 bad=0
for t in "${targets[@]}"; do
  exe=$dir/tests/fuzz/fuzz_$t
  if ! ninja -C "$dir" -j2 "tests/fuzz/fuzz_$t" >"$dir/fuzz_$t.build.log" 2>&1; then
    tail -20 "$dir/fuzz_$t.build.log"
    echo "fuzz $t: build failed"
    bad=$((bad + 1))
    continue
  fi
  corpus=$dir/corpus/$t art=$dir/artifacts/$t
  mkdir -p "$corpus" "$art"
  before=$(ls "$art" | wc -l)
  log=$dir/fuzz_$t.log
  fork=() # extra libFuzzer flags
  [ -n "${FUZZ_JOBS:-}" ] && fork=(-fork="$FUZZ_JOBS" -ignore_crashes=1)
  [ -f "tests/fuzz/$t.dict" ] && fork+=(-dict="tests/fuzz/$t.dict")
  # shellcheck disable=SC2046
  nice -n "${FUZZ_NICE:-19}" "$exe" -max_total_time="$secs" -timeout=20 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$art/" "${fork[@]}" \
    "$corpus" $(seeds "$t") >"$log" 2>&1
  rc=$?
  execs=$(grep -E '^stat::number_of_executed_units:' "$log" | awk '{s += $2} END {print s + 0}')
  if [ "${execs:-0}" = 0 ]; then
    # -fork prints no final stats per child: take the last status line's count
    execs=$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#')
  fi
  after=$(ls "$art" | wc -l)
  crashes=$((after - before))
  echo "fuzz $t: ${execs:-0} executions in ${secs} s, $crashes crashes (exit $rc; log $log)"
  if [ $crashes -gt 0 ] || [ $rc -ne 0 ]; then
    ls -t "$art" | head -n "$((crashes > 0 ? crashes : 1))" | sed "s|^|  $art/|"
    grep -m1 -E 'ERROR:|runtime error|fuzz invariant broken' "$log" | sed 's/^/  /'
    bad=$((bad + 1))
  else
    ok=$((ok + 1))
  fi
done
echo "$ok passed, $bad failed"
[ $bad -eq 0 ]
