#!/bin/sh
# Run Debian's interpreter with the extension built under AddressSanitizer and
# UndefinedBehaviorSanitizer (bash scripts/test.sh --sanitize): ASan's runtime must be the
# first library of the process, so it is preloaded into the uninstrumented interpreter.
# Memory errors and undefined behaviour in the binding and the library fail the test.
# Leaks are not looked for here: the interpreter does not free its own objects at exit, and
# LeakSanitizer cannot tell those from the library's (tests/python/test_memory.py bounds
# the memory of 10,000 runs instead; the C tests run under LeakSanitizer).
# Usage: sanitized.sh /usr/bin/python3 ARGS...
py=$1
shift
export LD_PRELOAD="$HOPLITE_ASAN_LIB"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"
exec "$py" "$@"
