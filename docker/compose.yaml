# imupos demo deployment: imupos-service, a simulated headset and a pose listener, each in its
# own container of the one image (docker/Dockerfile), on one bridge network.
#
# Compose v1 (Debian 12's docker-compose 1.29) and Compose v2 (the docker compose plugin) both
# read this file: no top-level name: key (v1 refuses it), so the project name comes from -p.
#
#   docker-compose -p imupos -f docker/compose.yaml up --build -d      # v1 (Debian 12)
#   docker compose -p imupos -f docker/compose.yaml up --build -d      # v2
#   docker-compose -p imupos -f docker/compose.yaml logs -f listen     # the live poses
#   IMUPOS_DISCOVERY_SERVER=discovery:11811 \
#     docker-compose -p imupos -f docker/compose.yaml --profile discovery up --build -d
#                                                              # a Fast DDS discovery server
# IMUPOS_IMAGE names the image (default imupos:latest; tests/docker's engine test sets its own).
# docs/docker.md explains each choice and how to point real headsets at the service.
# tests/docker checks this file: every file, binary, flag and configuration it names exists and
# is accepted, and the same topology runs on loopback with both discovery variants; on a Docker
# engine (scripts/docker-engine.sh) the docker-engine tier builds the image and runs it.
#
# DDS over containers:
# - Transport: every participant uses the DDS profile network_udp of config/imupos_qos.xml,
#   UDPv4 only. With the default profile network (shared memory + UDP), participants that believe they are on one host (the same
#   network namespace, as with network_mode: host) send user data through /dev/shm segments;
#   containers do not share /dev/shm unless ipc: host, so discovery would work and no data
#   arrive. UDP only works the same on a bridge, on the host network and across hosts.
# - Discovery: SPDP multicast works between containers on one bridge network (this one). Where
#   multicast does not pass (overlay networks, many Wi-Fi networks), run the discovery profile:
#   a discovery server, and every participant its client through ROS_DISCOVERY_SERVER (Fast DDS
#   turns a participant with simple discovery into a client when that variable is set). User
#   data still flows peer to peer; only discovery goes through the server.
# - Domain: 0 everywhere (the service's --domain and the clients' --domain must agree). The
#   service's health check reads the heartbeat its worker writes (health.heartbeat_file of
#   docker/config/imupos-container.yaml): live and ready, whatever the domain.
# Shared pieces, referenced below by alias (plain anchors; no merge keys).
x-image: &image ${IMUPOS_IMAGE:-imupos:latest}
x-build: &build
  context: ..
  dockerfile: docker/Dockerfile
x-volumes: &volumes
  # The repository's config/ over the image's installed copy (read-only): QoS files and the
  # shipped configuration are taken from the checkout, no rebuild after an edit.
  - ../config:/opt/imupos/share/imupos/config:ro
  # The service's configuration for containers (the UDP-only DDS profile).
  - ./config/imupos-container.yaml:/etc/imupos/imupos.yaml:ro
x-environment: &environment
  # Empty: simple discovery (multicast). host:port (discovery:11811 with the discovery
  # profile): every participant is a client of that discovery server.
  ROS_DISCOVERY_SERVER: ${IMUPOS_DISCOVERY_SERVER:-}
x-no-healthcheck: &no-healthcheck
  # The image's health check is the service's; a client container has nothing to report.
  disable: true

services:
  service:
    image: *image
    build: *build
    volumes: *volumes
    environment: *environment
    command: ["imupos-service", "--config", "/etc/imupos/imupos.yaml", "--domain", "0",
              "--service-id", "imupos-demo"]
    healthcheck:
      test: ["CMD", "/opt/imupos/bin/imupos-healthcheck", "--ready"]
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3
    # SIGTERM stops the service cleanly (it publishes a last status, then deletes its entities).
    stop_grace_period: 10s
    restart: unless-stopped

  # A simulated headset: the paper's 1 m forward-and-back move with a phone-grade IMU at 1 kHz,
  # for two devices, in real time. It exits when the move has been sent and acknowledged, and is
  # restarted, so the move repeats (the service reports each restart as a new stream).
  headset:
    image: *image
    volumes: *volumes
    environment: *environment
    command: ["imupos-headset", "--scenario", "forward_back_1m", "--sensor", "bmi",
              "--seed", "1", "--devices", "2", "--speed", "1", "--domain", "0",
              "--qos", "/opt/imupos/share/imupos/config/imupos_qos.xml",
              "--dds-profile", "network_udp", "--wait", "60"]
    healthcheck: *no-healthcheck
    depends_on:
      service:
        condition: service_healthy
    restart: unless-stopped

  # The pose listener: one plain line per device every second (docker compose logs -f listen).
  listen:
    image: *image
    volumes: *volumes
    environment: *environment
    command: ["imupos-listen", "--period", "1", "--domain", "0",
              "--qos", "/opt/imupos/share/imupos/config/imupos_qos.xml",
              "--dds-profile", "network_udp"]
    healthcheck: *no-healthcheck
    depends_on:
      service:
        condition: service_started
    restart: unless-stopped

  # Profile "discovery": a Fast DDS discovery server for networks without multicast. The same
  # program as `fastdds discovery -i 0 -l discovery -p 11811` (fastdds-tools), without the Python
  # front end. Server id 0 is the first entry of ROS_DISCOVERY_SERVER. It listens on its own name,
  # which the compose network's DNS resolves to its address on that network: the compose network
  # only (a container has no other interface but its loopback). Nothing is published on the
  # host: no ports: here, and the compose checker refuses a DDS or discovery port published
  # beyond the host's loopback (docs/docker.md, "What is exposed").
  discovery:
    image: *image
    profiles: [discovery]
    command: ["fast-discovery-server", "-i", "0", "-l", "discovery", "-p", "11811"]
    healthcheck: *no-healthcheck
    restart: unless-stopped
