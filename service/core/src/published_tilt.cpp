#include "imupos/core/published_tilt.hpp"

#include <algorithm>
#include <cmath>

#include "imupos/core/attitude.hpp"

namespace imupos::core {

void PublishedTilt::Update(const Eigen::Vector3d& f_nav_m_s2, const Eigen::Vector3d& w_body_rad_s,
                           double dt_s, const Eigen::Vector3d& reference_force_nav_m_s2,
                           const TiltDriftEvidence& evidence) noexcept {
  if (config_.tilt_lowpass_time_constant_s <= 0.0) return;
  const double k = std::min(1.0, dt_s / config_.tilt_lowpass_time_constant_s);
  g_lowpass_ += k * (f_nav_m_s2 - g_lowpass_);
  // Toward the rotation that brings the low-passed force back to the rest's up direction.
  const Eigen::Vector3d up = g_lowpass_.normalized();
  const Eigen::Vector3d ref = reference_force_nav_m_s2.normalized();
  const Eigen::Vector3d axis = up.cross(ref);
  const double sin_angle = axis.norm();
  const Eigen::Vector3d target =
      sin_angle > 1e-15 ? Eigen::Vector3d(axis * (std::atan2(sin_angle, up.dot(ref)) / sin_angle))
                        : Eigen::Vector3d::Zero();
  Eigen::Vector3d step = target - tilt_corr_;
  const double max_step = MaxTiltDriftRate(w_body_rad_s, evidence) * dt_s;
  if (step.norm() > max_step) step *= max_step / step.norm();
  tilt_corr_ += step;
}

Eigen::Quaterniond PublishedTilt::Apply(const Eigen::Quaterniond& q_nav_body) const noexcept {
  if (config_.tilt_lowpass_time_constant_s > 0.0 && g_lowpass_.squaredNorm() > 0.0) {
    return (RotationVectorToQuaternion(tilt_corr_) * q_nav_body).normalized();
  }
  return q_nav_body;
}

}  // namespace imupos::core
