#include "imupos/core/strapdown.hpp"

#include <cmath>

#include "imupos/core/attitude.hpp"

namespace imupos::core {

std::size_t Strapdown::HistoryCapacity(double lag_s, double margin_s) {
  return static_cast<std::size_t>(std::ceil((lag_s + margin_s) * kMaxRateHz)) + 4;
}

void Strapdown::Reset() noexcept {
  ForgetMotion();
  q_.setIdentity();
  p_.setZero();
}

void Strapdown::ForgetMotion() noexcept {
  Stop();
  have_prev_ = false;
  history_.Clear();
}

StrapdownStep Strapdown::Integrate(const ImuSample& s, double dt_s,
                                   const StrapdownModel& model) noexcept {
  Eigen::Vector3d w_mid = s.gyro_rad_s - model.gyro_bias_rad_s;
  if (model.correct_rate_error) w_mid -= model.rate_error * w_mid;
  q_ = PropagateBodyRate(q_, w_mid, dt_s);
  if (model.drift_rate_nav_rad_s.squaredNorm() > 0.0) {
    q_ = RenormalizedNearUnit(RotationVectorToQuaternion(model.drift_rate_nav_rad_s * dt_s) * q_);
  }
  const Eigen::Vector3d f_nav = q_ * s.accel_m_s2;
  const Eigen::Vector3d a = f_nav - model.reference_force_nav_m_s2;
  const Eigen::Vector3d v_new = v_ + 0.5 * (a_prev_ + a) * dt_s;
  p_ += 0.5 * (v_ + v_new) * dt_s;
  v_ = v_new;
  a_prev_ = a;
  return StrapdownStep{f_nav, w_mid};
}

void Strapdown::Align(const Eigen::Vector3d& f_mean_body_m_s2, bool first) noexcept {
  if (first) {
    q_ = LevelFromGravity(f_mean_body_m_s2);
    p_.setZero();
  } else {
    q_ = (RotationVectorToQuaternion(TiltError(q_, f_mean_body_m_s2)) * q_).normalized();
  }
  for (std::size_t i = 0; i < history_.size(); ++i) history_[i].q_before = q_;
}

std::size_t Strapdown::Rewind(std::int64_t restart_ns) noexcept {
  std::size_t first = 0;
  while (first < history_.size() && history_[first].s.t_ns <= restart_ns) ++first;
  if (first < history_.size()) q_ = history_[first].q_before;
  return first;
}

}  // namespace imupos::core
