#include "imupos/core/levelling.hpp"

#include <algorithm>

#include "imupos/core/attitude.hpp"

namespace imupos::core {

void Levelling::Reset() noexcept {
  ForgetRest();
  slowest_s_ = config_.relevel_max_time_constant_s;
  tilt_drift_rate_rad_s_ = 0.0;
  drift_rate_nav_.setZero();
  tilt_correction_.setZero();
  implausible_drifts_ = 0;
  tilt_budget_rad_ = 0.0;
  levelled_at_ns_ = 0;
}

void Levelling::ForgetRest() noexcept {
  q_rest_entry_.setIdentity();
  last_motion_s_ = 0.0;
  rest_compared_ = true;
}

void Levelling::SetNoise(double accel_sigma_m_s2, double gyro_sigma_rad_s,
                         double gravity_m_s2) noexcept {
  slowest_s_ = config_.relevel_max_time_constant_s;
  if (gyro_sigma_rad_s > 0.0 && gravity_m_s2 > 0.0) {
    slowest_s_ = std::min(slowest_s_, accel_sigma_m_s2 / (gravity_m_s2 * gyro_sigma_rad_s));
  }
}

double Levelling::RelevelGain(double dt_s, double rest_age_s) const noexcept {
  const double levelled_s = rest_age_s - config_.relevel_hold_s;
  const double tau = std::max(config_.relevel_time_constant_s, std::min(levelled_s, slowest_s_));
  return tau > 0.0 ? std::min(1.0, dt_s / tau) : 1.0;
}

Eigen::Quaterniond Levelling::Relevel(const Eigen::Quaterniond& q_nav_body,
                                      const Eigen::Vector3d& f_body_m_s2, double dt_s,
                                      double rest_age_s) const noexcept {
  const Eigen::Vector3d e = TiltError(q_nav_body, f_body_m_s2);
  const double k = RelevelGain(dt_s, rest_age_s);
  return RenormalizedNearUnit(RotationVectorToQuaternion(k * e) * q_nav_body);
}

void Levelling::EnterRest(const Eigen::Quaterniond& q_at_stop, double unlevelled_s) noexcept {
  q_rest_entry_ = q_at_stop;
  last_motion_s_ = unlevelled_s;
  rest_budget_rad_ = tilt_budget_rad_;
  rest_compared_ = false;
}

bool Levelling::LearnTiltDrift(const Eigen::Vector3d& f_mean_body_m_s2) noexcept {
  measured_tilt_ = false;
  if (last_motion_s_ < kMinMotionForDriftS) return true;
  // What is left of the drift after the learned drift was removed (the yaw part is no tilt).
  Eigen::Vector3d e = TiltError(q_rest_entry_, f_mean_body_m_s2);
  e.z() = 0.0;
  const double rate = e.norm() / last_motion_s_;
  if (e.norm() > rest_budget_rad_) {
    // The evidence contradicts the drift model: what was learned from it is not trusted either.
    ++implausible_drifts_;
    drift_rate_nav_.setZero();
    return false;
  }
  tilt_drift_rate_rad_s_ =
      tilt_drift_rate_rad_s_ == 0.0
          ? rate
          : tilt_drift_rate_rad_s_ + kDriftGain * (rate - tilt_drift_rate_rad_s_);
  if (config_.learn_motion_tilt_drift && config_.motion_tilt_model == MotionTiltModel::kDrift) {
    drift_rate_nav_ += kDriftGain * e / last_motion_s_;
  }
  tilt_correction_ = e;
  measured_tilt_ = true;
  return true;
}

}  // namespace imupos::core
