bias:
  median_window: 2048
