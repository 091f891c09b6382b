#!/usr/bin/env bash
# The accuracy report: a Monte Carlo over the paper's simulated moves (imupos-sim -> imupos-replay
# -> imupos-eval) with the default configuration and with the paper's stillness detector, and on
# the sensors' white noise alone (the error budget), plus the
# real recordings in ../shared/data when present (scripts/recordings.sh: every recording against
# the plain causal strapdown). Writes docs/accuracy.md and a few plots under docs/accuracy/.
#
#   scripts/accuracy.sh                  # BUILD_DIR (default build), SEEDS (default 50), JOBS (2)
#
# Medians and p95 are taken with sort and awk (p95: linear between order statistics).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-build}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac
seeds="${SEEDS:-50}"
jobs="${JOBS:-2}"
data="${IMUPOS_SHARED_DATA_DIR:-$root/../shared/data}"
doc="$root/docs/accuracy.md"
plots="$root/docs/accuracy"
scenarios="forward_1m forward_back_1m diagonal_return_1m vertical_circle angular_vertical"
sensors="stim300 bmi"

sim="$build_dir/offline/sim/imupos-sim"
replay="$build_dir/offline/replay/imupos-replay"
evaluate="$build_dir/offline/eval/imupos-eval"
naive="$build_dir/offline/eval/imupos-naive"
if [ ! -f "$build_dir/build.ninja" ] && [ ! -f "$build_dir/Makefile" ]; then
  BUILD_DIR="$build_dir" "$root/scripts/build.sh"
fi
cmake --build "$build_dir" --target imupos-sim imupos-replay imupos-eval imupos-naive >/dev/null

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf 'stillness:\n  detector: paper\n' >"$work/paper.yaml"
start_s=$(date +%s)

# One seed of one scenario and sensor: simulate once, replay with both configurations, evaluate.
# Prints "SIM sensor scenario config seed RESULT-json" lines.
run_one() {
  local sensor=$1 scenario=$2 seed=$3
  local base="$work/$sensor.$scenario.$seed"
  "$sim" --scenario "$scenario" --sensor "$sensor" --seed "$seed" --imu "$base.imu.csv" \
    --truth "$base.truth.csv" >/dev/null 2>&1
  local cfg
  for cfg in default paper; do
    local cfg_args=()
    if [ "$cfg" = paper ]; then cfg_args=(--config "$work/paper.yaml"); fi
    "$replay" "${cfg_args[@]}" --input "$base.imu.csv" --output "$base.$cfg.traj.csv" 2>/dev/null
    "$evaluate" --traj "$base.$cfg.traj.csv" --truth-sim "$base.truth.csv" --json 2>/dev/null |
      awk -v p="SIM $sensor $scenario $cfg $seed" '/^RESULT /{ sub(/^RESULT /, ""); print p, $0 }'
    rm -f "$base.$cfg.traj.csv"
  done
  # The error budget's first line: the same move and seed on the sensor's white noise alone.
  "$sim" --scenario "$scenario" --sensor "$sensor" --seed "$seed" --errors white-noise \
    --imu "$base.imu.csv" --truth "$base.truth.csv" >/dev/null 2>&1
  "$replay" --input "$base.imu.csv" --output "$base.wn.traj.csv" 2>/dev/null
  "$evaluate" --traj "$base.wn.traj.csv" --truth-sim "$base.truth.csv" --json 2>/dev/null |
    awk -v p="SIM $sensor $scenario white_noise $seed" '/^RESULT /{ sub(/^RESULT /, ""); print p, $0 }'
  rm -f "$base.wn.traj.csv" "$base.imu.csv" "$base.truth.csv"
}
export -f run_one
export sim replay evaluate work

for sensor in $sensors; do
  for scenario in $scenarios; do
    for seed in $(seq 1 "$seeds"); do echo "$sensor $scenario $seed"; done
  done
done | xargs -P "$jobs" -L 1 bash -c 'run_one "$@"' _ >"$work/sim.txt"
mc_s=$(($(date +%s) - start_s))

# ---- aggregation of the simulated runs ----
# Per run: the worst |error| over the axes that moved and over those that did not (max during the
# run and final), the worst axis overall, the angle (max during the run), stillness agreement.
awk '
function v(k,  m) { if (match($0, "\"" k "\":[^,}]*")) { m = substr($0, RSTART, RLENGTH); sub(/^[^:]*:/, "", m); return m == "null" ? "inf" : m } return "inf" }
function a(x) { return x < 0 ? -x : x }
{
  key = $2 " " $3 " " $4
  if (v("valid_rows") == "inf" || v("valid_rows") == 0) {  # never aligned: every metric fails
    n = split("angle angle_final rotation moved_max moved_final still_max still_final worst_axis_max final_norm still_agree moving_agree", names, " ")
    for (i = 1; i <= n; i++) print key, names[i], "inf"
    next
  }
  mm = -1; ms = -1; fm = -1; fs = -1; worst = 0
  split("x y z", ax, " ")
  for (i = 1; i <= 3; i++) {
    mx = a(v("max_" ax[i] "_m")); fe = a(v("final_" ax[i] "_m"))
    if (mx > worst) worst = mx
    if (v("moved_" ax[i]) == 1) { if (mx > mm) mm = mx; if (fe > fm) fm = fe }
    else { if (mx > ms) ms = mx; if (fe > fs) fs = fe }
  }
  print key, "angle", v("angle_max_deg")
  print key, "angle_final", v("angle_final_deg")
  print key, "rotation", v("rotation_error_max_deg")
  if (mm >= 0) { print key, "moved_max", mm; print key, "moved_final", fm }
  if (ms >= 0) { print key, "still_max", ms; print key, "still_final", fs }
  print key, "worst_axis_max", worst
  print key, "final_norm", v("final_norm_m")
  print key, "still_agree", v("still_agreement")
  print key, "moving_agree", v("moving_agreement")
}' "$work/sim.txt" >"$work/values.txt"

# "sensor scenario config metric median p95 n" (null values became inf above: they sort last
# and count as failures).
sort -k1,1 -k2,2 -k3,3 -k4,4 -k5,5g "$work/values.txt" | awk '
function flush() {
  if (n == 0) return
  printf "%s %s %s\n", prev, q(0.5), q(0.95) " " n
}
function q(p,  pos, lo, u) { pos = p * (n - 1); lo = int(pos); u = pos - lo
  if (lo + 1 >= n) return x[lo]; if (x[lo] == "inf" || x[lo + 1] == "inf") return "inf"
  return sprintf("%.4g", x[lo] + u * (x[lo + 1] - x[lo])) }
{ k = $1 " " $2 " " $3 " " $4; val = $5
  if (k != prev) { flush(); prev = k; n = 0 }
  x[n++] = val }
END { flush() }' >"$work/stats.txt"

mcstat() {  # sensor scenario config metric -> "median p95"
  awk -v k="$1 $2 $3 $4" '$1 " " $2 " " $3 " " $4 == k { print $5, $6; found = 1 } END { if (!found) print "- -" }' "$work/stats.txt"
}
fmt() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-") print "—"; else if (a == "inf") print "never aligned"; else printf "%s / %s", a, b }'; }
le() { awk -v a="$1" -v b="$2" 'BEGIN { print (a != "-" && a != "inf" && a + 0 <= b + 0) ? "met" : "**not met**" }'; }

# ---- plots of representative runs ----
mkdir -p "$plots"
rm -f "$plots"/*.svg
for pick in "bmi forward_back_1m" "stim300 vertical_circle" "bmi angular_vertical"; do
  set -- $pick
  base="$work/plot.$1.$2"
  "$sim" --scenario "$2" --sensor "$1" --seed 1 --imu "$base.imu.csv" --truth "$base.truth.csv" >/dev/null 2>&1
  "$replay" --input "$base.imu.csv" --output "$base.traj.csv" 2>/dev/null
  "$evaluate" --traj "$base.traj.csv" --truth-sim "$base.truth.csv" --label "$2, $1, seed 1, default config" \
    --svg-prefix "$plots/sim_${1}_$2" >/dev/null
done

# ---- real recordings ----
# Every recording against the plain causal strapdown (scripts/recordings.sh), with a few plots.
rec_md=""
if [ -d "$data" ] && BUILD_DIR="$build_dir" IMUPOS_SHARED_DATA_DIR="$data" \
  "$root/scripts/recordings.sh" "$work/rec" >"$work/rec.log" 2>&1; then
  rec_md="$(cat "$work/rec/report.md")"
  for t in "$work"/rec/traj/*.imupos.csv; do
    name="$(basename "$t" .imupos.csv)"
    case "$name" in
      14_* | 21_* | 30_*)
        "$evaluate" --traj "$t" --truth-broad "$data/broad/${name}_gt.csv" --label "BROAD $name, imupos" \
          --svg-prefix "$plots/broad_${name%%_*}" >/dev/null ;;
      xio_short_walk)
        "$evaluate" --traj "$t" --loop 0 13.4 35.7 40.2 --label "x-io short walk, imupos foot profile" \
          --svg-prefix "$plots/xio_short_walk_foot" >/dev/null || true ;;
    esac
  done
  # The paper's detector on BROAD beside the default: its a_dot_max raised to the sensor's noise
  # (stillness.raise_a_dot_max_to_noise), at its default step and at half of it.
  paper_rows=""
  for step in 0.5 0.25; do
    printf 'stillness:\n  detector: paper\n  step_s: %s\n' "$step" >"$work/paper_$step.yaml"
    BUILD_DIR="$build_dir" IMUPOS_SHARED_DATA_DIR="$data" "$root/scripts/recordings.sh" \
      "$work/rec_paper_$step" --config "$work/paper_$step.yaml" >>"$work/rec.log" 2>&1
    paper_rows+="$(grep -F '| **all trials** |' "$work/rec_paper_$step/report.md" |
      sed "s/^| \*\*all trials\*\* |/| paper, step_s $step s |/")"$'\n'
  done
  default_row="$(grep -F '| **all trials** |' "$work/rec/report.md" |
    sed 's/^| \*\*all trials\*\* |/| statistical (default) |/')"
  # The gyro-error model of the motion tilt (attitude.motion_tilt_model: gyro_errors) beside the
  # default drift model: every pooled row of both.
  printf 'attitude:\n  motion_tilt_model: gyro_errors\n' >"$work/gyro_errors.yaml"
  BUILD_DIR="$build_dir" IMUPOS_SHARED_DATA_DIR="$data" "$root/scripts/recordings.sh" \
    "$work/rec_gyro_errors" --config "$work/gyro_errors.yaml" >>"$work/rec.log" 2>&1
  pooled_rows() {  # REPORT LABEL: the pooled rows of a report, the label before each set
    awk '/^[*][*]Pooled[*][*]/ { on = 1; next } on && /^[|]/ { print; seen = 1; next } seen { exit }' "$1" |
      grep -v -e '^| set |' -e '^|---' | sed "s/^| \([^|]*\) |/| \1 | $2 |/"
  }
  tilt_rows="$(paste -d '\n' <(pooled_rows "$work/rec/report.md" drift) \
    <(pooled_rows "$work/rec_gyro_errors/report.md" gyro_errors))"
  mean_inclination() {  # RESULTS.tsv: the mean over the BROAD trials of the inclination RMSE
    /usr/bin/python3 "$root/scripts/lib/recordings_report.py" "$1" --summary |
      awk '$1 == "broad_incl_rmse_mean_deg" { printf "%.2f", $2 }'
  }
  incl_drift="$(mean_inclination "$work/rec/results.tsv")"
  incl_gyro="$(mean_inclination "$work/rec_gyro_errors/results.tsv")"
elif [ -d "$data" ]; then
  echo "accuracy: scripts/recordings.sh failed:" >&2
  cat "$work/rec.log" >&2
  exit 1
fi
total_s=$(($(date +%s) - start_s))

# ---- the report ----
paper_angle() { [ "$1" = stim300 ] && echo "< 0.1" || echo "< 1"; }
paper_moved() {  # sensor scenario
  case "$2" in
    forward_1m | forward_back_1m) [ "$1" = stim300 ] && echo "< 0.1" || echo "< 0.25" ;;
    diagonal_return_1m) echo "≤ 0.05 (fig. 4)" ;;
    vertical_circle) echo "≤ 0.5 (fig. 5)" ;;
    *) echo "—" ;;
  esac
}
paper_still() {
  case "$2" in
    diagonal_return_1m) echo "≤ 0.3 (z)" ;;
    vertical_circle | angular_vertical) echo "≤ 2.5 (x)" ;;
    *) echo "—" ;;
  esac
}
{
  echo "# Accuracy report"
  echo
  echo "Generated by \`scripts/accuracy.sh\` (SEEDS=$seeds) on $(date -u +%Y-%m-%d) at commit"
  echo "\`$(git -C "$root" rev-parse --short HEAD)\`$(git -C "$root" diff --quiet -- service/core 2>/dev/null || echo ' (core with uncommitted changes)'); do not edit by hand — run the script again."
  echo "Monte Carlo $mc_s s, total $total_s s with $jobs parallel jobs."
  echo
  echo "## Simulated moves"
  echo
  echo "$seeds seeds per scenario and sensor class (imupos-sim → imupos-replay → imupos-eval),"
  echo "each replayed with the default configuration and with \`stillness.detector: paper\`."
  echo "Errors are the worst |estimate − truth| over the valid rows of a run (\"max\") or at its last"
  echo "row, at the final rest (\"final\"); an axis *moved* when the truth's range along it exceeds"
  echo "0.05 m. Angle: the largest angle between the estimated and the true attitude during the run."
  echo "Rotation: the largest error of the rotation since alignment (the angle of"
  echo "q_err(t)·q_err(t0)⁻¹, q_err = q_est·q_truth⁻¹): what the paper's angle plots show. It leaves out"
  echo "the constant alignment tilt that a horizontal accelerometer turn-on bias causes, which at one"
  echo "attitude cannot be told from a real tilt (a 40 mg bias is 2.3°; see docs/estimator.md)."
  echo "Each cell is median / p95 over the seeds. Paper figures: Bondarenko & Chornomorets (angle"
  echo "< 1° MEMS / < 0.1° STIM 300; position < 0.25 m / < 0.1 m for the 1 m straight move; along"
  echo "the moved axes ≤ 0.05 m (fig. 4, diagonal) and ≤ 0.5 m (figs. 5–6); off-axis up to 0.3 m"
  echo "(diagonal, z) and 2.5 m (vertical circle and angular move, x))."
  echo
  echo "Targets: p95 position error ≤ 0.02 m (stim300) / ≤ 0.05 m (bmi) on every axis (judged"
  echo "on the max during the run, the stricter reading; the final error is shown beside it) and"
  echo "angle p95 ≤ 0.05° / ≤ 0.5° (judged on the rotation error; the absolute angle is shown too)."
  echo
  echo "| sensor | scenario | config | rotation max (°) | angle max (°) | angle final (°) | paper | moved axes max (m) | moved final (m) | paper moved | other axes max (m) | other final (m) | paper off-axis | still / moving agreement (median) | position target | angle target |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for sensor in $sensors; do
    pos_t=0.05; ang_t=0.5
    if [ "$sensor" = stim300 ]; then pos_t=0.02; ang_t=0.05; fi
    for scenario in $scenarios; do
      for cfg in default paper; do
        read -r am ap <<<"$(mcstat $sensor $scenario $cfg angle)"
        read -r afm afp <<<"$(mcstat $sensor $scenario $cfg angle_final)"
        read -r rm rp <<<"$(mcstat $sensor $scenario $cfg rotation)"
        read -r mm mp <<<"$(mcstat $sensor $scenario $cfg moved_max)"
        read -r fm fp <<<"$(mcstat $sensor $scenario $cfg moved_final)"
        read -r sm sp <<<"$(mcstat $sensor $scenario $cfg still_max)"
        read -r fsm fsp <<<"$(mcstat $sensor $scenario $cfg still_final)"
        read -r wm wp <<<"$(mcstat $sensor $scenario $cfg worst_axis_max)"
        read -r sa _ <<<"$(mcstat $sensor $scenario $cfg still_agree)"
        read -r ma _ <<<"$(mcstat $sensor $scenario $cfg moving_agree)"
        echo "| $sensor | $scenario | $cfg | $(fmt "$rm" "$rp") | $(fmt "$am" "$ap") | $(fmt "$afm" "$afp") | $(paper_angle $sensor) | $(fmt "$mm" "$mp") | $(fmt "$fm" "$fp") | $(paper_moved $sensor $scenario) | $(fmt "$sm" "$sp") | $(fmt "$fsm" "$fsp") | $(paper_still $sensor $scenario) | $(fmt "$sa" "$ma") | $(le "$wp" $pos_t) (p95 $wp) | $(le "$rp" $ang_t) |"
      done
    done
  done
  echo
  echo "### Error budget: what the sensor's white noise alone leaves"
  echo
  echo "The same moves and seeds with \`imupos-sim --errors white-noise\`: the sensor's white noise,"
  echo "quantisation and range, without bias instability, turn-on bias, scale factor or"
  echo "misalignment, replayed with the default configuration. Where the two columns agree, the"
  echo "error is the noise's and no estimator tuning removes it; where the full model is far worse,"
  echo "the sensor's systematic errors are what is left to model."
  echo
  echo "| sensor | scenario | position p95, full model (m) | position p95, white noise only (m) | rotation p95, full (°) | rotation p95, white noise (°) | position target |"
  echo "|---|---|---|---|---|---|---|"
  for sensor in $sensors; do
    pos_t=0.05
    if [ "$sensor" = stim300 ]; then pos_t=0.02; fi
    for scenario in $scenarios; do
      read -r _ wp <<<"$(mcstat $sensor $scenario default worst_axis_max)"
      read -r _ np <<<"$(mcstat $sensor $scenario white_noise worst_axis_max)"
      read -r _ rp <<<"$(mcstat $sensor $scenario default rotation)"
      read -r _ nrp <<<"$(mcstat $sensor $scenario white_noise rotation)"
      echo "| $sensor | $scenario | $wp | $np | $rp | $nrp | $pos_t |"
    done
  done
  echo
  echo "Why the vertical circle stays above its position target. The circle is 6 s of motion after"
  echo "a 5 s rest, of which about 4 s give the biases (\`bias.rest_window\` 4096 at 1 kHz). For a"
  echo "strapdown aligned at that rest, white noise alone gives per axis, at the end of a motion of"
  echo "T seconds after a rest of R seconds (q_a, q_g: accelerometer and gyro noise densities):"
  echo "the rest's force reference, q_a/√R·T²/2; its gyro bias, g·q_g/√R·T³/6; the accelerometer"
  echo "noise integrated twice, q_a·T^1.5/√3; the gyro noise's tilt, g·q_g·T^2.5/√20. For the"
  echo "STIM300 datasheet (q_a = 0.06 m/s/√h, q_g = 0.15°/√h) at T = 6 s, R = 4 s these are 9, 8,"
  echo "8.5 and 8.4 mm: 17 mm per axis (1σ), and the worst of the axes over the run reaches about"
  echo "2.5σ at p95, 0.04 m. For the BMI160 (180 µg/√Hz, 0.007 °/s/√Hz) they are 16, 22, 15 and"
  echo "24 mm: 39 mm, about 0.09 m at p95. The white-noise column measures the same. The 1 m moves"
  echo "(3 s) have 4 mm (STIM300) and 8 mm (BMI160) per axis, within their targets."
  echo
  echo "Plots of seed 1 with the default configuration (trajectory against truth, error against"
  echo "time, stillness timeline):"
  echo
  for f in "$plots"/sim_*_trajectory.svg; do
    [ -f "$f" ] || continue
    b="$(basename "$f" _trajectory.svg)"
    echo "- $b: [trajectory](accuracy/${b}_trajectory.svg), [error](accuracy/${b}_error.svg), [stillness](accuracy/${b}_stillness.svg)"
  done
  if [ -n "$rec_md" ]; then
    echo
    echo "## Real recordings (../shared/data)"
    echo
    echo "\`scripts/recordings.sh\` (run by this script): every recording against the plain causal"
    echo "strapdown \`../shared/tools/plain_strapdown.py\` (gyro bias and level from the first"
    echo "second, zero velocity while a simple window test says still, nothing else), BROAD with the"
    echo "default configuration, PyShoe and x-io with \`config/profiles/foot_mounted.yaml\`. The"
    echo "recording tier's \`Recordings.EveryRecordingHoldsItsMarginOverThePlainStrapdown\` holds"
    echo "these figures as floors (issue 15's targets are higher: see \"Targets\" below)."
    echo
    echo "$rec_md"
    echo
    for f in "$plots"/broad_*_trajectory.svg "$plots"/xio_*_trajectory.svg; do
      [ -f "$f" ] || continue
      b="$(basename "$f" _trajectory.svg)"
      echo "- $b (imupos): [trajectory](accuracy/${b}_trajectory.svg), [stillness](accuracy/${b}_stillness.svg)"
    done
    echo
    echo "### BROAD with the paper's detector (\`stillness.detector: paper\`)"
    echo
    echo "All onsets pooled, imupos / plain (plain ÷ imupos). The paper's a_dot_max of 1.5e-3 m/s²"
    echo "is below the noise of a step difference on BROAD's sensor (0.054 m/s² per sample at 286 Hz"
    echo "would need steps of about 240 s), so the limit in use is raised to that noise"
    echo "(\`stillness.raise_a_dot_max_to_noise\`, the default): 0.024 m/s² at 0.5 s steps."
    echo
    echo "| detector | onsets | 0.5 s | 1 s | 2 s | 3 s | 5 s |"
    echo "|---|---|---|---|---|---|---|"
    echo "$default_row"
    printf '%s' "$paper_rows"
    echo
    echo "### BROAD with the gyro-error model of the motion tilt (\`attitude.motion_tilt_model: gyro_errors\`)"
    echo
    echo "The tilt each motion leaves at the next rest taken for a drift rate (\`drift\`, the default) or"
    echo "for the gyro's scale-factor and misalignment error plus a drift (\`gyro_errors\`, docs/estimator.md)."
    echo "Pooled as above, imupos / plain (plain ÷ imupos); inclination RMSE during motion, mean over"
    echo "the trials: $incl_drift° (drift) and $incl_gyro° (gyro_errors)."
    echo
    echo "| set | model | onsets | 0.5 s | 1 s | 2 s | 3 s | 5 s |"
    echo "|---|---|---|---|---|---|---|---|"
    echo "$tilt_rows"
    echo
    /usr/bin/python3 "$root/scripts/lib/recordings_report.py" "$work/rec/results.tsv" --targets
  else
    echo
    echo "The real recordings were not found under $data: their section is left out."
  fi
} >"$doc"
echo "wrote $doc and $(ls "$plots" | wc -l) plots in $total_s s"
