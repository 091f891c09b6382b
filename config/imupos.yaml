# imupos configuration
# ====================
#
# This file is the shipped default configuration of imupos and its documentation: every key is
# listed with what it does, its unit and its range, and its value here is the default. The offline
# tools and the DDS service read the same keys; the service reads the `service:` section as well.
#
# How it is read
# - Every key is optional: a key that is left out (or commented out) keeps its default, so an empty
#   file is the default configuration. Copy only the keys you change into your own file.
# - A key is written in its section (`stillness:` then `  t_stop_max_s: 1.0`) or dotted at the top
#   level (`stillness.t_stop_max_s: 1.0`), but only once.
# - Nothing is silently replaced: an unknown key (a typo), a value of the wrong type and a value out
#   of its range are errors, all of them listed in one message as `key = value: rule`, and the
#   program does not start. Numbers are plain YAML numbers (not quoted), booleans are true | false.
# - A renamed key is still read under its old name, and the programs say so at start (use the new
#   name); the same key under both names is an error. Renamed: bias.median_window is
#   bias.rest_window.
# - The effective configuration (every key, after loading) is printed with --print-config and in
#   the service's start-up log, in the same format as this file.
#
# Units and frames (service/core/include/imupos/core/conventions.hpp)
# - Every key says its unit in its name: _s seconds, _m_s2 m/s^2, _rad_s rad/s, _hz Hz. Nothing is
#   in degrees or in g (16 g = 156.9064 m/s^2, 2000 deg/s = 34.906585... rad/s).
# - body: the sensor frame as the IMU reports it. nav: a local level frame fixed at the start
#   position, z up (against gravity), x the horizontal projection of body x at the first alignment
#   (the start heading; yaw is defined, not measured, as there is no magnetometer), y to the left.
# - Specific force is what an accelerometer measures, f = a - g_vec: at rest it points up with
#   magnitude |g|, f_nav = (0, 0, +g). Quaternions are Hamilton, w first; q_nav_body rotates a body
#   vector into nav.

# -------------------------------------------------------------------------------------------------
# Sample gate: a sample outside these limits is rejected and counted (not used, not clipped); a
# time step longer than max_gap_s breaks the integration.
gate:
  # Largest accepted |component| of a specific-force sample; beyond it the sensor saturated or the
  # value is corrupt.
  # The default is a 16 g accelerometer range.
  # Unit: m/s^2. Range: [10, 10000].
  accel_range_m_s2: 156.9064

  # Largest accepted |component| of an angular-rate sample; beyond it the sensor saturated or the
  # value is corrupt.
  # The default is a 2000 deg/s gyro range.
  # Unit: rad/s. Range: [0.1, 1000].
  gyro_range_rad_s: 34.906585039886586

  # A time step longer than this is a gap that integration cannot bridge: the device is re-aligned
  # at its next rest.
  # Real recordings show dropouts of 12-18 ms at 400 Hz; those are bridged.
  # Unit: s. Range: [0.0001, 10].
  max_gap_s: 0.1

# -------------------------------------------------------------------------------------------------
# Stillness: when the device is at rest. Rest is what makes position from an IMU alone usable:
# at rest the true velocity is zero (a zero-velocity update) and the biases can be measured.
#
# Two detectors; `detector` picks one, and the keys marked for the other one are then unused.
#
# statistical (the default): over a sliding window of window_s, the mean per sample of
#   |a - g_dir * g|^2 / sigma_a^2 + |w - b_g|^2 / sigma_w^2, divided by 6 so that rest averages 1,
#   must stay below `threshold`; the mean angular rate over the window must also stay within
#   gyro_mean_sigmas standard errors of the gyro bias (a slow steady turn has a small per-sample
#   energy but a mean the window sees clearly; learning a bias during one is a known failure of
#   peers). sigma_a and sigma_w are measured at the first rest, so the thresholds follow the sensor
#   instead of being hard-coded; before that rest, the bootstrap limits apply.
#
# paper: the seed paper's test. a_i is the mean specific-force vector over step i (step_s long);
#   motion when |a_i - a_(i-1)| > a_dot_max_m_s2, the paper's nonmoving limit of 1.5e-3 m/s^2.
#   Applied to raw consecutive samples this limit would never say still: the per-sample noise of a
#   MEMS accelerometer is 0.01-0.07 m/s^2, 7 to 50 times the limit, so nearly every sample
#   difference exceeds it. Over steps of n samples the noise of the difference is
#   sigma * sqrt(2 / n): with sigma = 0.02 m/s^2 and n = 200 (0.5 s at 400 Hz) that is
#   0.002 m/s^2, still above the limit. BROAD's sensor (0.054 m/s^2 at 286 Hz) would need steps of
#   about 240 s to resolve 1.5e-3 m/s^2. So by default (raise_a_dot_max_to_noise) the limit in use
#   is the larger of a_dot_max_m_s2 and the 99th percentile of the step difference's noise
#   (3.4 sigma sqrt(2 / n), sigma measured at the first rest), the stillness topic's `threshold`
#   shows it with `threshold_raised` true, and the service logs a warning naming the key, the
#   configured value and the noise; docs/estimator.md gives the accuracy of both detectors.
#
# The window test alone cannot see a smooth sustained acceleration: the specific force only turns,
# as it would under a tilt. The gyro says whether the body turned, so the statistical detector
# also needs the window-mean specific force, rotated to nav by the gyro attitude, to be close to
# vertical (horizontal_accel_limit_m_s2, widened by tilt_drift_allowance_rad_s).
#
# Either detector: after a motion, the test must say rest for min_still_s before the device counts
# as still (fast_min_still_s when the estimated speed is above fast_speed_m_s: an accelerometer
# cannot tell constant velocity from rest), and it must stay still for t_stop_max_s before a bias
# is taken.
stillness:
  # Which stillness test decides rest: statistical (accelerometer and gyro over a window, relative
  # to the measured noise) or paper (the seed paper's step-mean test).
  # Range: statistical | paper.
  detector: statistical

  # Paper detector: motion when the mean specific force of a step differs from that of the step
  # before by more than this (the paper's nonmoving limit).
  # Unit: m/s^2. Range: > 0.
  a_dot_max_m_s2: 0.0015

  # Paper detector: length of the steps over which the specific force is averaged before two steps
  # are compared.
  # Unit: s. Range: [0.001, 10].
  step_s: 0.5

  # Paper detector: when a_dot_max_m_s2 is below the noise of a step difference on this sensor
  # (the 99th percentile, measured at the first rest), use that noise level instead and say so on
  # the stillness topic; false uses the limit as configured.
  # With false and a MEMS sensor the device never finds a rest, so it never aligns.
  # Range: true | false.
  raise_a_dot_max_to_noise: true

  # Statistical detector: length of the sliding window over which the noise-normalised accelerometer
  # and gyro energy is averaged.
  # Unit: s. Range: [0.001, 10].
  window_s: 0.1

  # Statistical detector: rest while the window's normalised energy stays below this multiple of its
  # rest average (rest averages 1).
  # Lower calls fewer samples still; too close to 1 and noise alone interrupts a rest.
  # Range: > 0.
  threshold: 3.0

  # Statistical detector: the window's mean angular rate must also stay within this many standard
  # errors of the gyro bias, so that a slow steady turn is not rest.
  # Range: > 0.
  gyro_mean_sigmas: 6.0

  # Statistical detector: the threshold is at least this fraction of the statistic's peak over
  # the last stride (2 s, decaying), so that a running foot's stance, as far above a walking one's
  # as its swing is, still counts; 0: the fixed threshold only.
  # For foot-mounted sensors (config/profiles/foot_mounted.yaml); a hand or head has no stride
  # whose peak says how hard the next stop will be, so the default keeps the fixed threshold.
  # Range: [0, 1].
  gait_threshold_fraction: 0.0

  # Statistical detector: smallest accelerometer noise sigma used, so that a quantised or very quiet
  # sensor does not give a zero sigma.
  # Unit: m/s^2. Range: > 0.
  accel_noise_floor_m_s2: 0.002

  # Statistical detector: smallest gyro noise sigma used, so that a quantised or very quiet sensor
  # does not give a zero sigma.
  # Unit: rad/s. Range: > 0.
  gyro_noise_floor_rad_s: 0.0002

  # Statistical detector, before the first rest is measured: largest accelerometer standard
  # deviation over the window that counts as rest.
  # The bootstrap limits are absolute: a hand-held phone at rest passes them.
  # Unit: m/s^2. Range: > 0.
  bootstrap_accel_std_m_s2: 0.25

  # Statistical detector, before the first rest is measured: largest angular rate that counts as
  # rest.
  # Unit: rad/s. Range: > 0.
  bootstrap_gyro_rad_s: 0.05

  # After a motion, how long the test (either detector) must say rest before the device counts as
  # still, so that brief pauses inside a move are not rests.
  # For a foot-mounted IMU keep it below the stance phase, which is shorter than 0.3 s.
  # Unit: s. Range: [0, 60].
  min_still_s: 0.1

  # Estimated speed above which a claimed rest must hold for fast_min_still_s instead, since an
  # accelerometer cannot tell constant velocity from rest.
  # The default is far above the velocity drift between stops.
  # Unit: m/s. Range: > 0.
  fast_speed_m_s: 0.25

  # How long a rest claimed above fast_speed_m_s must hold before the device counts as still, so
  # that the middle of a smooth move is not a stop.
  # Unit: s. Range: [0, 60].
  fast_min_still_s: 0.5

  # Statistical detector: largest horizontal part of the window-mean specific force, rotated to nav
  # by the gyro attitude, that still counts as rest.
  # Unit: m/s^2. Range: > 0.
  horizontal_accel_limit_m_s2: 0.1

  # Tilt drift rate the gyro attitude may have at no angular rate. With
  # attitude.gyro_rate_error_fraction of the rates turned through it makes the tilt budget: the
  # most tilt the gyro may have drifted since the attitude was last levelled. The statistical
  # detector's horizontal limit grows by g sin(budget); a stop whose tilt is larger than the budget
  # teaches no motion tilt drift.
  # Unit: rad/s. Range: >= 0.
  tilt_drift_allowance_rad_s: 0.002

  # Statistical detector: during motion, a window test that says rest while the horizontal force
  # stays constant this long is believed (a rest seen through a tilt error).
  # After long rotations the gyro attitude's tilt error can exceed any allowance, and an estimator
  # that never stops again is the worst failure. A smooth move changes its horizontal force (it
  # accelerates, then brakes); a rest seen through a tilt error keeps it constant.
  # The foot profile uses 0.3 s: a swing's force never stays constant that long, and a standing
  # pause after running strides (1-1.5 s) must pass before it ends.
  # Unit: s. Range: [0.001, 60].
  steady_force_still_s: 1.0

  # Statistical detector: until a motion's estimated speed first exceeds turning_max_speed_m_s, a
  # sample on which the gyro shows a turn below turning_max_rate_rad_s while the accelerometer alone
  # looks like rest and the force is near vertical in nav is a zero-velocity update (a hand turning
  # the device before it moves it).
  # A hand that takes hold of a device turns it before it moves it: the gyro sees the turn, so the
  # window test says moving, but the IMU hardly translates. On BROAD such handling lasts 0.1-0.9 s
  # before a move (the truth moves under 1 mm) and integrated 1-19 mm/s of velocity error that the
  # move then carried. No bias and no level are taken from these samples.
  # Range: true | false.
  zero_velocity_while_turning: true

  # Largest window-mean angular rate (less the gyro bias) of a turn in place that is taken as zero
  # velocity.
  # A turn at 0.05 rad/s about a point up to 0.1 m from the IMU moves it by at most 5 mm/s.
  # Unit: rad/s. Range: > 0.
  turning_max_rate_rad_s: 0.05

  # Once a motion's estimated speed exceeds this, it translates: no turn in place is taken as zero
  # velocity until the next rest.
  # Above the velocity error such handling integrates (up to about 0.02 m/s on BROAD), below the
  # speed of a move.
  # Unit: m/s. Range: > 0.
  turning_max_speed_m_s: 0.05

  # Time still before a bias is taken (the paper's t_stopMax).
  # Longer gives a better bias from more samples, but fewer rests qualify.
  # Unit: s. Range: [0.001, 3600].
  t_stop_max_s: 1.0

# -------------------------------------------------------------------------------------------------
# Alignment: roll, pitch and |g| from the mean specific force of the first rest. Yaw is not
# observable without a magnetometer: the start heading defines nav x.
alignment:
  # Rest needed before the first alignment, which takes roll, pitch and |g| from the mean specific
  # force over it, and the sensor noise the stillness thresholds are scaled by. Short, so that a
  # device moved soon after it starts (a headset put on, a foot already walking) aligns from the
  # little rest it has; the biases are refined at every later rest of t_stop_max_s.
  # Unit: s. Range: [0.01, 60].
  rest_s: 0.3

# -------------------------------------------------------------------------------------------------
# Bias: at each rest, the last rest_window still samples (the paper's N) give the zero biases of the
# accelerometer and the gyro, by their median (the paper) or a clipped mean (the default). At rest in one attitude, a horizontal accelerometer
# bias cannot be told apart from a roll/pitch error; only the component along gravity is cleanly
# observable. The bias taken in the navigation frame at rest is an "apparent acceleration" offset,
# right for short moves without large rotation. A residual bias b gives 1/2 * b * t^2 of position
# error: 0.01 m/s^2 gives 0.5 m after 10 s, which is why every pose says how long it has been since
# the last rest.
bias:
  # Number of most recent still samples that give the biases, by median or clipped mean (the
  # paper's N).
  # The paper gives no value. 4096 samples is 4 s at 1 kHz, 14 s at 286 Hz: with the clipped mean
  # it beat 2048 on both BROAD trials at 2, 3 and 5 s and on the simulated circle (the bias
  # estimate's noise), and a consumer gyro's bias hardly moves in that time; see docs/estimator.md.
  # Formerly bias.median_window, a name still read (with a notice to use this one).
  # Unit: samples. Range: [1, 1000000].
  rest_window: 4096

  # How a rest's samples give the biases: clipped_mean (the mean of the samples within 4 robust
  # spreads of the median) or median (the seed paper's).
  # A sensor's output is quantised, and so is the median of its samples: a phone gyro's step is
  # 0.06 deg/s, and a median can be off by half of it. The mean of the samples near the median is
  # not tied to the step and ignores the same spikes the median does.
  # Range: clipped_mean | median.
  estimator: clipped_mean

  # A rest whose robust spread exceeds this multiple of the first-rest noise is not trusted for a
  # bias.
  # Range: > 0.
  max_spread_ratio: 3.0

  # A rest whose gyro centre differs from the bias in use by more than this (beyond both
  # estimates' standard errors) is a slow rotation, not a bias change, and is not taken for the
  # gyro bias.
  # A gyro's bias moves by its instability and with temperature, far below 0.01 rad/s (0.57 deg/s)
  # between two rests of one session; a foot rolling through its stance or a hand turning slowly
  # shows a gyro mean of 0.05-0.15 rad/s, which taken as bias would turn the attitude by as much
  # for the rest of the motion. The rejection is published on the bias topic (accepted false).
  # Unit: rad/s. Range: [0, 10].
  max_gyro_change_rad_s: 0.01

# -------------------------------------------------------------------------------------------------
# Attitude: the gyro is integrated as a quaternion; at rests roll and pitch are pulled back to
# gravity. Yaw is never corrected (no magnetometer).
attitude:
  # While still, time constant with which roll and pitch are pulled toward gravity (0: reset at
  # once).
  # Unit: s. Range: [0, 3600].
  relevel_time_constant_s: 0.5

  # After a stop, roll and pitch are left to the gyro this long before the pull toward gravity
  # starts.
  # The stillness window cannot see the tail of a smooth deceleration (it changes the force slowly,
  # as a tilt would), so the first part of a rest still carries force that is no tilt. Keep it well
  # below the shortest rest that should be levelled (a foot's stance: see the foot profile).
  # Unit: s. Range: [0, 10].
  relevel_hold_s: 0.15

  # As a rest ages, the pull toward gravity slows from relevel_time_constant_s, at most to this time
  # constant.
  # A still device's level does not change, so the longer the rest the more of it the level may
  # average (the constant grows with the rest's age, a running mean). It stops growing at
  # sigma_a / (g * sigma_w) of the noise measured at the first rest, where the gyro's own noise
  # walks the attitude faster than more averaging helps (2.3 s for a STIM300-class unit, 1.4 s for
  # a phone-class one), and at this value, which bounds the lag behind a residual gyro bias's
  # drift. Values below relevel_time_constant_s leave that constant in force.
  # Unit: s. Range: [0, 3600].
  relevel_max_time_constant_s: 10.0

  # During motion, time constant of the accelerometer low-pass in a gyro-stabilised frame that the
  # published tilt follows (0: off; position never uses it).
  # Aiding the tilt with the accelerometer during motion would leak the acceleration of the motion
  # into the tilt, which is why position never uses this low-pass. Chosen on the ten BROAD trials
  # (half A, confirmed on half B, no trial worse): inclination RMSE during motion 0.96 deg with 5 s,
  # 0.91 with 4 s; 3 s and below start to lose on the slow translations (0.71 -> 0.74 deg).
  # Unit: s. Range: [0, 3600].
  tilt_lowpass_time_constant_s: 4.0

  # During motion, the published tilt may move away from the gyro attitude as fast as the gyro's
  # tilt can drift: the standard error of its bias plus this fraction of the angular rate
  # (scale-factor and axis-misalignment error).
  # Or the tilt drift rate measured at this device's stops (gravity mismatch over motion time), or
  # tilt_correction_max_rate_rad_s, if either is larger. A smooth move's sustained acceleration
  # would otherwise leak into the low-pass: a translation without rotation leaves only the bias
  # term (about 2e-5 rad/s for a STIM300-class gyro after a 4 s rest), while a hand-held
  # rotation allows more. 0.005 is the low end of the consumer MEMS class (scale-factor error
  # 0.5-1 %, cross-axis sensitivity about 1 %): on BROAD 0.01 did as well, and on the simulated
  # +-45 deg swing of a phone-class unit it let more of the swing's accelerometer bias into the
  # tilt. A tactical-grade unit may set 0.001.
  # Range: [0, 1].
  gyro_rate_error_fraction: 0.005

  # The published tilt may always move away from the gyro attitude at least this fast.
  # A floor under the rate above; 0: none.
  # Unit: rad/s. Range: >= 0.
  tilt_correction_max_rate_rad_s: 0.0

  # Learn from the tilt each motion leaves at the next rest (the gravity mismatch) and remove it
  # during later motions, as motion_tilt_model takes it.
  # On hand-moved MEMS IMUs a tilt drift appears only during motion, larger than any change of the
  # gyro bias between rests.
  # Range: true | false.
  learn_motion_tilt_drift: true

  # What that tilt is taken for: drift (a drift rate in nav, the tilt over the motion's duration)
  # or gyro_errors (the gyro's scale-factor and axis-misalignment error, seen through the rates
  # turned, and a drift at no rate, learned together by least squares over the rests).
  # On BROAD the tilt after a motion is 0.05-0.3 % of the angle turned through, the signature of
  # rate errors: gyro_errors halves the error of fast-turning trials at 3 s and loses on slow
  # translations (docs/estimator.md).
  # Range: drift | gyro_errors.
  motion_tilt_model: drift

  # motion_tilt_model gyro_errors: prior standard deviation of the drift at no rate (the rate
  # errors' prior is gyro_rate_error_fraction).
  # Unit: rad/s. Range: [1e-06, 1].
  tilt_drift_prior_rad_s: 0.002

  # After a motion, the rest must last this long before the tilt the motion left is measured
  # against the rest's mean force, which also gives the rest's gravity.
  # Half a second of samples measures the tilt far better than one stillness window; a foot's
  # stance is shorter (config/profiles/foot_mounted.yaml).
  # Unit: s. Range: [0.001, 60].
  rest_compare_s: 0.5

# -------------------------------------------------------------------------------------------------
# Integration: specific force, rotated to nav with gravity removed, is integrated twice to position
# between rests; at each rest the velocity is set to zero.
integration:
  # At a stop, where the true velocity is zero, remove the position error implied by the velocity
  # error, assuming it grew linearly from the motion's restart to the moment the stop is detected.
  # This is causal: it happens at the moment the stop is detected. Where in the stillness test's
  # lag the motion ended is not known (its window still holds a hand's last deceleration or a
  # foot's heel strike), so the ramp spans it: holding the error constant there removed too much
  # (PyShoe median 0.132 -> 0.091 m, docs/accuracy.md).
  # Range: true | false.
  dedrift_at_stop: true

  # At motion start, the integration restarts this long before the stillness test's own lag
  # (window_s, or two step_s for the paper detector).
  # A smooth start (acceleration rising from zero, as a hand or a head moves) has moved the device
  # before the window test can see it, and the velocity it gained then would be lost for the whole
  # motion: 2-4 mm/s on the simulated vertical circle, 10-20 mm by its end. Restarting earlier
  # costs only the noise of the rest samples it adds. The biases are still cut off at the lag.
  # Unit: s. Range: [0, 1].
  onset_margin_s: 0.025

  # At a stop, a height within this of the previous stop's is taken for the same level floor and
  # the position put at that height (0: off).
  # For a foot-mounted IMU (config/profiles/foot_mounted.yaml): its stances on a level floor are at
  # one height, and the height error each stride's integration leaves (1-3 cm a stride on the x-io
  # walk, of either sign) adds up over a walk. A stair's riser (0.1-0.2 m) is above any sensible
  # value and kept; a ramp rising less than this in one stride is flattened. Off by default: a
  # hand-held or head-worn device is set down at any height.
  # Unit: m. Range: [0, 1].
  level_floor_step_m: 0.0

# -------------------------------------------------------------------------------------------------
# Uncertainty: the pose's covariance (position, velocity and attitude variances per nav axis on the
# pose topic) grows from the noise measured at the first rest, the gyro bias's standard error,
# attitude.gyro_rate_error_fraction and these sensor bounds; it is cut back at each zero-velocity
# update (velocity) and re-levelling (tilt). docs/estimator.md shows how each source reaches the
# pose and how the covariance was checked against the simulator's truth.
uncertainty:
  # One standard deviation of a horizontal accelerometer bias, which at rest cannot be told from a
  # tilt: the absolute tilt's uncertainty (bias / g), and an acceleration error as the device turns
  # away from the rest's attitude. 0.1: consumer MEMS after factory trim.
  # A datasheet's zero-g offset is a bound: a uniform +-B has a standard deviation of B / sqrt(3).
  # Unit: m/s^2. Range: [0, 10].
  horizontal_accel_bias_m_s2: 0.1

  # One standard deviation of the accelerometer's scale-factor and axis-misalignment error, as a
  # fraction of the acceleration. The gyro's is attitude.gyro_rate_error_fraction.
  # Range: [0, 1].
  accel_scale_error: 0.005

# -------------------------------------------------------------------------------------------------
# Mount: where the IMU sits on what the client tracks (a head, a robot's base). The pose published
# (position, velocity, attitude, angular rate, covariance) is that body's; the estimator itself works
# in the IMU's axes, and the nav frame stays the IMU's (origin: the IMU at the first alignment).
# All zero: the IMU's own pose.
mount:
  # The body's axes in the IMU's axes, R_imu_body = Rz(yaw) Ry(pitch) Rx(roll): roll.
  # Unit: deg. Range: [-180, 180].
  roll_deg: 0.0

  # The body's axes in the IMU's axes: pitch.
  # Unit: deg. Range: [-90, 90].
  pitch_deg: 0.0

  # The body's axes in the IMU's axes: yaw.
  # Unit: deg. Range: [-180, 180].
  yaw_deg: 0.0

  # The body's origin from the IMU, along the IMU's x axis.
  # A headset's IMU sits a few centimetres from the point between the eyes a renderer wants.
  # Unit: m. Range: [-100, 100].
  lever_x_m: 0.0

  # The body's origin from the IMU, along the IMU's y axis.
  # Unit: m. Range: [-100, 100].
  lever_y_m: 0.0

  # The body's origin from the IMU, along the IMU's z axis.
  # Unit: m. Range: [-100, 100].
  lever_z_m: 0.0

# -------------------------------------------------------------------------------------------------
# Service: settings of the DDS service only (the core and the offline tools ignore them). Devices
# are told apart by their id; each has its own estimator.
service:
  # DDS domain the service joins.
  # 232 is the largest domain id the standard RTPS port mapping allows.
  # Range: [0, 232].
  domain_id: 0

  # Fast DDS XML QoS profile file; empty: the shipped config/imupos_qos.xml.
  # Range: a file path, or empty.
  qos_profile_file: ""

  # Where the service's DDS traffic may go: the participant profile imupos_participant_<name> of
  # the QoS file. Shipped: network (shared memory and UDP on every interface), network_udp (UDP
  # only, for containers), loopback and loopback_udp (this host only: tests, benchmarks, a
  # one-machine demo).
  # The clients take the same names (--dds-profile); a service and its clients must be on
  # profiles that can reach each other (a loopback profile reaches only this host).
  # Range: a name of a-z, 0-9 and _.
  dds_profile: "network"

  # The only interfaces the service's DDS traffic over UDP may use, by address (192.168.1.20,
  # 127.0.0.1): no UDP socket is bound, no multicast group joined and no locator announced on any
  # other; shared memory is not affected. Applies to a profile whose UDPv4 transport has no
  # allow-list of its own (network, network_udp); each address must be on an interface of this host
  # when the service starts. Empty: the profile's own choice (network: every interface).
  # Use it wherever the host has interfaces DDS must not reach, above all with host networking: the
  # address of the network the devices are on, and 127.0.0.1 for clients on this host. The clients
  # take the same list (--dds-interfaces). A bad address stops the service at load (this key) or at
  # start (an address no interface of this host has), never silently: Fast DDS itself would drop it
  # without a word. docs/security.md, "Network exposure".
  # Range: IPv4 addresses of this host, comma-separated, or empty.
  dds_interfaces: ""

  # DDS ownership strength of the service's pose, bias and stillness writers: of several services
  # on one domain, subscribers take each device's outputs from the strongest one alive (hot
  # standby; equal strengths: the lower writer GUID).
  # A standby is a second service on the same domain and IMU topics with a lower strength: it
  # computes the same outputs from the same readings, and its poses are received once the active
  # one is gone (docs/topics.md, "Hot standby"). The status topic is not owned: every service
  # publishes its own, under its --service-id.
  # Range: [0, 1000000].
  ownership_strength: 100

  # Liveliness lease the service's pose, bias and stillness writers promise, asserted every quarter
  # of it: a service that dies is passed over for the next strongest once the subscribers' own
  # lease runs out; the service refuses a lease longer than its QoS file's reader profiles ask for,
  # whose readers would not match.
  # The shipped reader profiles ask for 0.1 s: a killed service's poses stop and the standby's are
  # received within about that (a pose gap of 0.1 s in the hot standby test).
  # Unit: s. Range: [0.02, 3600].
  liveliness_lease_s: 0.1

  # Readings the hand-over queue between the DDS threads and the worker holds; a device may hold an
  # equal share of it (capacity / (devices with readings queued + 1)).
  # 16384 readings are 0.25 s of 64 devices at 1 kHz, far more than the worker lags behind in steady
  # state; a longer stall, or one device's burst beyond its share, is dropped and counted
  # (samples_queue_overflow, and queue_dropped on the device whose readings they were).
  # Unit: readings. Range: [16, 4194304].
  queue_capacity: 16384

  # When the hand-over queue is empty the worker keeps polling it this long before it sleeps: a
  # reading that comes meanwhile is taken without a thread wake-up (lower latency), at the cost of
  # a core busy for up to this long after each pass. It helps only when it covers the gap
  # between readings (1000 at 1 kHz: docs/performance.md); a shorter spin runs out and takes CPU
  # from the DDS threads. 0: it sleeps at once.
  # docs/performance.md, "Finding a stall": a spin measured against none.
  # Unit: us. Range: [0, 10000].
  worker_spin_us: 0

  # When the worker is idle (between passes, nothing queued or in its hands), a reading of a device
  # already held is stepped on the DDS receive thread that brought it and its pose written from
  # there: no thread hand-off, so no wake-up on the way (lower latency for a few devices). Whenever
  # the worker is busy, and for a new device, a reading is queued as without it, so under load
  # nothing changes. false: every reading goes through the hand-over queue.
  # docs/performance.md, "Stepping on the receive thread": measured against the hand-off.
  # Range: true | false.
  step_on_receive: false

  # Largest number of devices served at once, each with its own estimator.
  # Unit: devices. Range: [1, 100000].
  max_devices: 64

  # Memory one device's estimator may hold: its windows (stillness.window_s, bias.rest_window) are
  # sized at start and checked against it, so that max_devices estimators fit the host.
  # The default caps 1024 devices at 2 GiB; the default windows need about 0.73 MiB, the paper
  # detector's (two 0.5 s steps of history, and the rest window's samples of its 1 s lag, at up
  # to 4 kHz) about 1.23 MiB.
  # Unit: MiB. Range: [0.01, 4096].
  device_memory_mb: 2.0

  # A device silent this long is reported stale.
  # Unit: s. Range: [0.01, 86400].
  stale_after_s: 2.0

  # A device's readings come from one writer, its owner: another writer's readings are refused and
  # counted while the owner has sent within this long; after that (or at once when the owner's
  # writer left DDS) the other writer takes the device over.
  # A publisher that restarts cleanly leaves DDS first, so its new writer takes over at once; one
  # that crashed is replaced after this silence. A second publisher on a running device's id (a
  # mistake or an attack) is counted in foreign_readings and can neither feed nor reset it.
  # Unit: s. Range: [0, 86400].
  writer_takeover_s: 2.0

  # Where each device's learned state (noise, biases, heading, position, last sequence number) is
  # kept across restarts, one file per device written atomically; a restarted service resumes a
  # device from it. Empty: nothing is kept.
  # A resumed device's pose is valid after its first rest of stillness.min_still_s (instead of
  # alignment.rest_s), in the same nav frame as before (origin and heading kept), with the
  # noise and biases it had learned. Readings between the saved state
  # and the first one after the restart are counted on the device (outage_readings). The
  # directory is created if missing; one that cannot be written stops start-up.
  # Range: a directory path, or empty.
  state_dir: ""

  # A device's learned state is written at most this often (and when it is released or the
  # service stops).
  # After a crash (SIGKILL) the state is at most this old: the readings since are counted as
  # outage readings although the service had taken them.
  # Unit: s. Range: [0.05, 3600].
  state_save_period_s: 1.0

  # A saved state older than this is not used: the device starts over.
  # Unit: s. Range: [0, 1000000].
  state_max_age_s: 3600.0

  # A device silent this long is released and its estimator freed.
  # It must not be shorter than stale_after_s.
  # Unit: s. Range: [0.01, 604800], >= service.stale_after_s.
  release_after_s: 30.0

  # Poses published per second and device (0: a pose for every accepted sample; else at least
  # 0.01).
  # A nonzero rate decimates the poses; the estimator still uses every sample.
  # Unit: Hz. Range: [0, 4000].
  pose_rate_hz: 0.0

  # Where poses go: pose (imupos/pose, a message per pose), pose_batch (imupos/pose_batch, a
  # device's consecutive poses per message: far fewer messages for many devices at high rates) or
  # both.
  # Range: pose | pose_batch | both.
  pose_output: pose

  # Poses per imupos/pose_batch message at most; a batch also goes out as soon as the service has
  # no more readings queued, so it never waits for readings.
  # Range: [1, 64].
  pose_batch_max: 64

  # Period of the status topic.
  # Unit: s. Range: [0.01, 3600].
  status_period_s: 1.0

  # Least severe log messages written: error, warn, info or debug.
  # Range: error | warn | info | debug.
  log_level: info

# -------------------------------------------------------------------------------------------------
# ROS 2: the service's interoperability with ROS 2 (docs/ros2.md), off by default. When enabled,
# each device of ros2.devices is read from a sensor_msgs/Imu topic and its estimate written as
# nav_msgs/Odometry and geometry_msgs/PoseStamped, with ROS 2's DDS topic names (rt/...) and type
# names (sensor_msgs::msg::dds_::Imu_), so that ROS 2 nodes, ros2 topic echo, RViz and Foxglove
# see them. The native imupos/* topics are published as always.
ros2:
  # Whether the service also reads sensor_msgs/Imu and writes nav_msgs/Odometry and
  # geometry_msgs/PoseStamped on ROS 2 topic and type names, for the devices of ros2.devices
  # (which must then name at least one).
  # The service refuses to start when enabled with no device listed.
  # Range: true | false.
  enabled: false

  # ROS namespace of the topics: a device's are /<namespace>/<device>/imu, .../odom and .../pose
  # (empty: /<device>/...).
  # Range: a ROS name (tokens of letters, digits and _ joined by /), or empty.
  namespace: "imupos"

  # The devices served over ROS 2, comma-separated (imu0, imu1): each reads sensor_msgs/Imu from
  # /<namespace>/<device>/imu, or from the topic given as imu0=/camera/imu (a relative one is
  # under the namespace), and writes its odom and pose; a device may also be fed on imupos/imu.
  # ROS Imu messages carry no sequence number: the service counts losses from the DDS writer's
  # own sample sequence (seq_missing of the device), which sees what was lost on the way but not
  # what a ROS driver dropped before writing.
  # Range: device ids, comma-separated, each optionally =<ROS topic>.
  devices: ""

  # header.frame_id of the odom and pose outputs: the nav frame (z up, x the start heading);
  # {device} is replaced by the device id.
  # Range: text without white space, not empty.
  frame_id: "odom"

  # child_frame_id of the odom output: the body (sensor) frame, in which its twist is given;
  # {device} is replaced by the device id.
  # Range: text without white space, not empty.
  child_frame_id: "{device}"

  # Variance of each axis of the angular rate in the odom output's twist covariance (the
  # estimator models no rate uncertainty): 1e-4 is a 0.01 rad/s standard deviation, an
  # uncalibrated MEMS gyro's bias.
  # Unit: rad^2/s^2. Range: [0, 100].
  angular_rate_var_rad2_s2: 0.0001

# -------------------------------------------------------------------------------------------------
# Security: DDS Security of the service's participant (docs/security.md), off by default (the
# open local demo: any participant on the domain may publish readings and read poses). When
# enabled, discovery, liveliness and every imupos topic are authenticated and encrypted, and each
# participant may only publish and read what its signed permissions grant. scripts/security.sh
# makes every file below into one directory DIR; the clients take the same files with
# --security-dir DIR --identity NAME.
security:
  # Whether the service's participant uses DDS Security (authentication, access control and
  # encryption with the files below, which must then all be readable): only participants with a
  # certificate of the identity CA and permissions signed by the permissions CA match it.
  # Range: true | false.
  enabled: false

  # PEM certificate of the CA that signs the participants' identities (scripts/security.sh:
  # DIR/identity_ca.pem).
  # Range: a file path, or empty.
  identity_ca: ""

  # PEM certificate of the service's identity, signed by the identity CA (DIR/service/cert.pem).
  # Range: a file path, or empty.
  identity_certificate: ""

  # PEM private key of that certificate, without passphrase (DIR/service/key.pem): the service's
  # secret.
  # Range: a file path, or empty.
  private_key: ""

  # PEM certificate of the CA that signs the governance and the permissions
  # (DIR/permissions_ca.pem); Fast DDS 2.9.1 wants it apart from the identity CA.
  # Range: a file path, or empty.
  permissions_ca: ""

  # S/MIME-signed governance document: what the domain protects (DIR/governance.p7s).
  # Range: a file path, or empty.
  governance: ""

  # S/MIME-signed permissions of the service: the topics it may publish and read
  # (DIR/service/permissions.p7s).
  # Range: a file path, or empty.
  permissions: ""

  # Whether, with security.enabled, a reading on imupos/imu or imupos/imu_batch is refused (and
  # counted in the status) unless its device_id is the one its writer's partition device/<id>
  # names: scripts/security.sh grants each device identity its own partition only, so a device
  # cannot write another's readings. A writer in no device/ partition is not bound (only an
  # identity granted such a partition can make one).
  # Range: true | false.
  bind_device_ids: true

# -------------------------------------------------------------------------------------------------
# Health: files the service's worker thread keeps up to date, for a container's health check or a
# supervisor (docker/healthcheck.sh reads them; docs/operations.md). Liveness and readiness are
# separate: a live service may not be ready yet (no status published), a ready one may hang later.
health:
  # Liveness: the worker thread rewrites this file every health.heartbeat_period_s with the time
  # (CLOCK_BOOTTIME, ms) and the service's pid, and removes it at a clean stop; a stale file means
  # the worker is stuck or the service gone. Empty: none.
  # The container configuration (docker/config/imupos-container.yaml) sets /tmp/imupos-heartbeat.
  # Range: a file path, or empty.
  heartbeat_file: ""

  # How often the worker rewrites health.heartbeat_file.
  # Unit: s. Range: [0.05, 60].
  heartbeat_period_s: 1.0

  # Readiness: written (with the pid) once the DDS participant is up and the first status is
  # published, removed at a clean stop. Empty: none.
  # Range: a file path, or empty.
  ready_file: ""

# -------------------------------------------------------------------------------------------------
# Metrics: a Prometheus endpoint (prometheus-cpp), off by default. The worker hands its counters
# over once per service.status_period_s without waiting for a scrape; docs/operations.md lists
# the metric names and a scrape configuration.
metrics:
  # Whether the service serves Prometheus metrics over HTTP at metrics.listen: the status counters
  # per device and service-wide, queue depth, the worker's latency histogram and publish errors.
  # Range: true | false.
  enabled: false

  # Where the metrics endpoint listens (HTTP, path /metrics): 127.0.0.1:9464 (loopback, the default)
  # keeps it on this host; 0.0.0.0:9464 serves every interface; port 0: one the system picks
  # (logged).
  # Range: address:port.
  listen: "127.0.0.1:9464"

# -------------------------------------------------------------------------------------------------
# Fleet: many services on one DDS domain sharing the devices, each device served by exactly one
# (docs/scaling.md). Off by default: a service serves every device it hears. Each member's
# service id (imupos-service --service-id) must be unique in the fleet.
fleet:
  # Whether this service shares the devices with the other members of its fleet: each reads only
  # the readings of the device-id buckets it owns (a content-filtered topic), the owners chosen by
  # rendezvous hashing over the live members' service ids; off: it serves every device.
  # Range: true | false.
  enabled: false

  # The fleet this service is a member of: heartbeats of another fleet's members on the same
  # domain are ignored.
  # Range: 1 to 31 characters.
  name: "imupos"

  # Buckets the device ids are hashed into, the unit of ownership: every member must use the same
  # number (a member announcing another is logged and left out); a few times the most members
  # expected keeps the shares even.
  # Unit: buckets. Range: [1, 256].
  buckets: 64

  # How often the service announces itself on imupos/fleet.
  # Unit: s. Range: [0.02, 10].
  heartbeat_period_s: 0.2

  # A member with no heartbeat for this long is gone and its buckets go to the others: the longest
  # a killed member's devices go unserved, besides the takeover itself.
  # Unit: s. Range: [0.05, 60], >= 2 x fleet.heartbeat_period_s.
  lease_s: 1.0

  # How long a member keeps serving a bucket it lost to a new member, so that the new owner reads
  # before the old one stops: a brief overlap rather than a hole.
  # Unit: s. Range: [0, 10].
  handoff_s: 0.5
