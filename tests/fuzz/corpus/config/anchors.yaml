common: &c
  max_gap_s: 0.3
gate: *c
