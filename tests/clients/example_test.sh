#!/usr/bin/env bash
# The example client (clients/examples/pose_listener.cpp) receives poses of one device from
# imupos-service fed by imupos-headset, and exits 0 after the count it was asked for.
source "$(dirname "$0")/common.sh"
domain="$(pick_domain "$1")"
work="$WORK_DIR/example"
rm -rf "$work"
mkdir -p "$work"
"${service_cmd[@]}" --domain "$domain" >"$work/service.log" 2>&1 &
test_pids+=($!)
"$example_exe" headset-0 "$domain" "$qos_file" 50 "$imupos_dds_profile" >"$work/example.log" 2>&1 &
example_pid=$!
test_pids+=($example_pid)
sleep 2  # discovery: the example says nothing until it receives
"${headset_cmd[@]}" --domain "$domain" --scenario forward_1m --sensor stim300 --speed 1 \
  >"$work/headset.log" 2>&1 &
test_pids+=($!)
code=0
for _ in $(seq 300); do kill -0 "$example_pid" 2>/dev/null || break; sleep 0.1; done
wait "$example_pid" || code=$?
[ "$code" -eq 0 ] || fail "pose_listener exited with $code: $(tail -3 "$work/example.log")"
lines=$(grep -c '^headset-0 t ' "$work/example.log" || true)
[ "$lines" -eq 50 ] || fail "pose_listener printed $lines poses, not 50"
stop_all
check_shm "$domain"
echo "PASS: $(head -1 "$work/example.log")"
