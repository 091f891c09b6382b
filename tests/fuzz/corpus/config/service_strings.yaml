service:
  domain_id: 42
  qos_profile_file: "/etc/imupos/qos \"test\"\x01\u00e9.xml"
  dds_profile: loopback_udp
  log_level: debug
  pose_rate_hz: 0.01
  stale_after_s: 5
  release_after_s: 5
