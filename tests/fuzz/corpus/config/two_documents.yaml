gate:
  max_gap_s: 0.1
---
gate:
  max_gap_s: 0.2
