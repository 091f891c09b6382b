#include "imupos/core/rest_estimates.hpp"

#include <algorithm>
#include <cmath>

namespace imupos::core {

RestEstimates::RestEstimates(const BiasConfig& bias, const StillnessConfig& stillness,
                             std::int64_t lag_ns)
    : config_(bias),
      stillness_(stillness),
      window_(static_cast<std::size_t>(std::max(bias.rest_window, 1)), lag_ns) {}

void RestEstimates::Reset() noexcept {
  ForgetRest();
  noise_ = RestNoise{};
  bias_ = BiasEstimate{};
  gyro_bias_sigma_rad_s_ = 0.0;
}

void RestEstimates::ForgetRest() noexcept {
  window_.Clear();
  BeginRest(false);
}

void RestEstimates::BeginRest(bool has_estimate) noexcept {
  pushes_since_estimate_ = 0;
  rest_has_estimate_ = has_estimate;
}

void RestEstimates::MeasureNoise(const RestStats& st) noexcept {
  noise_.accel_m_s2 = std::sqrt(st.accel_std.squaredNorm() / 3.0);
  noise_.gyro_rad_s = std::sqrt(st.gyro_std.squaredNorm() / 3.0);
  noise_.gravity_m_s2 = st.accel_mean.norm();
}

void RestEstimates::RefineNoise(const RestStats& st) noexcept {
  const double gravity_m_s2 = noise_.gravity_m_s2;
  MeasureNoise(st);
  noise_.gravity_m_s2 = gravity_m_s2;
}

const Eigen::Vector3d& RestEstimates::GyroCentre(const RestStats& st) const noexcept {
  return config_.estimator == BiasEstimatorKind::kMedian ? st.gyro_median : st.gyro_clipped_mean;
}

const Eigen::Vector3d& RestEstimates::AccelCentre(const RestStats& st) const noexcept {
  return config_.estimator == BiasEstimatorKind::kMedian ? st.accel_median : st.accel_clipped_mean;
}

void RestEstimates::Book(const RestStats& st) noexcept {
  ++bias_.sequence;
  bias_.valid = true;
  bias_.sample_count = st.count;
  bias_.window_start_ns = st.first_t_ns;
  bias_.window_end_ns = st.last_t_ns;
  bias_.accel_spread_m_s2 = st.accel_spread;
  bias_.gyro_spread_rad_s = st.gyro_spread;
}

bool RestEstimates::Accept(const RestStats& st) noexcept {
  const double ratio = config_.max_spread_ratio;
  const double accel_limit = ratio * std::max(noise_.accel_m_s2, stillness_.accel_noise_floor_m_s2);
  const double gyro_limit = ratio * std::max(noise_.gyro_rad_s, stillness_.gyro_noise_floor_rad_s);
  bias_.accepted = false;
  if (st.accel_spread.maxCoeff() > accel_limit) {
    bias_.reject_reason = "accelerometer spread above bias.max_spread_ratio x rest noise";
    return false;
  }
  if (st.gyro_spread.maxCoeff() > gyro_limit) {
    bias_.reject_reason = "gyro spread above bias.max_spread_ratio x rest noise";
    return false;
  }
  bias_.accepted = true;
  bias_.reject_reason = "";
  return true;
}

double RestEstimates::GyroCentreSigma(const RestStats& st) const noexcept {
  return std::max(noise_.gyro_rad_s, stillness_.gyro_noise_floor_rad_s) /
         std::sqrt(static_cast<double>(std::max(st.count, 1u)));
}

bool RestEstimates::AcceptGyroChange(const RestStats& st) noexcept {
  const double sigma_new = GyroCentreSigma(st);
  const double limit =
      config_.max_gyro_change_rad_s + 4.0 * std::hypot(sigma_new, gyro_bias_sigma_rad_s_);
  if ((GyroCentre(st) - bias_.gyro_body_rad_s).norm() <= limit) return true;
  bias_.accepted = false;
  bias_.reject_reason = "gyro centre beyond bias.max_gyro_change_rad_s of the bias";
  return false;
}

void RestEstimates::UseCentres(const RestStats& st, const Eigen::Quaterniond& q_nav_body) noexcept {
  if (!bias_.frozen) {
    bias_.gyro_body_rad_s = GyroCentre(st);
    gyro_bias_sigma_rad_s_ =
        noise_.gyro_rad_s / std::sqrt(static_cast<double>(std::max(st.count, 1u)));
  }
  // The paper's zero bias in the nav frame: the whole rest specific force less g.
  bias_.accel_nav_m_s2 =
      q_nav_body * AccelCentre(st) - Eigen::Vector3d(0.0, 0.0, noise_.gravity_m_s2);
}

void RestEstimates::TakeAlignment(const RestStats& st,
                                  const Eigen::Quaterniond& q_nav_body) noexcept {
  Book(st);
  bias_.accepted = true;
  bias_.reject_reason = "";
  bias_.gravity_m_s2 = noise_.gravity_m_s2;
  UseCentres(st, q_nav_body);
}

void RestEstimates::TakeBias(std::int64_t cutoff_ns,
                             const Eigen::Quaterniond& q_nav_body) noexcept {
  RestStats st;
  if (!Stats(cutoff_ns, &st)) return;
  pushes_since_estimate_ = 0;
  rest_has_estimate_ = true;
  const bool has_bias = bias_.valid;  // the alignment's at least: a gyro centre to compare with
  Book(st);
  if (bias_.frozen) {
    bias_.accepted = false;
    bias_.reject_reason = "bias learning frozen by command";
    return;
  }
  if (Accept(st) && (!has_bias || AcceptGyroChange(st))) UseCentres(st, q_nav_body);
}

void RestEstimates::SeedGyro(const Eigen::Vector3d& gyro_body_rad_s, double sigma_rad_s) noexcept {
  ++bias_.sequence;
  bias_.valid = true;
  bias_.accepted = true;
  bias_.reject_reason = "";
  bias_.gyro_body_rad_s = gyro_body_rad_s;
  bias_.sample_count = 0;
  bias_.window_start_ns = 0;
  bias_.window_end_ns = 0;
  gyro_bias_sigma_rad_s_ = sigma_rad_s;
}

void RestEstimates::EndRest(double rest_age_s, std::int64_t onset_ns,
                            const Eigen::Quaterniond& q_nav_body) noexcept {
  if (rest_age_s >= stillness_.t_stop_max_s) TakeBias(onset_ns, q_nav_body);
  window_.Clear();
}

void RestEstimates::TakeRestGravity(const RestStats& st) noexcept {
  Book(st);
  if (bias_.frozen) {
    bias_.accepted = false;
    bias_.reject_reason = "bias learning frozen by command";
    return;
  }
  if (Accept(st)) {
    bias_.accel_nav_m_s2 = Eigen::Vector3d(0.0, 0.0, st.accel_mean.norm() - noise_.gravity_m_s2);
  }
}

void RestEstimates::Restore(const LearnedState& learned) noexcept {
  noise_.accel_m_s2 = learned.accel_noise_m_s2;
  noise_.gyro_rad_s = learned.gyro_noise_rad_s;
  noise_.gravity_m_s2 = learned.gravity_m_s2;
  ++bias_.sequence;
  bias_.valid = true;
  bias_.accepted = true;
  bias_.reject_reason = "";
  bias_.gyro_body_rad_s = learned.gyro_bias_body_rad_s;
  bias_.accel_nav_m_s2 = learned.accel_bias_nav_m_s2;
  bias_.gravity_m_s2 = learned.gravity_m_s2;
  bias_.sample_count = 0;
  bias_.window_start_ns = 0;
  bias_.window_end_ns = 0;
  bias_.accel_spread_m_s2.setZero();
  bias_.gyro_spread_rad_s.setZero();
  gyro_bias_sigma_rad_s_ = learned.gyro_bias_sigma_rad_s;
}

void RestEstimates::TakeResumedAlignment(const RestStats& st,
                                         const Eigen::Quaterniond& q_nav_body) noexcept {
  const Eigen::Vector3d restored = bias_.gyro_body_rad_s;
  const double sigma_restored = gyro_bias_sigma_rad_s_;
  const double sigma_new = GyroCentreSigma(st);
  // The same bias seen twice differs by their errors only (3 standard errors of the difference);
  // a turn-on bias that changed since the state was saved differs by more.
  const bool agrees = sigma_restored > 0.0 && (GyroCentre(st) - restored).norm() <=
                                                  3.0 * std::hypot(sigma_restored, sigma_new);
  TakeAlignment(st, q_nav_body);
  if (!agrees) return;
  const double w_restored = 1.0 / (sigma_restored * sigma_restored);
  const double w_new = 1.0 / (sigma_new * sigma_new);
  bias_.gyro_body_rad_s =
      (w_restored * restored + w_new * bias_.gyro_body_rad_s) / (w_restored + w_new);
  gyro_bias_sigma_rad_s_ = 1.0 / std::sqrt(w_restored + w_new);
}

}  // namespace imupos::core
