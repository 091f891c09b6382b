# every key commented out
stillness:
  # window_s: 0.1
attitude:
