#include "imupos/core/step_difference_detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imupos::core {
namespace {
// The norm of a 3-D difference of white-noise means, each axis N(0, 2 sigma^2 / n), is sigma
// sqrt(2 / n) times a chi with 3 degrees of freedom, whose 99th percentile is 3.37.
constexpr double kDifferenceSigmas = 3.37;
}  // namespace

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
  threshold_raised_ = false;
}

void StepDifferenceDetector::SetLimit(std::size_t n) noexcept {
  threshold_ = config_.a_dot_max_m_s2;
  threshold_raised_ = false;
  if (!config_.raise_a_dot_max_to_noise || n == 0) return;
  const double sigma = calibrated() ? std::max(sigma_a_, config_.accel_noise_floor_m_s2)
                                    : config_.bootstrap_accel_std_m_s2;
  const double noise_limit = kDifferenceSigmas * sigma * std::sqrt(2.0 / static_cast<double>(n));
  if (noise_limit > threshold_) {
    threshold_ = noise_limit;
    threshold_raised_ = calibrated();
  }
}

void StepDifferenceDetector::Update(const ImuSample& s) noexcept {
  if (step_n_ == 0) step_start_ns_ = s.t_ns;
  step_sum_ += s.accel_m_s2;
  ++step_n_;
  if (NsToS(s.t_ns - step_start_ns_) + 1e-12 < config_.step_s) return;  // step not complete
  const Eigen::Vector3d mean = step_sum_ / static_cast<double>(step_n_);
  SetLimit(step_n_);
  if (have_prev_step_) {
    statistic_ = (mean - prev_step_mean_).norm();
    still_ = statistic_ <= threshold_;
  }
  prev_step_mean_ = mean;
  have_prev_step_ = true;
  step_sum_.setZero();
  step_n_ = 0;
}

}  // namespace imupos::core
