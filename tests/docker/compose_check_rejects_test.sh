#!/usr/bin/env bash
# docker.compose_checker_rejects: the compose checker is only worth its pass if it fails on the
# mistakes it is there for. Each case breaks one thing in a copy of docker/compose.yaml (kept
# beside it, so relative paths mean the same) and must be rejected.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
mapfile -t maps < <(ImageMaps "$IMUPOS_BIN_SERVICE" "$IMUPOS_BIN_HEADSET" "$IMUPOS_BIN_LISTEN" \
                              "$IMUPOS_BIN_REPLAY" "$IMUPOS_SOURCE_DIR/config")
copy="$docker_dir/.compose-check-$$.yaml"
trap 'rm -f "$copy"; cleanup' EXIT

"$IMUPOS_COMPOSE_CHECK" --compose "$compose_file" "${maps[@]}" >/dev/null \
  || fail "the unchanged compose.yaml is rejected"
Reject() {  # DESCRIPTION SED_EXPRESSION [TEXT THE ERROR MUST HOLD]
  sed "$2" "$compose_file" >"$copy"
  cmp -s "$copy" "$compose_file" && fail "case '$1': the edit changed nothing"
  if "$IMUPOS_COMPOSE_CHECK" --compose "$copy" "${maps[@]}" >/dev/null 2>"$work/err"; then
    fail "case '$1' was accepted"
  fi
  if [ -n "${3:-}" ] && ! grep -qF -- "$3" "$work/err"; then
    cat "$work/err"
    fail "case '$1' was rejected, but not for '$3'"
  fi
  echo "rejected, $1: $(head -n1 "$work/err")"
}
Reject "YAML syntax error" 's/^services:$/services: [/'
Reject "misspelt service key" 's/^    healthcheck: \*no-healthcheck$/    healthcheck_: *no-healthcheck/'
Reject "a bind mount that does not exist" 's|\./config/imupos-container.yaml:|./config/missing.yaml:|'
Reject "a QoS path in no mount" '0,/\/opt\/imupos\/share\/imupos\/config\/imupos_qos.xml/s||/opt/other/imupos_qos.xml|'
Reject "a program not in the image" 's/"imupos-listen", "--period"/"imupos-lsten", "--period"/'
Reject "a shell-form command" 's/^    command: \["fast-discovery-server".*/    command: fast-discovery-server -i 0/'
Reject "depends_on an unknown service" 's/^      service:$/      servce:/'
Reject "a restart policy compose does not know" '0,/restart: unless-stopped/s//restart: sometimes/'
Reject "a top-level name: key (Compose v1 refuses the file)" '0,/^# Shared pieces/s//name: imupos\n# Shared pieces/'
# Network exposure: compose.yaml publishes nothing; each case adds what a careless edit would.
Publish() {  # PORT_ENTRY: a ports: line for the discovery server
  printf 's|^    profiles: \\[discovery\\]$|    profiles: [discovery]\\n    ports: ["%s"]|' "$1"
}
Reject "the discovery port published on every interface" "$(Publish 11811:11811/udp)" "publishes a DDS port"
Reject "the discovery port published on 0.0.0.0" "$(Publish 0.0.0.0:11811:11811/udp)" "publishes a DDS port"
Reject "the discovery port published on a LAN address" "$(Publish 192.168.1.20:11811:11811/udp)" "publishes a DDS port"
Reject "an RTPS port published on every interface" "$(Publish 7410:7410/udp)" "publishes a DDS port"
Reject "the RTPS port range of domain 0 published" "$(Publish 7400-7649:7400-7649/udp)" "publishes a range of ports"
Reject "host networking for the service" 's|^    stop_grace_period: 10s$|    stop_grace_period: 10s\n    network_mode: host|' "network_mode: host puts"
# What is allowed when asked for: the discovery port on the host's loopback only.
sed "$(Publish 127.0.0.1:11811:11811/udp)" "$compose_file" >"$copy"
grep -q '127.0.0.1:11811:11811/udp' "$copy" || fail "the loopback case changed nothing"
"$IMUPOS_COMPOSE_CHECK" --compose "$copy" "${maps[@]}" >/dev/null 2>"$work/err" \
  || { cat "$work/err"; fail "the discovery port published on the host's loopback is refused"; }
echo "accepted: the discovery port published on 127.0.0.1 only"
# The overlays (compose.secure.yaml, ...) are not whole files: what they would expose is checked.
for overlay in "$docker_dir"/compose.*.yaml; do
  "$IMUPOS_COMPOSE_CHECK" --exposure-only "$overlay" >/dev/null 2>"$work/err" \
    || { cat "$work/err"; fail "$(basename "$overlay") exposes DDS on the host"; }
  echo "accepted: $(basename "$overlay") publishes nothing beyond the host's loopback"
done
secure_copy="$docker_dir/.compose-secure-check-$$.yaml"
sed 's|^  service:$|  service:\n    ports: ["7400:7400/udp"]|' "$docker_dir/compose.secure.yaml" >"$secure_copy"
if "$IMUPOS_COMPOSE_CHECK" --exposure-only "$secure_copy" >/dev/null 2>"$work/err"; then
  rm -f "$secure_copy"
  fail "an overlay publishing an RTPS port on every interface was accepted"
fi
rm -f "$secure_copy"
grep -qF "publishes a DDS port" "$work/err" || { cat "$work/err"; fail "the overlay was rejected, but not for its port"; }
echo "rejected, an overlay publishing an RTPS port: $(head -n1 "$work/err")"
pass "the compose checker rejects every broken copy"
