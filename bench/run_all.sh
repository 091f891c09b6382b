#!/usr/bin/env bash
# Runs every imupos benchmark and prints each one's RESULT line (docs/performance.md).
#
#   bench/run_all.sh [--smoke] [--build DIR] [--out FILE]
#
#   --smoke      seconds instead of minutes (what CI runs); figures are not meaningful
#   --build DIR  the build tree (default: build-bench, else build, next to this repository)
#   --out FILE   also collect the RESULT lines there (default: DIR/bench/results[-smoke].jsonl)
#
# Full mode takes about 14 minutes on a 2-core VM; run it when the machine is quiet (the load
# average is printed before and after) and compare only the ratios within one run.
# Every participant runs the DDS profile IMUPOS_DDS_PROFILE (default loopback: nothing leaves
# this host; the benchmarks' "udp" variants use its UDP-only twin).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
source "$root/scripts/lib/dds.sh"
export IMUPOS_DDS_PROFILE="$imupos_dds_profile"
smoke=""
build=""
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --smoke) smoke="--smoke"; shift ;;
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "usage: $0 [--smoke] [--build DIR] [--out FILE]" >&2; exit 2 ;;
  esac
done
if [[ -z "$build" ]]; then
  if [[ -d "$root/build-bench/bench" ]]; then build="$root/build-bench"; else build="$root/build"; fi
fi
bin="$build/bench"
for exe in imupos-estimator-bench imupos-bench-latency imupos-bench-scaling imupos-bench-relay; do
  if [[ ! -x "$bin/$exe" ]]; then
    echo "run_all.sh: $bin/$exe not built (cmake --build $build)" >&2
    exit 2
  fi
done
[[ -n "$out" ]] || out="$bin/results${smoke:+-smoke}.jsonl"
work="$bin/work/run_all${smoke:+-smoke}"
mkdir -p "$work"
: > "$out"

echo "machine: nproc=$(nproc) cpu=\"$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')\""
echo "DDS profile: $IMUPOS_DDS_PROFILE"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s)
failed=0

run() {
  local name="$1"; shift
  echo "=== $name: $*"
  local log="$work/$name.log"
  if "$@" 2>&1 | tee "$log"; then :; else
    echo "run_all.sh: $name exited with an error" >&2
    failed=1
  fi
  if grep -q '^RESULT {' "$log"; then
    grep '^RESULT {' "$log" | tail -1 | sed 's/^RESULT //' >> "$out"
  else
    echo "run_all.sh: $name printed no RESULT line" >&2
    failed=1
  fi
}

run estimator "$bin/imupos-estimator-bench" $smoke
for transport in shm udp; do
  for rate in 1000 max; do
    run "latency_${transport}_${rate}" "$bin/imupos-bench-latency" $smoke --transport "$transport" \
      --rate "$rate" --step-on-receive --work "$work/latency_${transport}_${rate}"
  done
done
run scaling_relay "$bin/imupos-bench-scaling" $smoke --relay --work "$work/scaling_relay"
run scaling_relay_handoff "$bin/imupos-bench-scaling" $smoke --relay-handoff \
  --work "$work/scaling_relay_handoff"
run scaling_single "$bin/imupos-bench-scaling" $smoke --work "$work/scaling_single"
run scaling_batch10 "$bin/imupos-bench-scaling" $smoke --batch 10 --work "$work/scaling_batch10"
run scaling_batch10_pose100 "$bin/imupos-bench-scaling" $smoke --batch 10 --pose-rate 100 \
  --work "$work/scaling_batch10_pose100"
run scaling_batch10_pose_batch "$bin/imupos-bench-scaling" $smoke --batch 10 --pose-batch \
  --work "$work/scaling_batch10_pose_batch"

# Stale shared-memory files of our domains would be a bug in the shutdown path: each benchmark
# checks its own domains (shm_files_left in its RESULT line).
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "elapsed: $(( $(date +%s) - start )) s; results in $out"
summary="{\"bench\":\"run_all\",\"smoke\":$([[ -n "$smoke" ]] && echo true || echo false),\"runs\":$(wc -l < "$out"),\"failed\":$([[ $failed -eq 0 ]] && echo false || echo true),\"elapsed_s\":$(( $(date +%s) - start )),\"results\":\"$out\"}"
echo "RESULT $summary"
exit $failed
