# imupos motion profile: foot-mounted IMU (pedestrian dead reckoning).
#
# Use: imupos-replay --config config/profiles/foot_mounted.yaml ...  (or service --config).
# Only the keys that differ from config/imupos.yaml are given; the rest keep their defaults.
#
# Why a profile: a foot is never still in the bench-rest sense during a walk. Its stance phase
# lasts about 0.2-0.4 s and still shows heel-strike and roll-off vibration, so the stillness
# statistic during stance sits two to three orders of magnitude above the noise measured at a
# real rest (the default detector, tuned for hand-held and head-worn devices, never sees a stance
# and so never applies a zero-velocity update during the walk). Here the window is short enough
# to fit inside a stance, the threshold admits stance-level motion, and the dwell checks that
# protect hand moves (a smooth move's middle is not a stop) are relaxed because a foot's swing
# is never smooth enough to pass the statistic.
#
# Measured (docs/accuracy.md): the x-io short walk closes its loop to about 0.035 m horizontally
# with this profile, against 7 m with the default one; the 12 PyShoe walks (walking, running,
# crawling, stairs) have a median mean 2-D error of 0.091 m, each aligned within 0.3 s of its
# start. After fast running strides the gyro attitude can carry a tilt (16 degrees measured on
# PyShoe 11-18-11) far beyond the force gate's budget, and even a standing pause of over a second
# is refused; the steady-force check believes such a pause once its horizontal force has stayed
# constant for 0.3 s (the default 1 s, set for hand-held rests, let 1.1-1.3 s pauses pass by):
# 11-18-11 3.1 -> 1.8 m, every other walk and the x-io loop unchanged but 11-13-10 (+0.009 m). It was set from physical reasoning and checked on all of those recordings; treat the
# threshold as a starting point for your own shoe and gait.
# Heights: each stride's integration leaves 1-3 cm of height error (x-io: all of them upward,
# 0.26 m over the loop); a stance within 0.08 m of the one before is put on its level floor
# (integration.level_floor_step_m), and a stair's riser is kept. The x-io loop then closes to
# 0.035 m in 3-D (x-io's own non-causal result: 0.082 m), and on the PyShoe walks the mean height
# error falls from a median of 0.25 m to 0.04 m (9 of 12 walks better, three worse by 7-32 mm).
stillness:
  window_s: 0.04                     # 40 ms: fits inside a stance phase
  threshold: 3000                    # stance-level motion, in units of the first-rest noise
  gyro_mean_sigmas: 200              # the foot rolls during stance; the statistic carries the gyro
  gait_threshold_fraction: 0.01      # a running stance is far above a walking one, as its swing is
  bootstrap_gyro_rad_s: 0.15         # before the first rest: a stance rolls at up to ~0.1 rad/s
  min_still_s: 0.04
  fast_min_still_s: 0.04
  horizontal_accel_limit_m_s2: 1.5
  steady_force_still_s: 0.3          # a standing pause seen through a running swing's tilt error

attitude:
  rest_compare_s: 0.04               # a stance is shorter than the default half second
  relevel_hold_s: 0.04               # one stillness window of the stance, not the default 0.15 s

integration:
  level_floor_step_m: 0.08           # below a stair riser (0.1-0.2 m), above a stride's height error

bias:
  max_spread_ratio: 55               # sqrt(3000): a stance's spread, on the threshold's own scale
