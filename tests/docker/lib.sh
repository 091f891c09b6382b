# Shared by the tests/docker scripts (sourced). Every process a test starts goes through Start,
# and the EXIT trap stops them all (SIGTERM, then SIGKILL) and removes the test's work directory
# unless the test failed. The environment comes from tests/docker/CMakeLists.txt.
set -euo pipefail

: "${IMUPOS_SOURCE_DIR:?set by ctest}" "${IMUPOS_DOCKER_WORK:?set by ctest}"

# InOwnNetns "$0" "$@": a test that runs DDS programs with the container profiles (network,
# network_udp: every interface, multicast) calls this first. It runs the test again in a network
# namespace of its own holding only lo, so "every interface" is loopback and nothing the
# programs send can leave this host (the loopback guard counts such a process as contained). A
# test here stands for a container network, and this one is made by the test itself. Skips when
# namespaces cannot be made (not root).
InOwnNetns() {
  [ "${IMUPOS_IN_OWN_NETNS:-}" = 1 ] && return 0
  if ! unshare -n true 2>/dev/null; then
    echo "SKIP: cannot make a network namespace (unshare -n needs root): the container profiles are not run on this host's network"
    exit 77
  fi
  local script="$1"
  shift
  # lo, and a veth pair standing for a container's eth0 (Fast DDS's "every interface" leaves out
  # loopback where it can, and a discovery server listening on 0.0.0.0 needs one other).
  exec unshare -n -- bash -c 'ip link set lo up &&
      ip link add imupos-c0 type veth peer name imupos-c1 &&
      ip addr add 10.231.0.1/24 dev imupos-c0 && ip addr add 10.231.0.2/24 dev imupos-c1 &&
      ip link set imupos-c0 up && ip link set imupos-c1 up &&
      IMUPOS_IN_OWN_NETNS=1 exec bash "$@"' bash "$script" "$@"
}
docker_dir="$IMUPOS_SOURCE_DIR/docker"
compose_file="$docker_dir/compose.yaml"

test_name="${test_name:-$(basename "$0" .sh)}"
work="$IMUPOS_DOCKER_WORK/$test_name.$$"
rm -rf "$work"
mkdir -p "$work"
pids=()
failed=1

source "$IMUPOS_SOURCE_DIR/scripts/lib/dds.sh"
cleanup() {
  imupos_stop_pids "${pids[@]}"
  if [ "$failed" -eq 0 ]; then rm -rf "$work"; else echo "(logs kept in $work)"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() { echo "FAIL: $*" >&2; exit 1; }
pass() { failed=0; echo "PASS: $*"; exit 0; }
skip() { failed=0; echo "SKIP: $*"; exit 77; }

# Start LOG CMD ARGS...: runs CMD in the background, stdout+stderr to $work/LOG; sets $started.
Start() {
  local log="$1"
  shift
  "$@" >"$work/$log" 2>&1 &
  started=$!
  pids+=("$started")
}

# Stop PID: SIGTERM and wait; sets $stop_code to its exit code.
Stop() {
  local pid="$1"
  kill -TERM "$pid" 2>/dev/null || true
  stop_code=0
  wait "$pid" || stop_code=$?
}

# WaitExit PID SECONDS: waits for PID to end by itself; sets $exit_code (124: still running).
WaitExit() {
  local pid="$1" deadline=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null && [ "$SECONDS" -lt "$deadline" ]; do sleep 0.1; done
  if kill -0 "$pid" 2>/dev/null; then exit_code=124; return; fi
  exit_code=0
  wait "$pid" || exit_code=$?
}

# The image's layout as the compose checker needs it: what docker/Dockerfile puts where
# (docker.dockerfile_build_steps keeps these in step with its COPY lines), with the programs
# of /opt/imupos/bin taken from BIN_* (the build tree by default, an install tree otherwise).
ImageMaps() {
  local bin_service="$1" bin_headset="$2" bin_listen="$3" bin_replay="$4" config_dir="$5"
  printf '%s\n' \
    --map "/opt/imupos/bin/imupos-service=$bin_service" \
    --map "/opt/imupos/bin/imupos-headset=$bin_headset" \
    --map "/opt/imupos/bin/imupos-listen=$bin_listen" \
    --map "/opt/imupos/bin/imupos-replay=$bin_replay" \
    --map "/opt/imupos/bin/fast-discovery-server=${IMUPOS_BIN_DISCOVERY:-/usr/bin/fast-discovery-server}" \
    --map "/opt/imupos/bin/imupos-healthcheck=$docker_dir/healthcheck.sh" \
    --map "/opt/imupos/share/imupos/config=$config_dir" \
    --map "/etc/imupos/imupos.yaml=$docker_dir/config/imupos-container.yaml" \
    --path /opt/imupos/bin
}

# Commands FILE MAPS...: the compose checker's output for docker/compose.yaml into FILE.
Commands() {
  local out="$1"
  shift
  "$IMUPOS_COMPOSE_CHECK" --compose "$compose_file" "$@" >"$out" 2>"$out.err" \
    || { cat "$out.err" >&2; fail "docker/compose.yaml does not pass the compose checker"; }
}

# CommandOf FILE SERVICE: the mapped command of SERVICE as a bash array in $cmd.
CommandOf() {
  local line
  line="$(awk -F'\t' -v s="$2" '$1 == s && $2 == "command"' "$1")"
  [ -n "$line" ] || fail "compose.yaml has no command for service $2"
  IFS=$'\t' read -r -a cmd <<<"$line"
  cmd=("${cmd[@]:3}")
}

# EnvOf FILE SERVICE KEY: the raw value (before interpolation) of KEY in SERVICE's environment.
EnvOf() {
  awk -F'\t' -v s="$2" -v k="$3" '$1 == s && $2 == "env" && index($4, k "=") == 1 {
    print substr($4, length(k) + 2) }' "$1"
}

# A free UDP port on this host (bind and release), for a discovery server of our own.
FreeUdpPort() {
  local port
  for _ in $(seq 50); do
    port=$((20000 + RANDOM % 20000))
    if ! awk -v p="$(printf '%04X' "$port")" 'NR > 1 { split($2, a, ":"); if (a[2] == p) f = 1 }
                                             END { exit f ? 0 : 1 }' /proc/net/udp /proc/net/udp6; then
      echo "$port"
      return
    fi
  done
  fail "no free UDP port found"
}

# ServiceConfigForHost CONFIG_IN_CONTAINER_MAPPED OUT: the service's effective configuration
# (imupos-service --print-config) with the QoS file path of the container mapped to this host.
# Args: MAPPED_CONFIG OUT SERVICE_BIN MAPS...
ServiceConfigForHost() {
  local config="$1" out="$2" service_bin="$3"
  shift 3
  local qos host_qos
  "$service_bin" --config "$config" --print-config >"$out.orig" 2>"$out.err" \
    || { cat "$out.err" >&2; fail "imupos-service --print-config rejects $config"; }
  qos="$(sed -n 's/^  qos_profile_file: *\([^ #]*\).*/\1/p' "$out.orig" | tr -d '"')"
  [ -n "$qos" ] || fail "the container configuration names no service.qos_profile_file"
  host_qos="$("$IMUPOS_COMPOSE_CHECK" --compose "$compose_file" "$@" --resolve "service:$qos")" \
    || fail "service.qos_profile_file $qos is not in the image or a mount"
  [ -f "$host_qos" ] || fail "service.qos_profile_file $qos -> $host_qos does not exist"
  sed "s|^  qos_profile_file: .*|  qos_profile_file: \"$host_qos\"|" "$out.orig" >"$out"
  container_qos="$qos"
  host_qos_file="$host_qos"
}
