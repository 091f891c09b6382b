#include "imupos/core/step_difference_detector.hpp"

#include <limits>

namespace imupos::core {

StepDifferenceDetector::StepDifferenceDetector(const StillnessConfig& config) : config_(config) {
  Reset();
}

void StepDifferenceDetector::Reset() noexcept {
  step_sum_.setZero();
  step_n_ = 0;
  step_start_ns_ = 0;
  have_prev_step_ = false;
  prev_step_mean_.setZero();
  still_ = false;
  statistic_ = std::numeric_limits<double>::infinity();
  threshold_ = config_.a_dot_max_m_s2;
}

void StepDifferenceDetector::Update(const ImuSample& s) noexcept {
  if (step_n_ == 0) step_start_ns_ = s.t_ns;
  step_sum_ += s.accel_m_s2;
  ++step_n_;
  threshold_ = config_.a_dot_max_m_s2;
  if (NsToS(s.t_ns - step_start_ns_) + 1e-12 < config_.step_s) return;  // step not complete
  const Eigen::Vector3d mean = step_sum_ / static_cast<double>(step_n_);
  if (have_prev_step_) {
    statistic_ = (mean - prev_step_mean_).norm();
    still_ = statistic_ <= config_.a_dot_max_m_s2;
  }
  prev_step_mean_ = mean;
  have_prev_step_ = true;
  step_sum_.setZero();
  step_n_ = 0;
}

}  // namespace imupos::core
