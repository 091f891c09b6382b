bias:
  median_window: 2048
  rest_window: 1024
gate:
  max_gap_s: -1
  accel_range_m_s2: lots
  colour: blue
stillness:
  window_s: 0.1
  window_s: 0.2
service: 7
