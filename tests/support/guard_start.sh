#!/usr/bin/env bash
# guard.start (CTest fixture loopback_guard): starts imupos-loopback-guard watching every imupos
# process for as long as this ctest run lasts; guard.report stops it and judges what it saw.
#   guard_start.sh GUARD_EXE STATE_DIR
set -euo pipefail
guard="${1:?GUARD_EXE}"
state="${2:?STATE_DIR}"
rm -rf "$state"
mkdir -p "$state"
# The watcher outlives this script (it is this test's whole point) but not the ctest run: it
# stops when its parent ctest ($PPID) is gone, or when guard.report tells it to.
setsid "$guard" watch --state "$state" --while-alive "$PPID" >"$state/watch.log" 2>&1 </dev/null &
for _ in $(seq 100); do
  [ -s "$state/pid" ] && { echo "loopback guard watching (pid $(cat "$state/pid")), state in $state"; exit 0; }
  sleep 0.05
done
echo "FAIL: the loopback guard did not start: $(cat "$state/watch.log")" >&2
exit 1
