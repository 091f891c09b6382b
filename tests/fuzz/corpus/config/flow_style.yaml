{gate: {max_gap_s: 0.05, gyro_range_rad_s: 1000}, alignment: {rest_s: 1.5}, integration: {dedrift_at_stop: false, onset_margin_s: 0}}
