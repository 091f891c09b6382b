#!/usr/bin/env bash
# The listener's CSV of the demo (demo_test.sh) against imupos-replay over the same readings
# (imupos-sim with the demo's scenario, sensor and seed) with the same configuration: the TRAJ
# columns and valid, state, drift_age_s equal as text, which for these round-trip digits means
# bit for bit; still_stat and still_threshold equal wherever the listener has them.
source "$(dirname "$0")/common.sh"
out="$WORK_DIR/demo"
[ -s "$out/pose.csv" ] || fail "$out/pose.csv missing: run clients.DemoFastPrintsSmallError first"
ref="$WORK_DIR/replay"
mkdir -p "$ref"
"$BUILD_DIR/offline/sim/imupos-sim" --scenario forward_back_1m --sensor bmi --seed 1 \
  --imu "$ref/imu.csv" --truth "$ref/truth.csv" >/dev/null
"$BUILD_DIR/offline/replay/imupos-replay" --config "$IMUPOS_SOURCE_DIR/config/imupos.yaml" \
  --input "$ref/imu.csv" --output "$ref/traj.csv" 2>/dev/null
cmp -s "$ref/truth.csv" "$out/truth.csv" || fail "the headset's truth differs from imupos-sim's"
head -1 "$ref/traj.csv" | cmp -s - <(head -1 "$out/pose.csv") || fail "headers differ"
rows_ref=$(($(wc -l <"$ref/traj.csv") - 1))
rows_dds=$(($(wc -l <"$out/pose.csv") - 1))
[ "$rows_ref" -eq "$rows_dds" ] || fail "$rows_dds rows through DDS, $rows_ref from imupos-replay"
if ! cmp -s <(cut -d, -f1-15 "$ref/traj.csv") <(cut -d, -f1-15 "$out/pose.csv"); then
  diff <(cut -d, -f1-15 "$ref/traj.csv") <(cut -d, -f1-15 "$out/pose.csv") | head -4 >&2
  fail "the poses through DDS differ from imupos-replay"
fi
stats=$(paste -d, <(cut -d, -f16,17 "$ref/traj.csv") <(cut -d, -f16,17 "$out/pose.csv") |
  awk -F, 'NR > 1 && $3 != "nan" { n++; if ($1 != $3 || $2 != $4) bad++ }
           END { printf "%d %d", n, bad }')
read -r with_stats bad_stats <<<"$stats"
[ "$bad_stats" -eq 0 ] || fail "$bad_stats rows with a detector statistic differing from replay"
[ "$with_stats" -gt 0 ] || fail "no row carries the detector statistic"
echo "PASS: $rows_dds rows equal to imupos-replay ($with_stats with the detector statistic)"
