#!/usr/bin/env bash
# imupos-replay on a malformed or missing file: a message naming the line and a non-zero exit;
# on bad arguments, exit 2.
set -uo pipefail
replay="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
printf 't_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.01,0,zz,9.8,0,0,0\n' >"$tmp/bad.csv"
msg=$("$replay" --input "$tmp/bad.csv" --output "$tmp/out.csv" 2>&1)
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: exit $rc on malformed file: $msg"; exit 1; }
echo "$msg" | grep -q 'bad.csv:3:' || { echo "FAIL: no line number: $msg"; exit 1; }
msg=$("$replay" --input "$tmp/missing.csv" --output "$tmp/out.csv" 2>&1)
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: exit $rc on missing file"; exit 1; }
echo "$msg" | grep -q 'cannot open' || { echo "FAIL: $msg"; exit 1; }
"$replay" --bogus >/dev/null 2>&1
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: exit $rc on a bad argument"; exit 1; }
echo "ok"
