#!/usr/bin/env bash
# imupos-replay with a configuration that gives a renamed key: under its old name the run goes
# on and says at start to use the new name; under both names it is refused, naming both.
set -uo pipefail
replay="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
printf 'bias:\n  median_window: 2048\n' >"$tmp/old.yaml"
msg=$("$replay" --config "$tmp/old.yaml" --print-config 2>&1 >"$tmp/effective.yaml")
rc=$?
[ $rc -eq 0 ] || { echo "FAIL: exit $rc on the old name: $msg"; exit 1; }
echo "$msg" | grep -qx 'imupos-replay: bias.median_window is renamed bias.rest_window; use the new name' ||
  { echo "FAIL: no notice: $msg"; exit 1; }
grep -q '^  rest_window: 2048 ' "$tmp/effective.yaml" ||
  { echo "FAIL: the old name's value is not in effect"; cat "$tmp/effective.yaml"; exit 1; }
printf 'bias:\n  median_window: 2048\n  rest_window: 1024\n' >"$tmp/both.yaml"
msg=$("$replay" --config "$tmp/both.yaml" --print-config 2>&1 >/dev/null)
rc=$?
[ $rc -eq 2 ] || { echo "FAIL: exit $rc with both names: $msg"; exit 1; }
echo "$msg" | grep -q 'bias.median_window and bias.rest_window' ||
  { echo "FAIL: the error does not name both: $msg"; exit 1; }
echo "ok"
