service:
  device_memory_mb: 0.01
stillness:
  window_s: 30
