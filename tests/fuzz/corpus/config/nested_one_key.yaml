stillness:
  t_stop_max_s: 2.5
