// Which outputs the service publishes after a sample: a pure rule on sample time (the device
// clock), so that a test can run the same DeviceEstimator and know exactly which pose, bias and
// stillness messages must appear on the topics.
#pragma once

#include <cstdint>

#include "imupos/core/types.hpp"

namespace imupos::runtime {

struct OutputPolicyConfig {
  // Minimum device-clock time between two poses of a device; 0: a pose for every accepted sample.
  std::int64_t pose_period_ns = 0;
  // Stillness is published on every change (state, alignment, gap) and refreshed at least this
  // often (device clock) so that its statistic and time in state stay current.
  std::int64_t stillness_period_ns = 1'000'000'000;
};

// From the service settings: pose_rate_hz (0 = every sample) and the status period, which is
// also the stillness refresh period.
OutputPolicyConfig MakeOutputPolicyConfig(double pose_rate_hz, double status_period_s);

struct OutputDecision {
  bool pose = false;
  bool bias = false;
  bool stillness = false;
};

// One per device; Reset() when the device's estimator is reset.
class OutputPolicy {
 public:
  explicit OutputPolicy(const OutputPolicyConfig& config = {}) : config_(config) {}

  // After DeviceEstimator::Step(sample) returned result.
  OutputDecision Decide(const core::StepResult& result, std::int64_t t_ns) noexcept;
  void Reset() noexcept;

 private:
  OutputPolicyConfig config_;
  bool first_ = true;
  bool have_pose_ = false;
  std::int64_t last_pose_t_ns_ = 0;
  std::int64_t last_stillness_t_ns_ = 0;
};

}  // namespace imupos::runtime
