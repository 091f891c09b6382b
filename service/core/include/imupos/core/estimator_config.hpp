// Settings of the per-device estimator. The defaults here are the only place a default is
// declared; imupos::config binds each member to a YAML key with its range, unit and text.
#pragma once

#include <cstdint>

namespace imupos::core {

// Which stillness test decides rest.
enum class DetectorKind : std::uint8_t {
  kStatistical = 0,  // accelerometer and gyro together over a window, relative to measured noise
  kPaper,            // the seed paper's |a_i - a_(i-1)| > a_dot_max on step means
};
const char* ToString(DetectorKind kind);

// What the tilt a motion leaves at the next rest is taken for (attitude.motion_tilt_model).
enum class MotionTiltModel : std::uint8_t {
  kDrift = 0,   // a nav-frame drift rate, tilt over time (Levelling)
  kGyroErrors,  // the gyro's scale-factor and misalignment error and a drift (GyroCalibration)
};
const char* ToString(MotionTiltModel model);

// How a rest's samples give the biases.
enum class BiasEstimatorKind : std::uint8_t {
  kClippedMean = 0,  // mean of the samples within kClipSpreads robust spreads of the median
  kMedian,           // the seed paper's median
};
const char* ToString(BiasEstimatorKind kind);

struct GateConfig {
  // Largest |component| accepted; beyond it the sensor saturated or the value is corrupt.
  double accel_range_m_s2 = 16.0 * 9.80665;                           // a 16 g accelerometer range
  double gyro_range_rad_s = 2000.0 * 3.14159265358979323846 / 180.0;  // 2000 deg/s
  // A time step longer than this is a gap: integration cannot bridge it, the device is
  // re-aligned at its next rest. Real files show 12-18 ms dropouts at 400 Hz, which are bridged.
  double max_gap_s = 0.1;
};

struct StillnessConfig {
  DetectorKind detector = DetectorKind::kStatistical;

  // --- the paper's test ---
  // a_i is the mean body-frame specific-force vector over step i (step_s long); motion when
  // |a_i - a_(i-1)| > a_dot_max. A raw sample difference would exceed 1.5e-3 m/s^2 on every
  // sample of any real sensor; over a step of n samples the noise of the difference is
  // sigma * sqrt(2 / n).
  double a_dot_max_m_s2 = 1.5e-3;
  double step_s = 0.5;
  // The difference of two step means of n samples has noise sigma * sqrt(2 / n) per axis; a limit
  // below it never sees a rest. When true the limit in use is raised to the 99th percentile of
  // that noise (measured at the first rest; the bootstrap accelerometer limit before it) and the
  // stillness topic says so (threshold_raised). When false the configured limit is used as given.
  bool raise_a_dot_max_to_noise = true;

  // --- the statistical test ---
  // Over a sliding window: mean of |a - g_dir * g|^2 / sigma_a^2 + |w - b_g|^2 / sigma_w^2 per
  // sample, divided by 6 so that rest averages 1. sigma_a, sigma_w are measured at the first rest.
  double window_s = 0.1;
  double threshold = 3.0;  // in units of the rest average
  // The gyro mean over the window must also stay within this many standard errors of the bias:
  // a slow steady turn has small per-sample energy but a mean the window sees clearly.
  double gyro_mean_sigmas = 6.0;
  // Gait-adaptive threshold: at least this fraction of the statistic's recent peak (a decaying
  // maximum over about a stride, kGaitPeakMemoryS). A running foot's swing peaks hundreds of
  // times above a walking one's, and so does its stance; 0 keeps the fixed threshold.
  double gait_threshold_fraction = 0.0;
  // Noise floors: a quantised or very quiet sensor must not give a zero sigma.
  double accel_noise_floor_m_s2 = 2e-3;
  double gyro_noise_floor_rad_s = 2e-4;
  // Before the first rest is measured: absolute limits (a hand-held phone at rest passes).
  double bootstrap_accel_std_m_s2 = 0.25;
  double bootstrap_gyro_rad_s = 0.05;

  // After a motion, the test must say rest this long before the state is still (either detector).
  // Brief pauses inside a hand move are not rests; a foot's stance phase is shorter than 0.3 s.
  double min_still_s = 0.1;
  // An accelerometer cannot tell constant velocity from rest, so a "rest" claimed while the
  // estimated speed is above fast_speed_m_s (far above the velocity drift between stops) must
  // hold for fast_min_still_s instead: the middle of a smooth hand move is not a stop.
  double fast_speed_m_s = 0.25;
  double fast_min_still_s = 0.5;

  // The window test cannot see a smooth sustained acceleration (the specific force only turns,
  // as it would under a tilt). The gyro says whether the body turned: a rest also needs the
  // window-mean specific force, rotated to nav by the gyro attitude, to be this close to vertical
  // (horizontal part, m/s^2), widened by the tilt the gyro may have drifted since the last stop.
  // Applies to the statistical detector.
  double horizontal_accel_limit_m_s2 = 0.1;
  double tilt_drift_allowance_rad_s = 0.002;
  // After long rotations the gyro attitude's tilt error can exceed any allowance, and an
  // estimator that never stops again is the worst failure. A rest seen through a tilt error has
  // a signature a smooth move lacks: the window test says rest and the horizontal force stays
  // constant (within horizontal_accel_limit_m_s2). Held for this long, that is believed.
  double steady_force_still_s = 1.0;
  // A hand takes hold of a device and turns it before it moves it: the gyro sees the turn, so
  // the device is moving for the window test, but the IMU hardly translates (BROAD: 0.1-0.9 s of
  // such handling before a move, the truth moving under 1 mm while the integrated velocity
  // reached 1-19 mm/s). Until the motion's estimated speed first exceeds turning_max_speed_m_s,
  // a sample on which the gyro shows a turn while the window's accelerometer alone looks like
  // rest, its gyro mean (less the bias) is below turning_max_rate_rad_s and its force is near
  // vertical in nav (the first force gate) is a zero-velocity update: the integration restarts
  // there at zero velocity. No bias and no level are taken (the device is turning). Statistical
  // detector only.
  bool zero_velocity_while_turning = true;
  // A turn about a point up to 0.1 m from the IMU at 0.05 rad/s moves it by at most 5 mm/s.
  double turning_max_rate_rad_s = 0.05;
  // Above the velocity such handling integrates (up to about 0.02 m/s on BROAD), below a move's.
  double turning_max_speed_m_s = 0.05;

  // Time still before a bias is taken (the paper's t_stopMax).
  double t_stop_max_s = 1.0;
};

struct AlignmentConfig {
  // Rest needed before the first alignment (roll, pitch and |g| from its mean).
  double rest_s = 0.3;
};

struct BiasConfig {
  // The median of a quantised signal is itself quantised (a phone gyro's step is 0.06 deg/s);
  // the mean of the samples near the median is not, and keeps the median's immunity to spikes.
  BiasEstimatorKind estimator = BiasEstimatorKind::kClippedMean;
  // The paper's N (it gives no value): the last N still samples give the biases, by median or
  // clipped mean (key bias.rest_window, formerly bias.median_window). 4096 is 4 s at 1 kHz, 14 s
  // at 286 Hz: long enough that the estimate's noise is small against a consumer part's bias
  // instability, short enough to follow it.
  std::int32_t rest_window = 4096;
  // A rest whose robust spread exceeds this multiple of the first-rest noise is not trusted.
  double max_spread_ratio = 3.0;
  // A gyro bias moves slowly (bias instability, temperature): a rest whose gyro centre is
  // further than this from the bias in use, beyond both estimates' standard errors, is a
  // rotation seen as a rest (a foot rolling in its stance, a slow turn) and not taken.
  double max_gyro_change_rad_s = 0.01;
};

struct AttitudeConfig {
  // While still, pull roll and pitch toward gravity with this time constant (0: hard reset).
  double relevel_time_constant_s = 0.5;
  // After a stop, roll and pitch are left to the gyro for this long before re-levelling starts:
  // the window test cannot see the tail of a smooth deceleration, and its force is no tilt.
  double relevel_hold_s = 0.15;
  // As a rest ages the pull slows (a running mean of the rest's level) until the gyro's measured
  // noise would walk the attitude faster than averaging helps, and never beyond this constant.
  double relevel_max_time_constant_s = 10.0;
  // During motion the published tilt follows a low-pass of the accelerometer in a
  // gyro-stabilised frame with this time constant (0 switches it off). Position never uses it.
  double tilt_lowpass_time_constant_s = 4.0;
  // The published tilt may move away from the gyro attitude no faster than the gyro's tilt can be
  // drifting: the standard error of its bias estimate, plus this fraction of the angular rate
  // (the rate error of scale factor and axis misalignment; 0.5 %: the low end of consumer MEMS),
  // or the drift rate measured at this device's stops, or this floor, whichever is largest. A
  // smooth move's acceleration would otherwise leak into the low-pass.
  double gyro_rate_error_fraction = 0.005;
  double tilt_correction_max_rate_rad_s = 0.0;
  // Learn from the tilt each motion leaves at the next rest and remove it in later motions.
  bool learn_motion_tilt_drift = true;
  // What that tilt is taken for. kDrift: a drift rate in nav (tilt over time; the default).
  // kGyroErrors: the gyro's scale-factor and axis-misalignment error (through the rates turned)
  // and a drift at no rate (GyroCalibration); better where devices turn fast and often, worse
  // after slow motions on BROAD (docs/estimator.md).
  MotionTiltModel motion_tilt_model = MotionTiltModel::kDrift;
  // kGyroErrors: the prior of the drift at no rate (one standard deviation): as large as a gyro
  // of this kind may drift beside its rate errors once its bias was taken at rest.
  double tilt_drift_prior_rad_s = 0.002;
  // After a motion, the rest must last this long before the tilt it left is measured against the
  // rest's mean force (tilt drift above) and the rest's own gravity is taken from that mean.
  double rest_compare_s = 0.5;
};

struct IntegrationConfig {
  // At a stop the velocity error is known (true v = 0); assuming it grew linearly from the
  // motion's restart to the stop's detection, remove the position error it implies then.
  bool dedrift_at_stop = true;
  // At a stop, a height within this of the previous stop's is the same level floor: put at that
  // height (0: off; the foot profile's stances).
  double level_floor_step_m = 0.0;
  // At motion start the integration restarts this long before the stillness test's own lag: a
  // smooth start moves the device before the window test can see it.
  double onset_margin_s = 0.025;
};

// The sensor's error bounds the pose's covariance grows with (drift_covariance.hpp), beside the
// noise measured at rest and attitude.gyro_rate_error_fraction. One standard deviation each.
struct UncertaintyConfig {
  // A horizontal accelerometer bias: at rest it cannot be told from a tilt, so it is the
  // absolute tilt's uncertainty (bias / g), and it leaks into the acceleration as the device
  // turns away from the rest's attitude. 0.1 m/s^2 (10 mg): a consumer MEMS part after its
  // factory trim (datasheets give +-40 mg untrimmed).
  double horizontal_accel_bias_m_s2 = 0.1;
  // The accelerometer's scale-factor and axis-misalignment error, a fraction of the motion's
  // acceleration.
  double accel_scale_error = 0.005;
};

// Where the IMU sits on what the client tracks (a head, a robot's base): the pose published is
// that body's. Zero everywhere (the default): the IMU's own pose.
struct MountConfig {
  // The body's axes in IMU axes: R_imu_body = Rz(yaw) Ry(pitch) Rx(roll).
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
  // The body's origin from the IMU, in IMU axes.
  double lever_x_m = 0.0;
  double lever_y_m = 0.0;
  double lever_z_m = 0.0;
};

struct EstimatorConfig {
  GateConfig gate;
  StillnessConfig stillness;
  AlignmentConfig alignment;
  BiasConfig bias;
  AttitudeConfig attitude;
  IntegrationConfig integration;
  UncertaintyConfig uncertainty;
  MountConfig mount;
};

}  // namespace imupos::core
