#!/usr/bin/env bash
# Makes everything a secured imupos deployment needs (docs/security.md), with Debian's openssl,
# into one directory: two CAs (ECDSA P-256: one signs identities, one signs the governance and
# permissions documents; Fast DDS 2.9.1 wants them apart), an identity (certificate and key) per
# participant, the governance (discovery, liveliness and every imupos topic encrypted and
# authenticated) and each participant's permissions (least privilege by role), both signed.
#
#   scripts/security.sh [--out DIR] [--devices N | --device-ids LIST] [--clients N] [--days D]
#                       [--domains MIN-MAX] [--resign] [--revoke NAME]
#     --out DIR     where it all goes (default out/security); must not exist yet, except with
#                   --resign
#     --devices N   device identities device-0 .. device-(N-1) (default 2), device-I bound to
#                   device id headset-I (imupos-headset's ids)
#     --device-ids LIST
#                   instead: one device identity per comma-separated entry of LIST, device-I
#                   bound to the ids of the I-th entry, several joined by + (a headset that
#                   sends more than one device): headset-0+headset-1,foot-left
#     --clients N   pose-client identities client-0 .. client-(N-1) (default 1)
#     --days D      validity of the certificates and the permissions (default 365)
#     --domains R   the DDS domains granted, MIN-MAX (default 0-232: any)
#     --resign      sign DIR's governance.xml and every */permissions.xml again with DIR's
#                   permissions CA (after editing them: a lost device removed, a topic added),
#                   making nothing else
#     --revoke NAME a lost or compromised participant: deletes DIR/NAME, makes a new
#                   permissions CA and signs the governance and every remaining permissions
#                   with it. Deploy DIR's permissions_ca.pem, governance.p7s and each
#                   NAME/permissions.p7s to the participants that remain: NAME's permissions,
#                   signed by the old CA, no longer verify anywhere (docs/security.md)
#
# Layout (each participant's files under its name; the service takes DIR with identity
# "service", a client "--security-dir DIR --identity NAME"):
#   DIR/identity_ca.pem DIR/permissions_ca.pem   the CA certificates (public)
#   DIR/governance.xml  DIR/governance.p7s       the governance and its signed form
#   DIR/NAME/cert.pem DIR/NAME/key.pem           NAME's identity (the key is NAME's secret)
#   DIR/NAME/permissions.xml DIR/NAME/permissions.p7s
#   DIR/device-I/device_ids                      the device ids device-I may write, one a line
#   DIR/ca/                                      the CAs' private keys: keep them off the hosts
#                                                (never mount DIR/ca into a container)
# Identities and roles: service (publishes pose, bias, stillness, status, command_reply; reads
# imu, imu_batch, command, the inputs in no partition and in device/*), device-I (publishes imu
# and imu_batch only, and only in partition device/ID of each device id ID bound to it: never in
# none, so that it cannot write another device's readings; docs/security.md, "Binding a device id
# to a device identity"), client-I (reads pose, bias, stillness and status only), operator
# (publishes command, reads command_reply), probe (a device and a pose client at once, in no
# partition: the benchmarks and tests that are both, for any device id).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/out/security"
devices=2
device_ids=""
clients=1
days=365
domains="0-232"
resign=0
revoke=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a directory}"; shift ;;
    --devices) devices="${2:?--devices needs a number}"; shift ;;
    --device-ids) device_ids="${2:?--device-ids needs a list}"; shift ;;
    --clients) clients="${2:?--clients needs a number}"; shift ;;
    --days) days="${2:?--days needs a number}"; shift ;;
    --domains) domains="${2:?--domains needs MIN-MAX}"; shift ;;
    --resign) resign=1 ;;
    --revoke) revoke="${2:?--revoke needs an identity}"; shift ;;
    -h|--help) sed -n '2,/^set -e/{/^set -e/d;p}' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "security: unknown argument $1 (--help for usage)" >&2; exit 2 ;;
  esac
  shift
done
number() { [[ "$2" =~ ^[0-9]+$ ]] || { echo "security: $1 $2: must be a whole number" >&2; exit 2; }; }
number --devices "$devices"
# The device ids bound to each device identity, one entry (ids joined by +) per identity.
declare -a bound
if [ -n "$device_ids" ]; then
  IFS=, read -r -a bound <<< "$device_ids"
  devices=${#bound[@]}
  for entry in "${bound[@]}"; do
    for id in ${entry//+/ }; do
      # A device id of the IDL (at most 15 characters) that is no partition pattern.
      [[ "$id" =~ ^[A-Za-z0-9_.:-]{1,15}$ ]] ||
        { echo "security: --device-ids: $id: a device id is 1-15 of A-Z a-z 0-9 _ . : -" >&2; exit 2; }
    done
    [ -n "$entry" ] || { echo "security: --device-ids $device_ids: an empty entry" >&2; exit 2; }
  done
else
  for ((i = 0; i < devices; i++)); do bound+=("headset-$i"); done
fi
number --clients "$clients"
number --days "$days"
[ "$days" -ge 1 ] || { echo "security: --days must be at least 1" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] ||
  { echo "security: --domains $domains: must be MIN-MAX" >&2; exit 2; }
domain_min="${BASH_REMATCH[1]}"
domain_max="${BASH_REMATCH[2]}"
[ "$domain_min" -le "$domain_max" ] && [ "$domain_max" -le 232 ] ||
  { echo "security: --domains $domains: must be within 0-232, MIN <= MAX" >&2; exit 2; }
command -v openssl > /dev/null || { echo "security: openssl is missing (scripts/setup.sh)" >&2; exit 1; }

# Signs $1 (XML) into $2 (S/MIME, clear text) with the permissions CA.
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$out/permissions_ca.pem" \
    -inkey "$out/ca/permissions_ca.key.pem"
}

if [ -n "$revoke" ]; then
  [[ "$revoke" =~ ^[A-Za-z0-9_-]+$ ]] && [ -d "$out/$revoke" ] && [ "$revoke" != ca ] ||
    { echo "security: --revoke $revoke: no such identity in $out" >&2; exit 1; }
  [ -r "$out/ca/permissions_ca.key.pem" ] ||
    { echo "security: --revoke: $out/ca/permissions_ca.key.pem is missing" >&2; exit 1; }
  rm -rf "${out:?}/$revoke"
  (
    umask 077
    openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/permissions_ca.key.pem"
  )
  openssl req -x509 -new -sha256 -key "$out/ca/permissions_ca.key.pem" -days "$days" \
    -subj "/O=imupos/CN=imupos permissions CA $(date -u +%Y%m%dT%H%M%S)" \
    -addext "basicConstraints=critical,CA:TRUE" -out "$out/permissions_ca.pem"
  chmod 644 "$out/permissions_ca.pem"
  echo "security: $revoke removed; a new permissions CA signs what remains"
  resign=1
fi
if [ "$resign" -eq 1 ]; then
  [ -r "$out/ca/permissions_ca.key.pem" ] ||
    { echo "security: --resign: $out/ca/permissions_ca.key.pem is missing" >&2; exit 1; }
  sign "$out/governance.xml" "$out/governance.p7s"
  for xml in "$out"/*/permissions.xml; do
    sign "$xml" "${xml%.xml}.p7s"
    echo "security: signed again: $xml"
  done
  exit 0
fi
if [ -e "$out" ]; then
  echo "security: $out exists: choose another --out (or --resign to sign its documents again)" >&2
  exit 1
fi
mkdir -p "$out/ca"
chmod 700 "$out/ca"
umask 077

# A self-signed CA: $1 name (identity_ca | permissions_ca), $2 its common name.
make_ca() {
  openssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$1.key.pem"
  openssl req -x509 -new -sha256 -key "$out/ca/$1.key.pem" -days "$days" \
    -subj "/O=imupos/CN=$2" -addext "basicConstraints=critical,CA:TRUE" \
    -out "$out/$1.pem"
}
make_ca identity_ca "imupos identity CA"
make_ca permissions_ca "imupos permissions CA"
chmod 644 "$out/identity_ca.pem" "$out/permissions_ca.pem"

# An hour back: hosts whose clocks differ a little still accept the permissions at once.
now="$(date -u -d "-1 hour" +%Y-%m-%dT%H:%M:%S)"
until_="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
domain_xml="<domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>"

# <topics> of the topic names given.
topics() {
  printf '<topics>'
  for t in "$@"; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics>'
}

# A criterion: $1 publish | subscribe, $2 its topics, $3 its partitions (space-separated; none:
# Fast DDS grants the empty partition only, a writer or reader in no partition).
criterion() {
  local - parts=""
  set -f # device/* is a partition pattern, not a file name
  if [ -n "$3" ]; then
    parts="<partitions>"
    for p in $3; do parts+="<partition>$p</partition>"; done
    parts+="</partitions>"
  fi
  # shellcheck disable=SC2086 # the topic list is words
  printf '<%s>%s%s</%s>' "$1" "$(topics $2)" "$parts" "$1"
}

# An identity and its permissions: $1 name, $2 the topics it publishes, $3 those it reads
# (space-separated; "" for none), in no partition; or $4, when given, the <publish> and
# <subscribe> criteria themselves (criterion), $2 and $3 then unused.
make_identity() {
  local name="$1" dir="$out/$1" subject publish="" subscribe="" criteria="${4:-}"
  mkdir -p "$dir"
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  openssl req -new -sha256 -key "$dir/key.pem" -subj "/O=imupos/CN=$name" -out "$dir/cert.csr"
  openssl x509 -req -sha256 -in "$dir/cert.csr" -CA "$out/identity_ca.pem" \
    -CAkey "$out/ca/identity_ca.key.pem" -CAserial "$out/ca/identity_ca.srl" -CAcreateserial \
    -days "$days" -out "$dir/cert.pem" \
    2> /dev/null
  rm -f "$dir/cert.csr"
  # The subject as Fast DDS compares it: RFC 2253 order.
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  [ -n "$2" ] && publish="$(criterion publish "$2" "")"
  [ -n "$3" ] && subscribe="$(criterion subscribe "$3" "")"
  [ -n "$criteria" ] && publish="$criteria" && subscribe=""
  cat > "$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$now</not_before>
        <not_after>$until_</not_after>
      </validity>
      <allow_rule>
        $domain_xml
        $publish
        $subscribe
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 600 "$dir/key.pem"
  chmod 755 "$dir"
}

inputs="imupos/imu imupos/imu_batch"
outputs="imupos/pose imupos/bias imupos/stillness imupos/status"
# The service reads the inputs in every device's partition (the pattern device/*) and in none
# (the probe, clients in no partition), the commands in none.
make_identity service "" "" \
  "$(criterion publish "$outputs imupos/command_reply" "")$(criterion subscribe "$inputs" "device/*")$(criterion subscribe "$inputs imupos/command" "")"
# Each device its own partitions only (device/ID of each id bound to it), the empty one not.
for ((i = 0; i < devices; i++)); do
  partitions=""
  for id in ${bound[$i]//+/ }; do partitions+=" device/$id"; done
  make_identity "device-$i" "" "" "$(criterion publish "$inputs" "$partitions")"
  tr + '\n' <<< "${bound[$i]}" > "$out/device-$i/device_ids"
  chmod 644 "$out/device-$i/device_ids"
done
for ((i = 0; i < clients; i++)); do make_identity "client-$i" "" "$outputs"; done
make_identity operator "imupos/command" "imupos/command_reply"
make_identity probe "$inputs" "$outputs"

# Every imupos topic (and any other, e.g. ROS 2's rt/...) encrypted, its discovery and liveliness
# too; only authenticated participants with permissions for the domain may join. No RTPS
# (whole-message) protection on top: Fast DDS 2.9.1 does not leave room for it when it fills a
# message, and aborts the participant (docs/security.md, "Why no RTPS protection"); every
# submessage of every topic and of discovery and liveliness is still encrypted on its own.
topic_rule() {
  cat <<XML
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
XML
}
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domain_xml
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
$(topic_rule 'imupos/*')
$(topic_rule '*')
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$out/governance.xml" "$out/governance.p7s"
chmod 644 "$out/governance.xml" "$out/governance.p7s"
chmod 755 "$out"
echo "security: $out: CAs, governance, identities service, device-0..$((devices - 1)), client-0..$((clients - 1)), operator, probe (valid $days days; CA keys in $out/ca)"
for ((i = 0; i < devices; i++)); do
  echo "security: device-$i writes device ids ${bound[$i]//+/ } (partitions device/<id>; DIR/device-$i/device_ids)"
done
