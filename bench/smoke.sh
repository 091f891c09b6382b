#!/usr/bin/env bash
# A benchmark's smoke run under CTest: passes when the program exits 0 (every target it measured
# ran: the service started, answered and stopped cleanly) and printed its RESULT line. Timings are
# not judged.
#   smoke.sh PROGRAM ARGS...
set -uo pipefail
out="$("$@" 2>&1)"
code=$?
printf '%s\n' "$out"
grep -q '^RESULT {' <<<"$out" || { echo "FAIL: no RESULT line" >&2; exit 1; }
[ "$code" -eq 0 ] || { echo "FAIL: exit code $code (a measured target failed)" >&2; exit 1; }
