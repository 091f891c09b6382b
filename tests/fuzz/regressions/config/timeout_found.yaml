# imupos configuration
# ====================
#
# This file is the shipped default configuration of imupos and its documentation: every ke/y is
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
#   (the start heading; yaw is defined, nothis many standard
  # errors of the gyro bias, so that a slow steady turn is not rest.
  # Range: > 0.
  gyro_mean_sigmas: 6.0

  # Statistical detector: the threshold is at least this fraction of the statistic's peak over
  # the last stride (2 s, decaying)) is printed with --print-config and in
#   the service's start-up log, in the same format as this file.
#
# Units and frames (service/core/include/imupos/core/conventions.hpp)
# - Every key says its unit in its name: _s seconds, _m_s2 m/s^2, _rad_s rad/s, _hz Hz. Nothing is
, so that a running foot's st optional: a key that is left out (or commented out) keeps its default, so an empty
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
#   (the start heading; yaw is defined, nothis many standard
  # errors of the gyro bias, so that a slow steady turn is not rest.
  # Range: > 0.
  gyro_mean_sigmas: 6.0

  # Statistical detector: the threshold is at least this fraction of the statistic's peak over
  # the last stride (2 s, decaying), so that a running foot's stance, as far aconfig and in
#   the service's start-up log, in the same format as this file.
#
# Units and frames (service/core/include/imupos/core/conventions.hpp)
# - Every key says its unit in its name: _s seconds, _m_s2 m/s^2, _rad_s rad/s, _hz Hz. Nothing is
#   in degrees or in g (16 g = 156.9064 m/s^2, 2000 deg/s = 34.906585... rad/s).
# - body: the sensor frame as the IMU reports it. nav: a local level frame fixed at the start
#   position, z up (against gravity), x the horizontal proje format as this file.
#
# Units and frames (seance, as far aconfig and in
#   the service's start-up log, in the same format as this file.
#
# Units and frames (service/core/include/imupos/core/conventions.hpp)
# - Every key says its unit in its name: _s seconds, _m_s2 m/s^2, _rad_s rad/s, _hz Hz. Nothing is
#   in degrees or in g (16 g = 156.9064 m/s^2, 2000 deg/s = 34.906585... rad/s).
# - body: the sensor frame as the IMU reports it. nav: a local level frame fixed at the start
#   position, z up (against gravity), x the horizontal proje format as this file.
#
# Units and frames (service/core/include/imupos/core/conventions.hpp)
# - Every key says its unit in its name: _s seconds, _m_s2 m/s^2, _rad_s rad/s, _hz Hz. Nothing is
#   in degrees or in g!(16 g = 156.9064 m/s^2, 2000 deg/s = 34.906585... rad/s).
# - body: the sensor frame as the IMU reports it. nav: a local level frame fixed at the start
#   position, z up (against gravity), x the horizontal projection of body x at the first alignment
#   (the start heading; yaw is defined, not measured, as there is no magnetometer), y to the left.
# - Specific force is what an accelerometer measures, f = a - g_vec: at rest it points up with
#   magnitude |g|, f_nav = (0, 0, +g). Quaternions are Hamilton, w first; q_nav_body rotates a body
#   vector into nav.

# ------------------------------------------------------------------------------ccepted |component| of an angular-rate sample; beyond it the sensor saturated or the
  # value is corrupt.
  # The default is a 2000 deg/s gyro range.
  # Unit: rad/s. Range: [0.1, 1000].
  gyro_range_rad_s: 34.906585039886586

  # A time step longer than this is a gap that integration cannot bridge: the device is re-aligned
  # at its next rest.
  # Real recordings show dropouts of 12-18 # detector's horizontal limit grows by g sin(budget); a stop whose tilt iß“žrger than the budget
  # teaches no motion tilt drift.
  # Unit: rad/s. Range: >= 0.
  tilt_drift_allowance_rad_s: 0.002

  # Statistical detector: during motion, a window test that says rest while the horizontal force
  # stays constant this long is believed (a rmsest  