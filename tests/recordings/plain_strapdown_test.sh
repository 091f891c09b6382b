#!/usr/bin/env bash
# Every recording against the plain causal strapdown (../shared/tools/plain_strapdown.py), with
# scripts/recordings.sh: the pooled BROAD ratios, the trials that are worse than 1.5x the plain
# strapdown, the PyShoe walks and the x-io loop may not fall below what the estimator measures
# today (docs/accuracy.md has the tables; issue 15's targets are higher and not yet met).
# Exit 77 (skipped) when the data or the plain strapdown tool is absent.
#   plain_strapdown_test.sh BUILD_DIR DATA_DIR TOOLS_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="$1" data="$2" tools="$3"
if [ ! -d "$data" ] || [ ! -f "$tools/plain_strapdown.py" ]; then
  echo "SKIP: $data or $tools/plain_strapdown.py absent (../shared not beside the checkout)"
  exit 77
fi
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
BUILD_DIR="$build" IMUPOS_SHARED_DATA_DIR="$data" IMUPOS_SHARED_TOOLS_DIR="$tools" \
  "$here/../../scripts/recordings.sh" "$out"
cat "$out/report.md"
/usr/bin/python3 "$here/../../scripts/lib/recordings_report.py" "$out/results.tsv" --summary |
  tee "$out/summary.txt"
failed=0
# check KEY OP LIMIT WHY: OP is >= or <=
check() {
  local value
  value="$(awk -v k="$1" '$1 == k { print $2 }' "$out/summary.txt")"
  if [ -z "$value" ]; then
    echo "FAIL: $1 missing from the summary"
    failed=1
    return
  fi
  if awk -v v="$value" -v op="$2" -v l="$3" 'BEGIN { exit !((op == ">=") ? v + 0 >= l + 0 : v + 0 <= l + 0) }'; then
    echo "ok: $1 = $value $2 $3 ($4)"
  else
    echo "FAIL: $1 = $value, must be $2 $3 ($4)"
    failed=1
  fi
}
# Measured 1.37 / 1.53 / 1.82 / 1.85 (pooled plain / imupos at 1 / 2 / 3 / 5 s; 1.11 / 1.26 /
# 1.66 / 1.76 before a turn in place before a move was a zero-velocity update).
check broad_pooled_ratio_1s ">=" 1.25 "BROAD pooled, 1 s"
check broad_pooled_ratio_2s ">=" 1.4 "BROAD pooled, 2 s"
check broad_pooled_ratio_3s ">=" 1.65 "BROAD pooled, 3 s"
check broad_pooled_ratio_5s ">=" 1.7 "BROAD pooled, 5 s"
# Measured 2 (16 at 3 and 5 s, 30 at 3 s; 25 at 1 s no longer); the rule is none.
check "broad_trials_worse_than_1.5x" "<=" 2 "trials worse than 1.5x the plain strapdown from 1 s"
check broad_incl_rmse_mean_deg "<=" 1.0 "mean inclination RMSE during motion, measured 0.91 deg"
# Measured 0.091 m (0.13 m before the de-drift's ramp spanned the stop's detection lag), every
# walk aligned within 0.3 s and better than the plain strapdown (the foot profile's bootstrap gyro
# limit lets a rolling stance align a walk that starts walking).
check pyshoe_median_m "<=" 0.1 "PyShoe median mean 2-D error"
# Measured 1.66 m (11-18-11, running; 1.85 m before the de-drift's ramp, 3.14 m before the foot
# profile's 0.3 s steady force let its standing pauses pass).
check pyshoe_worst_m "<=" 2.5 "PyShoe worst walk's mean 2-D error"
check pyshoe_walks_worse_than_plain "<=" 0 "PyShoe walks worse than the plain strapdown"
check pyshoe_never_aligned "<=" 0 "PyShoe walks never aligned"
check pyshoe_aligned_after_2s "<=" 0 "PyShoe walks aligned after 2 s"
check xio_short_walk_loop_horizontal_m "<=" 0.05 "x-io loop, horizontal, measured 0.035 m"
# 0.264 m before the foot profile put stances on their level floor (integration.level_floor_step_m).
check xio_short_walk_loop_m "<=" 0.05 "x-io loop, 3-D (the recording's own metric), measured 0.035 m"
exit "$failed"
