#!/usr/bin/env bash
# Three hosts, one fleet (docs/scaling.md): three network namespaces joined by a veth bridge in a
# fourth, a Fast DDS discovery server on the bridge (no multicast needed), one imupos-service
# (fleet.enabled) in each, and three headsets of 100 devices each in a fifth namespace with the
# observer (fleet_probe). Checks, from the observer: every device served by exactly one member;
# a member stopped with SIGTERM hands its devices over (time and overlap measured); it rejoins
# and the shares settle again; a member killed with SIGKILL has its devices taken over within
# the lease. Needs root and ip netns: exits 77 (skipped) where namespaces cannot be made.
# Nothing is routed off the host: the namespaces have no link to the host's network, and every
# address is in 10.213.19.0/24. Everything made is removed on exit, also on failure.
# Figures go to stdout as the observer's lines (SETTLED, STEADY, TAKEOVER) and each host's UDP
# datagrams dropped by a full receive buffer (UDP_RCVBUF_DROPS; over time in udp.log);
# FLEET_FIGURES=FILE appends them to FILE too.
set -euo pipefail
: "${BUILD_DIR:?}" "${IMUPOS_SOURCE_DIR:?}" "${WORK_DIR:?}"

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || skip "needs root to create network namespaces (ip netns)"
command -v ip >/dev/null || skip "no ip command (iproute2)"
command -v fast-discovery-server >/dev/null ||
  skip "no fast-discovery-server (Debian fastdds-tools) for the discovery server"

work="$WORK_DIR/fleet"
rm -rf "$work"
mkdir -p "$work"
tag="imfl$$"
ns_br="$tag-br" ns_dev="$tag-dev"
members=(a b c)
made_ns=()
pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  exec 3>&- 2>/dev/null || true
  # Anything still running in a namespace made here is this test's.
  for ns in "${made_ns[@]}"; do
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
  done
  for ns in "${made_ns[@]}"; do ip netns del "$ns" 2>/dev/null || true; done
}
trap cleanup EXIT

if ! ip netns add "$ns_br" 2>/dev/null; then skip "cannot create a network namespace here"; fi
made_ns+=("$ns_br")
# One veth per namespace: eth0 inside, its peer on the bridge.
join() {  # $1 namespace, $2 host number
  ip netns add "$1" || return 1
  made_ns+=("$1")
  ip -n "$1" link set lo up &&
    ip -n "$ns_br" link add "p$2" type veth peer name eth0 netns "$1" &&
    ip -n "$ns_br" link set "p$2" master fbr0 up &&
    ip -n "$1" addr add "10.213.19.$2/24" dev eth0 &&
    ip -n "$1" link set eth0 up
}
make_net() {
  ip -n "$ns_br" link set lo up &&
    ip -n "$ns_br" link add fbr0 type bridge &&
    ip -n "$ns_br" addr add 10.213.19.254/24 dev fbr0 &&
    ip -n "$ns_br" link set fbr0 up || return 1
  local n=1 m
  for m in "${members[@]}"; do
    join "$tag-$m" "$n" || return 1
    n=$((n + 1))
  done
  join "$ns_dev" 10
}
make_net 2>"$work/net.log" ||
  skip "cannot make the veth bridge between namespaces here: $(tail -1 "$work/net.log")"

domain=42
server="10.213.19.254:11811"
# UDP only: separate hosts share no /dev/shm (network_udp), every participant a client of the
# discovery server.
# Starts a program in a namespace in the background: $1 namespace, $2 stdout, $3 stderr, then the
# command. A simple command, so that the pid in $spawned (and pids) is the program's own (ip netns
# exec and env exec it).
spawn() {
  local ns="$1" out="$2" err="$3"
  shift 3
  ip netns exec "$ns" env ROS_DISCOVERY_SERVER="$server" "$@" >"$out" 2>"$err" &
  spawned=$!
  pids+=($spawned)
}
spawn "$ns_br" "$work/discovery.log" "$work/discovery.log" \
  fast-discovery-server -i 0 -l 10.213.19.254 -p 11811

cat >"$work/fleet.yaml" <<YAML
service:
  max_devices: 400
  status_period_s: 0.2
  pose_rate_hz: 10
fleet:
  enabled: true
  name: test
YAML
declare -A member_pid
start_member() {  # $1 a|b|c
  spawn "$tag-$1" "$work/service-$1.out" "$work/service-$1.log.$2" \
    "$BUILD_DIR/service/app/imupos-service" --config "$work/fleet.yaml" \
    --domain "$domain" --dds-profile network_udp --service-id "fleet-$1"
  member_pid[$1]=$spawned
}
for m in "${members[@]}"; do start_member "$m" 1; done

# Each host's UDP datagrams dropped because its socket's receive buffer was full (the kernel's
# Udp RcvbufErrors), twice a second with the wall time, to udp.log: a member that falls behind
# its input shows here before it shows as devices unserved.
udp_drops() {  # $1 namespace
  ip netns exec "$1" awk '/^Udp:/ { if (++n == 2) print $6 }' /proc/net/snmp 2>/dev/null || echo "?"
}
(
  while :; do
    line="$(date -u +%H:%M:%S.%N | cut -c1-12)"
    for m in "${members[@]}"; do line="$line fleet-$m=$(udp_drops "$tag-$m")"; done
    echo "$line dev=$(udp_drops "$ns_dev")"
    sleep 0.5
  done
) >"$work/udp.log" 2>/dev/null &
pids+=($!)

mkfifo "$work/probe.in"
ip netns exec "$ns_dev" env ROS_DISCOVERY_SERVER="$server" \
  "$BUILD_DIR/tests/fleet/imupos_fleet_probe" --domain "$domain" --dds-profile network_udp \
  --devices 300 --window 1.5 <"$work/probe.in" >"$work/probe.out" 2>"$work/probe.log" &
pids+=($!)
exec 3>"$work/probe.in"
wait_line() {  # $1 pattern, $2 seconds: the observer's next answer
  for _ in $(seq $(($2 * 10))); do
    grep -q "$1" "$work/probe.out" 2>/dev/null && return 0
    sleep 0.1
  done
  fail "no '$1' from the observer in $2 s: $(tail -3 "$work/probe.out" "$work/probe.log")"
}
wait_line READY 20

# 300 devices at 50 readings/s of wall time (a 200 Hz simulation at a quarter of real time, so
# that the run lasts), 10 per message.
for h in 0 1 2; do
  spawn "$ns_dev" "$work/headset-$h.out" "$work/headset-$h.log" \
    "$BUILD_DIR/clients/imupos-headset" --domain "$domain" --dds-profile network_udp \
    --devices 100 --id-prefix "h$h-" --rate 200 --speed 0.25 --batch 10 --wait 60 \
    --scenario forward_back_1m
done

ask() {  # $1 command, $2 the line it answers with, $3 seconds
  local before
  before="$(grep -c "^$2" "$work/probe.out" || true)"
  [ -z "$1" ] || echo "$1" >&3
  for _ in $(seq $(($3 * 10))); do
    [ "$(grep -c "^$2" "$work/probe.out" || true)" -gt "$before" ] && {
      grep "^$2" "$work/probe.out" | tail -1
      return 0
    }
    sleep 0.1
  done
  fail "no $2 answer to '$1' in $3 s: $(tail -3 "$work/probe.out")"
}
ask "settle 60 3" "SETTLE" 65 | tee -a "$work/figures"
# What each host receives (bytes on its eth0 over 2 s): every member receives every reading (the
# headsets do not filter on their side: docs/scaling.md, "Writer-side filtering").
rx() { ip netns exec "$1" cat /sys/class/net/eth0/statistics/rx_bytes; }
declare -A rx0
for m in "${members[@]}"; do rx0[$m]="$(rx "$tag-$m")"; done
tx0="$(ip netns exec "$ns_dev" cat /sys/class/net/eth0/statistics/tx_bytes)"
ask "steady 3" "STEADY" 12 | tee -a "$work/figures"
traffic="TRAFFIC seconds_since_settle"
elapsed=4.5  # the steady answer: its 1.5 s window and 3 s
for m in "${members[@]}"; do
  traffic="$traffic fleet-$m:rx_kB_s=$(( ($(rx "$tag-$m") - rx0[$m]) * 2 / 9 / 1000 ))"
done
tx1="$(ip netns exec "$ns_dev" cat /sys/class/net/eth0/statistics/tx_bytes)"
echo "$traffic devices_host:tx_kB_s=$(( (tx1 - tx0) * 2 / 9 / 1000 ))" | tee -a "$work/figures"

# SIGTERM: the member announces it leaves, waits until the others count it out, then stops.
# The answer to a stop counts from when the observer reads it: before the signal.
ask_async() { echo "$1" >&3; sleep 0.05; }
ask_async "stop fleet-b 15"
kill -TERM "${member_pid[b]}"
ask "" "TAKEOVER" 20 | sed 's/^/SIGTERM /' | tee -a "$work/figures"
code=0
wait "${member_pid[b]}" || code=$?
[ "$code" -eq 0 ] || fail "fleet-b exited with $code after SIGTERM: $(tail -3 "$work/service-b.log.1")"
ask "steady 3" "STEADY" 12 | tee -a "$work/figures"

# It rejoins: the shares settle again (the others hand its buckets back, with the overlap).
start_member b 2
ask "settle 30 3" "SETTLE" 35 | sed 's/^/REJOIN /' | tee -a "$work/figures"
ask "steady 3" "STEADY" 12 | tee -a "$work/figures"

# SIGKILL: no word from the member; the others take over once its heartbeats are older than the
# lease (fleet.lease_s).
ask_async "stop fleet-c 15"
kill -KILL "${member_pid[c]}"
ask "" "TAKEOVER" 20 | sed 's/^/SIGKILL /' | tee -a "$work/figures"
ask "steady 3" "STEADY" 12 | tee -a "$work/figures"
ask "quit" "DONE" 10 | tee -a "$work/figures"
grep "^MEMBER" "$work/probe.out" | tee -a "$work/figures"

# The receive-buffer drops over the whole run, per host (udp.log has them over time).
drops="UDP_RCVBUF_DROPS"
for m in "${members[@]}"; do drops="$drops fleet-$m=$(udp_drops "$tag-$m")"; done
echo "$drops devices_host=$(udp_drops "$ns_dev")" | tee -a "$work/figures"

[ -n "${FLEET_FIGURES:-}" ] && cat "$work/figures" >>"$FLEET_FIGURES"
if grep -q "FAILED" "$work/figures"; then fail "a check failed: $(grep FAILED "$work/figures")"; fi
echo "PASS: 3 members in 3 namespaces, 300 devices, each served once; SIGTERM and SIGKILL taken over"
