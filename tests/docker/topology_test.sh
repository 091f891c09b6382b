#!/usr/bin/env bash
# The compose topology on loopback: imupos-service, imupos-headset and imupos-listen as separate
# processes, with the commands of docker/compose.yaml (taken from it by the compose checker,
# container paths mapped to this host), on a DDS domain of this test's own, in a network namespace
# of its own (only lo: the container profiles' "every interface"). Appended to them:
# --domain (all), --speed 4 (headset: 17 s of data in about 4 s), --csv,
# --until-idle and --duration (listen: to count what arrived and end by itself).
#
#   topology_test.sh udp DOMAIN        simple discovery (multicast), ROS_DISCOVERY_SERVER empty
#                                      as compose sets it by default. Also: none of the three
#                                      maps a Fast DDS shared-memory segment (the container
#                                      profile is UDP only), and the same probe sees the
#                                      segments with the shipped default profile (the control).
#   topology_test.sh discovery DOMAIN  compose's discovery profile: fast-discovery-server with
#                                      compose's options (another port), every participant its
#                                      client through ROS_DISCOVERY_SERVER=localhost:PORT (a host
#                                      name, as discovery:11811 is in compose). First without
#                                      the server: nothing may match; then with it: data flows.
mode="${1:?udp or discovery}"
domain="${2:?DOMAIN}"
test_name="topology_${mode}"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
InOwnNetns "$0" "$@"

mapfile -t maps < <(ImageMaps "$IMUPOS_BIN_SERVICE" "$IMUPOS_BIN_HEADSET" "$IMUPOS_BIN_LISTEN" \
                              "$IMUPOS_BIN_REPLAY" "$IMUPOS_SOURCE_DIR/config")
Commands "$work/commands" "${maps[@]}"

# The service: compose's command with its configuration made usable here (the QoS path mapped).
CommandOf "$work/commands" service
service_cmd=("${cmd[@]}")
for i in "${!service_cmd[@]}"; do
  if [ "${service_cmd[$i]}" = --config ]; then
    ServiceConfigForHost "${service_cmd[$((i + 1))]}" "$work/service.yaml" "${service_cmd[0]}" "${maps[@]}"
    service_cmd[$((i + 1))]="$work/service.yaml"
  fi
done
[ -n "${host_qos_file:-}" ] || fail "the compose service command has no --config"
echo "container QoS profile: $container_qos (here $host_qos_file)"
CommandOf "$work/commands" headset
headset_cmd=("${cmd[@]}" --domain "$domain" --speed 4)
CommandOf "$work/commands" listen
csv="$work/poses.csv"
listen_cmd=("${cmd[@]}" --domain "$domain" --csv "$csv" --until-idle 3 --duration 90)

# ROS_DISCOVERY_SERVER as compose interpolates ${IMUPOS_DISCOVERY_SERVER:-}.
[ "$(EnvOf "$work/commands" service ROS_DISCOVERY_SERVER)" = '${IMUPOS_DISCOVERY_SERVER:-}' ] \
  || fail "compose.yaml's service does not take ROS_DISCOVERY_SERVER from IMUPOS_DISCOVERY_SERVER"
if [ "$mode" = discovery ]; then
  CommandOf "$work/commands" discovery
  port="$(FreeUdpPort)"
  discovery_cmd=()
  prev=""
  # -p: a free port of this host; -l: compose's "discovery" is the server's own name on the
  # compose network (its DNS resolves it there), here localhost, which the clients use too.
  for a in "${cmd[@]}"; do
    if [ "$prev" = -p ]; then
      discovery_cmd+=("$port")
    elif [ "$prev" = -l ]; then
      [ "$a" = discovery ] || fail "compose's discovery server listens on '$a', not on its compose name"
      discovery_cmd+=(localhost)
    else
      discovery_cmd+=("$a")
    fi
    prev="$a"
  done
  export ROS_DISCOVERY_SERVER="localhost:$port"
else
  export ROS_DISCOVERY_SERVER=""
fi
unset FASTRTPS_DEFAULT_PROFILES_FILE
echo "ROS_DISCOVERY_SERVER='$ROS_DISCOVERY_SERVER', domain $domain"

ShmMaps() { grep -c '/dev/shm/' "/proc/$1/maps" 2>/dev/null || true; }

echo "service: ${service_cmd[*]} --domain $domain"
Start service.log "${service_cmd[@]}" --domain "$domain"
service_pid=$started
echo "listen:  ${listen_cmd[*]}"
Start listen.log "${listen_cmd[@]}"
listen_pid=$started
sleep 1
echo "headset: ${headset_cmd[*]}"
Start headset.log "${headset_cmd[@]}"
headset_pid=$started

if [ "$mode" = discovery ]; then
  sleep 4
  for p in "$service_pid" "$listen_pid" "$headset_pid"; do
    kill -0 "$p" 2>/dev/null || { cat "$work"/*.log; fail "a participant exited before the server started"; }
  done
  if grep -q "matched a writer" "$work/listen.log" || [ -s "$csv" ]; then
    fail "data matched without the discovery server: the participants are not its clients"
  fi
  echo "without the server for 4 s: nothing matched (as it must be for clients of a server)"
  echo "discovery: ${discovery_cmd[*]}"
  Start discovery.log "${discovery_cmd[@]}"
  discovery_pid=$started
fi

# While the headset sends: where the data goes.
for _ in $(seq 100); do grep -q "matched a writer" "$work/listen.log" && break; sleep 0.1; done
sleep 1
shm="service $(ShmMaps "$service_pid"), headset $(ShmMaps "$headset_pid"), listen $(ShmMaps "$listen_pid")"
echo "shared-memory mappings during the run: $shm"

WaitExit "$headset_pid" 90
[ "$exit_code" -eq 0 ] || { cat "$work/headset.log"; fail "imupos-headset exit $exit_code (0: everything sent and acknowledged)"; }
WaitExit "$listen_pid" 60
[ "$exit_code" -eq 0 ] || { cat "$work/listen.log"; fail "imupos-listen exit $exit_code"; }
kill -0 "$service_pid" 2>/dev/null || { cat "$work/service.log"; fail "imupos-service died"; }
Stop "$service_pid"
[ "$stop_code" -eq 0 ] || { cat "$work/service.log"; fail "imupos-service stopped with exit $stop_code"; }
if [ "$mode" = discovery ]; then
  kill -0 "$discovery_pid" 2>/dev/null || fail "the discovery server died"
  Stop "$discovery_pid"
fi

grep "sent .* readings" "$work/headset.log" || fail "imupos-headset printed no summary"
rows=$(($(wc -l <"$csv") - 1))
for d in headset-0 headset-1; do
  grep -q "^\[.*\] $d " "$work/listen.log" || { cat "$work/listen.log"; fail "imupos-listen never showed $d"; }
done
[ "$rows" -ge 1000 ] || { cat "$work/listen.log"; fail "only $rows poses of the CSV device arrived"; }
echo "imupos-listen: both devices shown, $rows poses of the first one in its CSV"
if [ "$mode" = udp ]; then
  [ "$shm" = "service 0, headset 0, listen 0" ] \
    || fail "a participant mapped shared memory with the container profile: $shm"

  # The control: the same probe does see shared memory with the default DDS profile (network).
  Start control-service.log "${service_cmd[0]}" --config "$work/service.yaml" --domain "$domain" \
    --dds-profile network
  control_service=$started
  sleep 1
  Start control-headset.log "$IMUPOS_BIN_HEADSET" --domain "$domain" --dds-profile network --wait 20
  control_headset=$started
  for _ in $(seq 100); do grep -q "sending" "$work/control-headset.log" && break; sleep 0.1; done
  sleep 1
  control="service $(ShmMaps "$control_service"), headset $(ShmMaps "$control_headset")"
  Stop "$control_headset"
  Stop "$control_service"
  echo "control, shipped default profile: shared-memory mappings $control"
  case "$control" in
    "service 0"* | *"headset 0") fail "the probe saw no shared memory with the default profile either: it proves nothing" ;;
  esac
  pass "container profile over UDP only: service, headset and listen exchanged data on loopback"
fi
pass "discovery server: participants matched only through it, and data flowed"
