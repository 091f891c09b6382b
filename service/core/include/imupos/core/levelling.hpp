// Levelling: roll and pitch at rest, and the tilt drift of motions.
//   Re-levelling. While still, after attitude.relevel_hold_s (the window test cannot see the
//   tail of a smooth deceleration, and its force is no tilt), the gyro attitude is pulled toward
//   the detector's mean force. The level of a device at rest does not change: as the rest ages
//   the pull averages over more of it (a running mean), until the slowest time constant, where
//   the gyro's own noise walks the attitude away faster than more averaging helps.
//   Tilt drift. attitude.rest_compare_s into a rest, the tilt error the gyro attitude carried
//   into it (the attitude at the stop against the rest's mean force, not one noisy window) over
//   the motion's duration: how fast this device's gyro tilt drifts in motion. Its size bounds
//   how fast the published tilt may follow the accelerometer; its direction is learned and
//   removed in later motions (attitude.learn_motion_tilt_drift).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "imupos/core/estimator_config.hpp"

namespace imupos::core {

class Levelling {
 public:
  // Motions shorter than this say too little about tilt drift to learn from.
  static constexpr double kMinMotionForDriftS = 0.5;
  // Share of each new tilt-drift measurement taken into the carried estimate.
  static constexpr double kDriftGain = 0.5;

  explicit Levelling(const AttitudeConfig& config) : config_(config) { Reset(); }

  // Nothing learned: the slowest time constant is the configured maximum, no drift.
  void Reset() noexcept;
  // No rest to compare (before alignment, after a gap).
  void ForgetRest() noexcept;

  // Noise per axis and |g| at the first rest: a level filter with white accelerometer noise
  // against a gyro random walk settles at sigma_a / (g sigma_w) (per-sample sigmas at one rate;
  // 2.3 s STIM300-class, 1.4 s phone-class), bounded by relevel_max_time_constant_s.
  void SetNoise(double accel_sigma_m_s2, double gyro_sigma_rad_s, double gravity_m_s2) noexcept;

  // Whether a rest of this age is re-levelled (past the hold).
  bool Relevels(double rest_age_s) const noexcept { return rest_age_s >= config_.relevel_hold_s; }
  // The attitude pulled toward the force f_body over dt_s, for a rest of rest_age_s.
  Eigen::Quaterniond Relevel(const Eigen::Quaterniond& q_nav_body,
                             const Eigen::Vector3d& f_body_m_s2, double dt_s,
                             double rest_age_s) const noexcept;

  // A motion of motion_s ended with the attitude q_at_stop: its tilt is compared later.
  void EnterRest(const Eigen::Quaterniond& q_at_stop, double motion_s) noexcept;
  bool ComparisonDue(double rest_age_s) const noexcept {
    return !rest_compared_ && rest_age_s >= config_.rest_compare_s;
  }
  // The comparison is done for this rest (whether or not its statistics could be had).
  void MarkCompared() noexcept { rest_compared_ = true; }
  // Learns from the rest's mean force (body) what tilt the last motion left.
  void LearnTiltDrift(const Eigen::Vector3d& f_mean_body_m_s2) noexcept;

  double slowest_time_constant_s() const noexcept { return slowest_s_; }
  // Measured at stops: gravity mismatch over motion time (rad/s; 0 before the first).
  double tilt_drift_rate_rad_s() const noexcept { return tilt_drift_rate_rad_s_; }
  // Learned drift to remove during motion (nav, rad/s; zero when not learning).
  const Eigen::Vector3d& drift_rate_nav_rad_s() const noexcept { return drift_rate_nav_; }

 private:
  AttitudeConfig config_;
  double slowest_s_ = 0.0;
  Eigen::Quaterniond q_rest_entry_ = Eigen::Quaterniond::Identity();  // attitude at the stop
  double last_motion_s_ = 0.0;  // duration of the motion that ended at this rest
  bool rest_compared_ = true;   // this rest's tilt comparison is done (or not wanted)
  double tilt_drift_rate_rad_s_ = 0.0;
  Eigen::Vector3d drift_rate_nav_ = Eigen::Vector3d::Zero();
};

}  // namespace imupos::core
