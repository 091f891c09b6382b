gate.max_gap_s: 0.2
stillness.detector: paper
stillness.a_dot_max_m_s2: 0.01
bias.estimator: median
