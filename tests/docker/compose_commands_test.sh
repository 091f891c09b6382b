#!/usr/bin/env bash
# docker.compose_config (and, against an install tree, part of docker.build_in_image):
# docker/compose.yaml parses (yaml-cpp, tests/docker/compose_check.cpp) and passes the checker's
# rules, and every command and health check in it is accepted by the program it runs:
#   imupos-service   --print-config with the same arguments exits 0; its QoS file exists
#   imupos-headset   run with the same arguments on an empty domain and --wait 0: it gets past
#                    the command line, the QoS file and the participant (exit 1: no reader)
#   imupos-listen    run with the same arguments on an empty domain and --duration 0.5: exit 0
#   fast-discovery-server  every option is in its --help; it starts with them (port replaced)
#   imupos-healthcheck     valid sh; the heartbeat file it reads (its argument, or its default
#                          /tmp/imupos-heartbeat) is the service's health.heartbeat_file
# and the services agree: one domain, one QoS file, one DDS profile, one ROS_DISCOVERY_SERVER
# setting. Run in a network namespace of its own (the profiles are the containers').
#
#   compose_commands_test.sh build-tree DOMAIN
#   compose_commands_test.sh install PREFIX DOMAIN    (the binaries of an install tree)
test_name="compose_commands_${1:-}"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
InOwnNetns "$0" "$@"

mode="${1:?build-tree or install}"
if [ "$mode" = install ]; then
  prefix="${2:?install PREFIX}"
  domain="${3:?DOMAIN}"
  bin_service="$prefix/bin/imupos-service"
  bin_headset="$prefix/bin/imupos-headset"
  bin_listen="$prefix/bin/imupos-listen"
  bin_replay="$prefix/bin/imupos-replay"
  config_dir="$prefix/share/imupos/config"
else
  domain="${2:?DOMAIN}"
  bin_service="$IMUPOS_BIN_SERVICE"
  bin_headset="$IMUPOS_BIN_HEADSET"
  bin_listen="$IMUPOS_BIN_LISTEN"
  bin_replay="$IMUPOS_BIN_REPLAY"
  config_dir="$IMUPOS_SOURCE_DIR/config"
fi
[ -n "${IMUPOS_BIN_DISCOVERY:-}" ] || fail "fast-discovery-server not found (fastdds-tools, scripts/setup.sh)"
mapfile -t maps < <(ImageMaps "$bin_service" "$bin_headset" "$bin_listen" "$bin_replay" "$config_dir")
Commands "$work/commands" "${maps[@]}"
echo "compose checker: docker/compose.yaml is valid; its commands, with paths on this host:"
sed 's/^/  /' "$work/commands"

# FlagsInHelp HELP_TEXT ARGS...: every --flag (or -x) in ARGS is documented in HELP_TEXT.
FlagsInHelp() {
  local help="$1" a
  shift
  for a in "$@"; do
    case "$a" in
      --*|-[a-z]) grep -q -e "$a\b" <<<"$help" || fail "$(basename "$program"): option $a is not in its --help" ;;
    esac
  done
}
# ValueOf FLAG ARGS...: the value after FLAG (the last one), or empty.
ValueOf() {
  local flag="$1" v="" prev=""
  shift
  for a in "$@"; do
    [ "$prev" = "$flag" ] && v="$a"
    prev="$a"
  done
  echo "$v"
}

domains=()
qos_files=()
dds_profiles=()
seen=()
while IFS=$'\t' read -r -a f; do
  service="${f[0]}" kind="${f[1]}"
  [ "$kind" = env ] && continue
  program="${f[3]}"
  args=("${f[@]:4}")
  name="$(basename "$program")"
  [ "$name" = healthcheck.sh ] && name=imupos-healthcheck
  echo "-- $service ($kind): $name ${args[*]}"
  seen+=("$service:$name")
  case "$name" in
    imupos-service)
      FlagsInHelp "$("$program" --help)" "${args[@]}"
      "$program" "${args[@]}" --print-config >"$work/$service.print" 2>&1 \
        || { cat "$work/$service.print"; fail "imupos-service rejects the compose arguments"; }
      ServiceConfigForHost "$(ValueOf --config "${args[@]}")" "$work/$service.yaml" "$program" "${maps[@]}"
      echo "   accepted (--print-config); QoS $container_qos -> $host_qos_file"
      domains+=("$(ValueOf --domain "${args[@]}")")
      qos_files+=("$host_qos_file")
      dds_profiles+=("$(sed -n 's/^  dds_profile: *"\{0,1\}\([a-z0-9_]*\).*/\1/p' "$work/$service.print")")
      service_heartbeat="$(sed -n 's/^  heartbeat_file: *"\{0,1\}\([^" ]*\).*/\1/p' "$work/$service.print")"
      ;;
    imupos-headset)
      FlagsInHelp "$("$program" --help)" "${args[@]}"
      code=0
      "$program" "${args[@]}" --domain "$domain" --wait 0 >"$work/$service.out" 2>"$work/$service.err" || code=$?
      if [ "$code" -ne 1 ] || ! grep -q "waiting up to" "$work/$service.err"; then
        cat "$work/$service.err"
        fail "imupos-headset with the compose arguments: exit $code (1 after waiting for a reader expected)"
      fi
      echo "   accepted (reached the wait for a reader, exit 1 on an empty domain as expected)"
      domains+=("$(ValueOf --domain "${args[@]}")")
      qos_files+=("$(ValueOf --qos "${args[@]}")")
      dds_profiles+=("$(ValueOf --dds-profile "${args[@]}")")
      ;;
    imupos-listen)
      FlagsInHelp "$("$program" --help)" "${args[@]}"
      code=0
      "$program" "${args[@]}" --domain "$domain" --duration 0.5 >"$work/$service.out" 2>"$work/$service.err" || code=$?
      [ "$code" -eq 0 ] || { cat "$work/$service.err"; fail "imupos-listen with the compose arguments: exit $code"; }
      echo "   accepted (ran 0.5 s on an empty domain, exit 0)"
      domains+=("$(ValueOf --domain "${args[@]}")")
      qos_files+=("$(ValueOf --qos "${args[@]}")")
      dds_profiles+=("$(ValueOf --dds-profile "${args[@]}")")
      ;;
    fast-discovery-server)
      FlagsInHelp "$("$program" --help 2>&1)" "${args[@]}"
      port="$(FreeUdpPort)"
      run=()
      prev=""
      # The port replaced by a free one, and the server's compose name (resolved by the compose
      # network's DNS) by localhost: the name must be the service's own.
      for a in "${args[@]}"; do
        if [ "$prev" = -p ]; then
          run+=("$port")
        elif [ "$prev" = -l ]; then
          [ "$a" = "$service" ] || fail "$service listens on '$a', not on its own compose name"
          run+=(localhost)
        else
          run+=("$a")
        fi
        prev="$a"
      done
      Start "$service.log" "$program" "${run[@]}"
      for _ in $(seq 50); do grep -q "Server is running" "$work/$service.log" && break; sleep 0.1; done
      grep -q "Server is running" "$work/$service.log" || { cat "$work/$service.log"; fail "the discovery server did not start"; }
      kill -0 "$started" 2>/dev/null || fail "the discovery server exited"
      Stop "$started"
      echo "   accepted (started with the compose options, port $port instead of $(ValueOf -p "${args[@]}"))"
      ;;
    imupos-healthcheck)
      sh -n "$program" || fail "the health check script is not valid sh"
      [ "$kind" = healthcheck ] || fail "$service runs the health check script as its command"
      health_file=/tmp/imupos-heartbeat
      for a in "${args[@]}"; do [ "$a" = --ready ] || health_file="$a"; done
      echo "   valid sh, reads the heartbeat $health_file"
      ;;
    *)
      fail "service $service runs $program, which no check here knows"
      ;;
  esac
done <"$work/commands"

for required in service:imupos-service service:imupos-healthcheck headset:imupos-headset \
                listen:imupos-listen discovery:fast-discovery-server; do
  printf '%s\n' "${seen[@]}" | grep -qx "$required" || fail "compose.yaml lacks $required"
done
[ "$(printf '%s\n' "${domains[@]}" | sort -u | wc -l)" -eq 1 ] \
  || fail "the services use different domains: ${domains[*]}"
[ -n "${service_heartbeat:-}" ] && [ "$health_file" = "$service_heartbeat" ] \
  || fail "the health check reads $health_file, the service writes health.heartbeat_file '${service_heartbeat:-}'"
[ "$(printf '%s\n' "${qos_files[@]}" | sort -u | wc -l)" -eq 1 ] \
  || fail "the participants use different QoS files: ${qos_files[*]}"
[ "${#dds_profiles[@]}" -eq 3 ] && [ -n "${dds_profiles[0]}" ] \
  && [ "$(printf '%s\n' "${dds_profiles[@]}" | sort -u | wc -l)" -eq 1 ] \
  || fail "the participants use different DDS profiles: '${dds_profiles[*]}'"
for s in service headset listen; do
  v="$(EnvOf "$work/commands" "$s" ROS_DISCOVERY_SERVER)"
  [ "$v" = '${IMUPOS_DISCOVERY_SERVER:-}' ] \
    || fail "service $s: ROS_DISCOVERY_SERVER is '$v', not \${IMUPOS_DISCOVERY_SERVER:-} like the others"
done
pass "compose.yaml: every file, binary, option and configuration it names exists and is accepted (domain ${domains[0]}, QoS ${qos_files[0]}, DDS profile ${dds_profiles[0]})"
