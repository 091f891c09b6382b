# The compose demo secured with DDS Security (docs/security.md): an overlay of compose.yaml.
#
#   scripts/security.sh --out out/security --device-ids headset-0+headset-1   # once: CAs,
#                                # identities (device-0 writes both demo devices), signed documents
#   docker-compose -p imupos -f docker/compose.yaml -f docker/compose.secure.yaml up -d   # v1
#   docker compose -p imupos -f docker/compose.yaml -f docker/compose.secure.yaml up -d    # v2
#
# IMUPOS_SECURITY_DIR chooses another directory (default out/security of the checkout). Each
# container gets, read-only under /etc/imupos/security, the public files (both CA certificates,
# the signed governance) and its own identity's directory only: the service "service", the
# headset "device-0", the listener "client-0". The CAs' private keys (DIR/ca) are never mounted.
# The files must be readable by the image's user (scripts/security.sh leaves each key.pem 0600
# for its owner: chown them to the container's UID, or run the script as that user).
# No version: and no top-level name: key, as compose.yaml (Compose v1, Debian's docker-compose
# 1.29, merges only files of one format; -p names the project). Everything not given here is
# compose.yaml's.

services:
  service:
    volumes:
      - ../config:/opt/imupos/share/imupos/config:ro
      - ./config/imupos-container-secure.yaml:/etc/imupos/imupos-secure.yaml:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/identity_ca.pem:/etc/imupos/security/identity_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/permissions_ca.pem:/etc/imupos/security/permissions_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/governance.p7s:/etc/imupos/security/governance.p7s:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/service:/etc/imupos/security/service:ro
    command: ["imupos-service", "--config", "/etc/imupos/imupos-secure.yaml", "--domain", "0",
              "--service-id", "imupos-demo"]

  headset:
    volumes:
      - ../config:/opt/imupos/share/imupos/config:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/identity_ca.pem:/etc/imupos/security/identity_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/permissions_ca.pem:/etc/imupos/security/permissions_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/governance.p7s:/etc/imupos/security/governance.p7s:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/device-0:/etc/imupos/security/device-0:ro
    command: ["imupos-headset", "--scenario", "forward_back_1m", "--sensor", "bmi",
              "--seed", "1", "--devices", "2", "--speed", "1", "--domain", "0",
              "--qos", "/opt/imupos/share/imupos/config/imupos_qos.xml",
              "--dds-profile", "network_udp", "--wait", "60",
              "--security-dir", "/etc/imupos/security", "--identity", "device-0"]

  listen:
    volumes:
      - ../config:/opt/imupos/share/imupos/config:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/identity_ca.pem:/etc/imupos/security/identity_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/permissions_ca.pem:/etc/imupos/security/permissions_ca.pem:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/governance.p7s:/etc/imupos/security/governance.p7s:ro
      - ${IMUPOS_SECURITY_DIR:-../out/security}/client-0:/etc/imupos/security/client-0:ro
    command: ["imupos-listen", "--period", "1", "--domain", "0",
              "--qos", "/opt/imupos/share/imupos/config/imupos_qos.xml",
              "--dds-profile", "network_udp",
              "--security-dir", "/etc/imupos/security", "--identity", "client-0"]
