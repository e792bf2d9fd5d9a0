#!/usr/bin/env bash
# Install what is needed, build, run every test; ends with the line "N passed, N failed".
#   bash scripts/test.sh               the normal build (./build, warnings are errors)
#   bash scripts/test.sh --sanitize    a separate build (./build-asan) with AddressSanitizer,
#                                      UndefinedBehaviorSanitizer and LeakSanitizer; any
#                                      report fails its test
# Other arguments go to `meson test` (e.g. --suite kernel).
set -uo pipefail
cd "$(dirname "$0")/.."
dir=build
opts=(-Dwerror=true)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  dir=build-asan
  opts=(-Dwerror=true -Db_sanitize=address,undefined -Db_lundef=false -Dbuildtype=debug)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
  export LSAN_OPTIONS=suppressions=$PWD/tests/lsan.supp
fi
bash scripts/install-deps.sh || { echo "0 passed, 1 failed"; exit 1; }
if [ ! -f "$dir/build.ninja" ]; then
  meson setup "$dir" "${opts[@]}" >/dev/null || { echo "configure failed"; echo "0 passed, 1 failed"; exit 1; }
fi
ninja -C "$dir" >/dev/null || { ninja -C "$dir" | tail -40; echo "build failed"; echo "0 passed, 1 failed"; exit 1; }
meson test -C "$dir" --num-processes 2 --print-errorlogs "$@"
rc=$?
/usr/bin/python3 - "$dir/meson-logs/testlog.json" <<'PY'
import json, sys
ok = bad = skip = 0
for line in open(sys.argv[1]):
    line = line.strip()
    if not line:
        continue
    r = json.loads(line)["result"]
    if r in ("OK", "EXPECTEDFAIL"):
        ok += 1
    elif r == "SKIP":
        skip += 1
    else:
        bad += 1
print(f"{ok} passed, {bad} failed" + (f", {skip} skipped" if skip else ""))
PY
exit $rc
