// StepDifferenceDetector (stillness.detector: paper): the seed paper's moving test.
// a_i = mean body specific force over step i (step_s); rest while |a_i - a_(i-1)| <= a_dot_max.
// On single samples the test is meaningless (a MEMS sensor's noise exceeds the limit on every
// sample); over a step of n samples the difference has noise sigma * sqrt(2 / n) per axis. With
// stillness.raise_a_dot_max_to_noise the limit in use is at least the 99th percentile of the norm
// of that difference at rest (kDifferenceSigmas), from the noise measured at the first rest, or
// from the bootstrap accelerometer limit before it (so that the first rest can be found at all).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

#include "imupos/core/estimator_config.hpp"
#include "imupos/core/rest_detector.hpp"

namespace imupos::core {

class StepDifferenceDetector final : public RestDetector {
 public:
  explicit StepDifferenceDetector(const StillnessConfig& config);

  void Update(const ImuSample& sample) noexcept override;
  void Reset() noexcept override;
  // The test looks at the accelerometer only.
  void SetGyroBias(const Eigen::Vector3d& /*gyro_bias_rad_s*/) noexcept override {}
  // A motion that starts just after a step began shows in the difference of the next one.
  double lag_s() const noexcept override { return 2.0 * config_.step_s; }
  // Mean specific force of the last full step.
  Eigen::Vector3d mean_accel() const noexcept override { return prev_step_mean_; }
  bool force_gates_apply() const noexcept override { return false; }

 private:
  void UseNoise(double accel_sigma_m_s2, double, double, double) noexcept override {
    sigma_a_ = accel_sigma_m_s2;
  }
  // The limit for a step of n samples: a_dot_max, or the noise level when that is higher.
  void SetLimit(std::size_t n) noexcept;

  StillnessConfig config_;
  // The step being filled and the last full one.
  Eigen::Vector3d step_sum_ = Eigen::Vector3d::Zero();
  std::int64_t step_start_ns_ = 0;
  std::size_t step_n_ = 0;
  bool have_prev_step_ = false;
  Eigen::Vector3d prev_step_mean_ = Eigen::Vector3d::Zero();
  double sigma_a_ = 0.0;  // per-axis accelerometer noise measured at the first rest
};

}  // namespace imupos::core
