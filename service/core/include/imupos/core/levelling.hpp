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
//   removed in later motions (attitude.learn_motion_tilt_drift), and GyroCalibration learns the
//   gyro's rate errors from the same tilt.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "imupos/core/conventions.hpp"
#include "imupos/core/estimator_config.hpp"

namespace imupos::core {

class Levelling {
 public:
  // Motions shorter than this say too little about tilt drift to learn from.
  static constexpr double kMinMotionForDriftS = 0.5;
  // Share of each new tilt-drift measurement taken into the carried estimate.
  static constexpr double kDriftGain = 0.5;

  // drift_allowance_rad_s: the tilt drift a gyro of this kind may have at no rate
  // (stillness.tilt_drift_allowance_rad_s). With attitude.gyro_rate_error_fraction of the rates
  // turned through it bounds the tilt a stop may show: more is not a drift to learn.
  Levelling(const AttitudeConfig& config, double drift_allowance_rad_s)
      : config_(config), drift_allowance_rad_s_(drift_allowance_rad_s) {
    Reset();
  }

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
  // The fraction of the tilt error one re-levelling step removes (1: all of it).
  double RelevelGain(double dt_s, double rest_age_s) const noexcept;
  // The attitude pulled toward the force f_body over dt_s, for a rest of rest_age_s.
  Eigen::Quaterniond Relevel(const Eigen::Quaterniond& q_nav_body,
                             const Eigen::Vector3d& f_body_m_s2, double dt_s,
                             double rest_age_s) const noexcept;

  // The attitude was levelled at t_ns (aligned, or re-levelled at rest): the tilt budget and the
  // unlevelled time start over.
  void Levelled(std::int64_t t_ns) noexcept {
    levelled_at_ns_ = t_ns;
    tilt_budget_rad_ = 0.0;
  }
  // Seconds from the last levelling to t_ns (0 when t_ns is not after it).
  double UnlevelledS(std::int64_t t_ns) const noexcept {
    return t_ns > levelled_at_ns_ ? NsToS(t_ns - levelled_at_ns_) : 0.0;
  }
  // dt_s more of gyro-only attitude at the body rate w_body: the tilt budget grows.
  void Unlevelled(const Eigen::Vector3d& w_body_rad_s, double dt_s) noexcept {
    tilt_budget_rad_ +=
        (drift_allowance_rad_s_ + config_.gyro_rate_error_fraction * w_body_rad_s.norm()) * dt_s;
  }
  // A stop with the attitude q_at_stop, unlevelled_s after the attitude was last levelled (the
  // motion and any rest too short to re-level): its tilt is compared later.
  void EnterRest(const Eigen::Quaterniond& q_at_stop, double unlevelled_s) noexcept;
  bool ComparisonDue(double rest_age_s) const noexcept {
    return !rest_compared_ && rest_age_s >= config_.rest_compare_s;
  }
  // The comparison is done for this rest (whether or not its statistics could be had).
  void MarkCompared() noexcept { rest_compared_ = true; }
  // Learns from the rest's mean force (body) what tilt the last motion left. False when the
  // tilt is larger than the gyro can have drifted since it was levelled (the tilt budget: a force
  // that was no rest, a motion the gyro did not follow): nothing is learned, and it is counted.
  bool LearnTiltDrift(const Eigen::Vector3d& f_mean_body_m_s2) noexcept;

  double slowest_time_constant_s() const noexcept { return slowest_s_; }
  double tilt_budget_rad() const noexcept { return tilt_budget_rad_; }
  // Measured at stops: gravity mismatch over motion time (rad/s; 0 before the first).
  double tilt_drift_rate_rad_s() const noexcept { return tilt_drift_rate_rad_s_; }
  // Learned drift to remove during motion (nav, rad/s; zero when not learning).
  const Eigen::Vector3d& drift_rate_nav_rad_s() const noexcept { return drift_rate_nav_; }
  // The tilt correction (nav, z zero) the last LearnTiltDrift measured: the rotation that levels
  // the stop's attitude to the rest's force.
  // Valid when measured_tilt(): the last LearnTiltDrift compared a motion long enough, and found
  // its tilt plausible.
  const Eigen::Vector3d& rest_tilt_correction_nav_rad() const noexcept { return tilt_correction_; }
  bool measured_tilt() const noexcept { return measured_tilt_; }
  // Stops whose tilt was too large to be a drift (since Reset).
  std::uint64_t implausible_drifts() const noexcept { return implausible_drifts_; }

 private:
  AttitudeConfig config_;
  double drift_allowance_rad_s_;
  std::int64_t levelled_at_ns_ = 0;  // the attitude was last levelled
  double tilt_budget_rad_ = 0.0;     // the most tilt the gyro may have drifted since levelled
  double rest_budget_rad_ = 0.0;     // the budget at this rest's stop
  double slowest_s_ = 0.0;
  Eigen::Quaterniond q_rest_entry_ = Eigen::Quaterniond::Identity();  // attitude at the stop
  double last_motion_s_ = 0.0;  // unlevelled time before this rest
  bool rest_compared_ = true;   // this rest's tilt comparison is done (or not wanted)
  double tilt_drift_rate_rad_s_ = 0.0;
  Eigen::Vector3d drift_rate_nav_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tilt_correction_ = Eigen::Vector3d::Zero();
  bool measured_tilt_ = false;
  std::uint64_t implausible_drifts_ = 0;
};

}  // namespace imupos::core
