#!/usr/bin/env bash
# Every recording in ../shared/data against its truth, for imupos and for the plain causal
# strapdown (../shared/tools/plain_strapdown.py, the floor every estimator change is judged
# against), into OUT_DIR/results.tsv; then the per-trial tables (scripts/lib/recordings_report.py)
# into OUT_DIR/report.md.
#
#   scripts/recordings.sh OUT_DIR [--config DEFAULT.yaml] [--foot-config FOOT.yaml]
#
# BUILD_DIR (default build) holds imupos-replay and imupos-eval; IMUPOS_SHARED_DATA_DIR and
# IMUPOS_SHARED_TOOLS_DIR name ../shared/data and ../shared/tools. BROAD trials run with the
# default configuration (hand-held / head-worn), PyShoe walks and the x-io walk with the foot
# profile (config/profiles/foot_mounted.yaml). Exit 3 when the data are absent.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:?usage: scripts/recordings.sh OUT_DIR [--config F] [--foot-config F]}"
shift
config="" foot="$root/config/profiles/foot_mounted.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    --foot-config) foot="$2"; shift 2 ;;
    *) echo "recordings: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
build_dir="${BUILD_DIR:-$root/build}"
data="${IMUPOS_SHARED_DATA_DIR:-$root/../shared/data}"
tools="${IMUPOS_SHARED_TOOLS_DIR:-$root/../shared/tools}"
replay="$build_dir/offline/replay/imupos-replay"
evaluate="$build_dir/offline/eval/imupos-eval"
plain_py="$tools/plain_strapdown.py"
if [ ! -d "$data" ]; then
  echo "recordings: $data not found: nothing to evaluate" >&2
  exit 3
fi
for f in "$replay" "$evaluate" "$plain_py"; do
  [ -e "$f" ] || { echo "recordings: $f not found" >&2; exit 1; }
done
if ! /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  echo "recordings: the plain strapdown needs python3-numpy (scripts/setup.sh installs it)" >&2
  exit 1
fi
mkdir -p "$out/traj"
results="$out/results.tsv"
: >"$results"
cfg_args=()
[ -n "$config" ] && cfg_args=(--config "$config")

json_field() {  # FILE KEY -> the value of KEY in the RESULT line (null -> inf)
  awk -v k="$2" '/^RESULT/ { if (match($0, "\"" k "\":[^,}]*")) { s = substr($0, RSTART, RLENGTH)
    sub(/^[^:]*:/, "", s); print (s == "null" ? "inf" : s) } }' "$1"
}

# One recording: NAME IMU KIND (broad | foot | loop) TRUTH CONFIG-ARGS...
run_one() {
  local name=$1 imu=$2 kind=$3 truth=$4
  shift 4
  local est
  "$replay" "$@" --input "$imu" --output "$out/traj/$name.imupos.csv" 2>/dev/null
  /usr/bin/python3 "$plain_py" --input "$imu" --output "$out/traj/$name.plain.csv"
  for est in imupos plain; do
    local t="$out/traj/$name.$est.csv" r="$out/traj/$name.$est.eval"
    case "$kind" in
      broad)
        "$evaluate" --traj "$t" --truth-broad "$truth" --json >"$r"
        awk -v n="$name" -v e="$est" '$1 == "ONSET" { print "onset", n, e, $2, $3, $4, $5, $6, $7 }' "$r" >>"$results"
        echo "incl $name $est $(json_field "$r" incl_rmse_deg)" >>"$results"
        ;;
      foot)
        "$evaluate" --traj "$t" --truth-foot "$truth" --json >"$r"
        echo "foot $name $est $(json_field "$r" mean_error_2d_m) $(json_field "$r" rows) $(json_field "$r" valid_rows) $(json_field "$r" aligned_at_s) $(json_field "$r" stance_recall) $(json_field "$r" stance_precision) $(json_field "$r" longest_without_still_s)" >>"$results"
        ;;
      loop)
        "$evaluate" --traj "$t" $truth --json >"$r" || true
        echo "loop $name $est $(json_field "$r" loop_m) $(json_field "$r" loop_horizontal_m)" >>"$results"
        ;;
    esac
  done
}

n=0
for gt in "$data"/broad/*_gt.csv; do
  [ -e "$gt" ] || continue
  name="$(basename "$gt" _gt.csv)"
  run_one "$name" "$data/broad/${name}_imu.csv" broad "$gt" "${cfg_args[@]}"
  n=$((n + 1))
done
for gt in "$data"/pyshoe/*_gt.csv; do
  [ -e "$gt" ] || continue
  name="$(basename "$gt" _gt.csv)"
  run_one "$name" "$data/pyshoe/${name}_imu.csv" foot "$gt" --config "$foot"
  n=$((n + 1))
done
if [ -f "$data/xio/short_walk_imu.csv" ]; then
  run_one xio_short_walk "$data/xio/short_walk_imu.csv" loop "--loop 0 13.4 35.7 40.2" --config "$foot"
  n=$((n + 1))
fi
/usr/bin/python3 "$root/scripts/lib/recordings_report.py" "$results" >"$out/report.md"
echo "recordings: $n evaluated, results in $results, tables in $out/report.md"
