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
  // Toward the rotation that brings the low-passed force back to the rest's up direction: the
  // cross product with the unit reference is |g| sin(angle) along the axis, the dot product
  // |g| cos(angle), and their ratio is all the angle needs (no normalisation of g).
  if (reference_force_nav_m_s2 != reference_force_nav_m_s2_) {
    reference_force_nav_m_s2_ = reference_force_nav_m_s2;  // a rest's: the same over a motion
    reference_up_nav_ = reference_force_nav_m_s2.normalized();
  }
  const Eigen::Vector3d axis = g_lowpass_.cross(reference_up_nav_);
  const double s_squared = axis.squaredNorm();
  const Eigen::Vector3d target =
      s_squared > 1e-30 * g_lowpass_.squaredNorm()
          ? Eigen::Vector3d(axis * AngleOverSine(s_squared, g_lowpass_.dot(reference_up_nav_)))
          : Eigen::Vector3d::Zero();
  Eigen::Vector3d step = target - tilt_corr_;
  const double max_step = MaxTiltDriftRate(w_body_rad_s, evidence) * dt_s;
  const double step_squared = step.squaredNorm();
  if (step_squared > max_step * max_step) step *= max_step / std::sqrt(step_squared);
  tilt_corr_ += step;
}

Eigen::Quaterniond PublishedTilt::Apply(const Eigen::Quaterniond& q_nav_body) const noexcept {
  if (config_.tilt_lowpass_time_constant_s > 0.0 && g_lowpass_.squaredNorm() > 0.0) {
    return RenormalizedNearUnit(RotationVectorToQuaternion(tilt_corr_) * q_nav_body);
  }
  return q_nav_body;
}

}  // namespace imupos::core
