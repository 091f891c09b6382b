service:
  pose_rate_hz: 0.001
  max_devices: 2147483648
  domain_id: +7
stillness:
  threshold: .inf
  step_s: 1e999
  min_still_s: !!float 0.2
  fast_speed_m_s: "0.25"
