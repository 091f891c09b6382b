// PublishedTilt: during motion, the published attitude (never the one position uses) is the gyro
// attitude turned by a tilt correction. The specific force low-passed in the gyro-stabilised nav
// frame (attitude.tilt_lowpass_time_constant_s) shows where up really is over a long motion; the
// correction follows it no faster than the gyro's tilt can be drifting (MaxTiltDriftRate), so a
// smooth move's acceleration does not leak into the tilt while a turn's gyro errors are followed.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

#include "imupos/core/estimator_config.hpp"

namespace imupos::core {

// What is known about how fast the gyro attitude's tilt drifts.
struct TiltDriftEvidence {
  double gyro_bias_sigma_rad_s = 0.0;  // standard error of the gyro bias in use
  double measured_rate_rad_s = 0.0;    // the drift measured at this device's stops
};

class PublishedTilt {
 public:
  explicit PublishedTilt(const AttitudeConfig& config) : config_(config) {}

  void Reset() noexcept {
    g_lowpass_.setZero();
    tilt_corr_.setZero();
  }
  // At motion start the low-pass starts from the rest's force, with no correction.
  void Restart(const Eigen::Vector3d& reference_force_nav_m_s2) noexcept {
    g_lowpass_ = reference_force_nav_m_s2;
    tilt_corr_.setZero();
  }

  // How fast the gyro attitude's tilt may be drifting at the body rate w: the standard error of
  // the gyro bias, plus the rate errors a gyro's scale factor and axis misalignment make of this
  // rate (attitude.gyro_rate_error_fraction), or the measured drift if larger, or the floor
  // attitude.tilt_correction_max_rate_rad_s.
  double MaxTiltDriftRate(const Eigen::Vector3d& w_body_rad_s,
                          const TiltDriftEvidence& evidence) const noexcept {
    const double model =
        evidence.gyro_bias_sigma_rad_s + config_.gyro_rate_error_fraction * w_body_rad_s.norm();
    return std::max({config_.tilt_correction_max_rate_rad_s, model, evidence.measured_rate_rad_s});
  }

  // One moving step: f_nav the specific force in nav, w_body the rate the attitude turned by.
  void Update(const Eigen::Vector3d& f_nav_m_s2, const Eigen::Vector3d& w_body_rad_s, double dt_s,
              const Eigen::Vector3d& reference_force_nav_m_s2,
              const TiltDriftEvidence& evidence) noexcept;

  // The attitude to publish during motion for the gyro attitude q_nav_body.
  Eigen::Quaterniond Apply(const Eigen::Quaterniond& q_nav_body) const noexcept;

  const Eigen::Vector3d& correction_rad() const noexcept { return tilt_corr_; }

 private:
  AttitudeConfig config_;
  Eigen::Vector3d g_lowpass_ = Eigen::Vector3d::Zero();  // the published tilt's reference
  Eigen::Vector3d tilt_corr_ = Eigen::Vector3d::Zero();  // rotation vector, nav (rad)
  // The last reference force Update was given, and its direction (computed once per reference).
  Eigen::Vector3d reference_force_nav_m_s2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d reference_up_nav_ = Eigen::Vector3d::Zero();
};

}  // namespace imupos::core
