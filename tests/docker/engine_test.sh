#!/usr/bin/env bash
# docker.engine_demo (label docker-engine): the image and the compose demo on a real Docker
# engine, as a user runs them. Builds docker/Dockerfile, then brings docker/compose.yaml up
# three times, with Compose v1 (Debian 12's docker-compose) or else v2 (docker compose):
#   plain       multicast discovery on the compose network
#   discovery   the discovery profile: a Fast DDS discovery server, every participant its client
#   secure      docker/compose.secure.yaml over it: DDS Security with keys scripts/security.sh
#               makes here (the service, one device identity for the headset, one pose client)
# and checks each time that the listener shows poses of every simulated device (headset-0 and
# headset-1), that the service turns healthy, runs as the non-root user 10001 (PID 1 too) and can
# read its mounted configuration and QoS file; then that `docker stop` ends the service cleanly
# (exit 0, "stopped cleanly" in its log). Everything is torn down at the end, pass or fail; the
# image is kept (tag $IMUPOS_ENGINE_IMAGE), so the next run reuses its package layer.
# The compose network is the demo's own bridge, made by this test (an internal network would do
# better, but Docker drops multicast on one, so the plain demo could not discover). The loopback
# guard counts the containers' imupos processes as contained; this test checks that nothing was
# routed off the host instead: the packet count of Docker's MASQUERADE rule for the compose
# network's subnet (every packet a container sends beyond the host passes it) must stay 0.
#
#   IMUPOS_ENGINE_IMAGE        the image tag built and run (default imupos:engine-test)
#   IMUPOS_ENGINE_REUSE_IMAGE  1: run that image as it is, without building (for work on this
#                              test only: the image may be older than the checkout)
# Skips, saying why, when no engine answers or the base image is missing: scripts/docker-engine.sh
# sets both up on a Debian 12 machine.
test_name=engine
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# Debian's client (/usr/bin/docker, of the engine's version, BuildKit built in) before any other
# on PATH: a newer client without its buildx plugin cannot build with BuildKit.
docker_bin="$(command -v /usr/bin/docker || command -v docker || true)"
docker() { "$docker_bin" "$@"; }
[ -n "$docker_bin" ] || skip "no docker client (scripts/docker-engine.sh installs Debian's docker.io)"
docker info >/dev/null 2>&1 || skip "no Docker engine answers (scripts/docker-engine.sh starts one)"
if command -v docker-compose >/dev/null 2>&1; then
  compose=(docker-compose)
elif "$docker_bin" compose version >/dev/null 2>&1; then
  compose=("$docker_bin" compose)
else
  skip "neither docker-compose (v1) nor docker compose (v2) is installed (scripts/docker-engine.sh installs v1)"
fi
docker image inspect debian:bookworm >/dev/null 2>&1 \
  || skip "the engine has no debian:bookworm base image (scripts/docker-engine.sh imports one made with debootstrap)"
echo "engine: $(docker version --format '{{.Server.Version}}'), compose: ${compose[*]} $("${compose[@]}" version --short 2>/dev/null || true)"

image="${IMUPOS_ENGINE_IMAGE:-imupos:engine-test}"
project="imupos-engine-$$"
export IMUPOS_IMAGE="$image"
C() { "${compose[@]}" -p "$project" -f "$compose_file" "$@"; }
down() { C --profile discovery down --remove-orphans --timeout 15 >>"$work/down.log" 2>&1 || true; }
trap 'down; cleanup' EXIT

# The image, as docs/docker.md builds it (BuildKit, which reads docker/Dockerfile.dockerignore).
start=$SECONDS
if [ "${IMUPOS_ENGINE_REUSE_IMAGE:-}" = 1 ] && docker image inspect "$image" >/dev/null 2>&1; then
  echo "image $image reused as it is (IMUPOS_ENGINE_REUSE_IMAGE=1)"
elif ! DOCKER_BUILDKIT=1 docker build -f "$docker_dir/Dockerfile" -t "$image" "$IMUPOS_SOURCE_DIR" \
     >"$work/build.log" 2>&1; then
  tail -n 40 "$work/build.log"
  fail "docker build failed"
fi
[ "${IMUPOS_ENGINE_REUSE_IMAGE:-}" = 1 ] || echo "image $image built in $((SECONDS - start)) s ($(docker image inspect -f '{{.Size}}' "$image") bytes)"

# WaitFor SECONDS DESCRIPTION COMMAND...: polls COMMAND every second until it succeeds.
WaitFor() {
  local limit="$1" what="$2"
  shift 2
  local t0=$SECONDS
  until "$@" >/dev/null 2>&1; do
    [ $((SECONDS - t0)) -lt "$limit" ] || return 1
    sleep 1
  done
  echo "  $what after $((SECONDS - t0)) s"
}
Health() { docker inspect -f '{{.State.Health.Status}}' "$1"; }
IsHealthy() { [ "$(Health "$1")" = healthy ]; }
ListenShows() { docker logs "$1" 2>&1 | grep -q "^\[.*\] $2 "; }
# Packets Docker's NAT sent off the host from SUBNET (its MASQUERADE rule's count), or "" when
# this engine manages no iptables rules.
NatPackets() {
  command -v iptables >/dev/null 2>&1 || return 0
  iptables -t nat -L POSTROUTING -v -n -x 2>/dev/null |
    awk -v s="$1" '$3 == "MASQUERADE" && $8 == s { n += $1; found = 1 } END { if (found) print n }'
}
Logs() { C logs --no-color >"$work/$1.compose.log" 2>&1 || true; tail -n 60 "$work/$1.compose.log"; }

Run() {  # NAME [compose args before up]...
  local name="$1"
  shift
  echo "== $name: ${compose[*]} -p $project -f docker/compose.yaml $* up -d"
  C "$@" up -d >"$work/$name.up.log" 2>&1 || { cat "$work/$name.up.log"; fail "$name: up failed"; }
  local service listen subnet
  subnet="$(docker network inspect -f '{{range .IPAM.Config}}{{.Subnet}}{{end}}' "${project}_default")"
  service="$(C ps -q service)"
  listen="$(C ps -q listen)"
  [ -n "$service" ] && [ -n "$listen" ] || { Logs "$name"; fail "$name: no service or listen container"; }
  WaitFor 120 "service healthy" IsHealthy "$service" \
    || { Logs "$name"; fail "$name: the service is $(Health "$service") after 120 s"; }
  for d in headset-0 headset-1; do
    WaitFor 180 "the listener shows $d" ListenShows "$listen" "$d" \
      || { Logs "$name"; fail "$name: the listener never showed $d"; }
  done
  docker logs "$listen" 2>&1 | grep "^\[.*\] headset-" | tail -n 2 | sed 's/^/  listen: /'
  if [ "$name" = discovery ]; then
    [ "$(docker inspect -f '{{.State.Running}}' "$(C ps -q discovery)")" = true ] \
      || fail "discovery: the discovery server is not running"
    docker exec "$service" sh -c 'test "$ROS_DISCOVERY_SERVER" = discovery:11811' \
      || fail "discovery: the service is not a client of the discovery server"
    echo "  the service is a client of discovery:11811"
  fi

  # The user and the mounts.
  local uid pid1_uid
  uid="$(docker exec "$service" id -u)"
  pid1_uid="$(docker exec "$service" awk '/^Uid:/ {print $2}' /proc/1/status)"
  [ "$uid" = 10001 ] && [ "$pid1_uid" = 10001 ] \
    || fail "$name: the service runs as uid $uid (PID 1: $pid1_uid), not the image's user 10001"
  [ "$(docker exec "$service" cat /proc/1/comm)" = imupos-service ] \
    || fail "$name: PID 1 is not imupos-service"
  docker exec "$service" sh -c 'test -r /etc/imupos/imupos.yaml &&
      test -r /opt/imupos/share/imupos/config/imupos_qos.xml' \
    || fail "$name: the mounted configuration or QoS file is not readable by the service's user"
  echo "  service: PID 1 imupos-service, uid 10001, mounts readable"

  docker logs "$service" >"$work/$name.service.log" 2>&1 || true
  # docker stop: SIGTERM, a clean stop well inside the grace period.
  local t0=$SECONDS
  docker stop -t 20 "$service" >/dev/null
  local code
  code="$(docker inspect -f '{{.State.ExitCode}}' "$service")"
  [ "$code" = 0 ] || { docker logs "$service" 2>&1 | tail -n 20; fail "$name: the service exited $code on docker stop"; }
  docker logs "$service" 2>&1 | grep -q "stopped cleanly" \
    || { docker logs "$service" 2>&1 | tail -n 20; fail "$name: no 'stopped cleanly' in the service's log"; }
  echo "  docker stop: exit 0, stopped cleanly, in $((SECONDS - t0)) s"
  local nat
  nat="$(NatPackets "$subnet")"
  if [ -z "$nat" ]; then
    echo "  (no MASQUERADE rule for $subnet: this engine manages no iptables rules; not checked)"
  else
    [ "$nat" = 0 ] || fail "$name: $nat packets of the compose network ($subnet) were routed off the host"
    echo "  packets routed off the host from the compose network $subnet: 0"
  fi
  down
}

IMUPOS_DISCOVERY_SERVER="" Run plain
IMUPOS_DISCOVERY_SERVER=discovery:11811 Run discovery --profile discovery

# The secured demo (docker/compose.secure.yaml over compose.yaml, docs/security.md): keys made
# here by scripts/security.sh, each container's own identity readable by the image's user. The
# one headset container sends two devices: its identity device-0 is bound to both ids.
"$IMUPOS_SOURCE_DIR/scripts/security.sh" --out "$work/security" \
  --device-ids headset-0+headset-1 --clients 1 \
  >"$work/security.log" 2>&1 || { cat "$work/security.log"; fail "scripts/security.sh failed"; }
chown -R 10001:10001 "$work/security/service" "$work/security/device-0" "$work/security/client-0"
IMUPOS_DISCOVERY_SERVER="" IMUPOS_SECURITY_DIR="$work/security" \
  Run secure -f "$docker_dir/compose.secure.yaml"
grep -q "DDS Security on" "$work/secure.service.log" \
  || fail "secure: the service did not say DDS Security is on"
echo "  the service ran with DDS Security on"
pass "the image builds and the compose demo runs on a real engine: plain, with a discovery server, and secured"
