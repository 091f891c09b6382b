#include "imupos/core/rest_window.hpp"

#include <algorithm>
#include <cmath>

namespace imupos::core {

RestWindow::RestWindow(std::size_t capacity)
    : samples_(capacity), scratch_(samples_.capacity()), column_(samples_.capacity()) {}

double RestWindow::MedianOf(std::size_t n) noexcept {
  const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  double m = *mid;
  if (n % 2 == 0) {
    m = 0.5 * (m + *std::max_element(scratch_.begin(), mid));
  }
  return m;
}

RestWindow::Channel RestWindow::Describe(std::size_t n, double sum) noexcept {
  Channel c;
  c.mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) ss += (column_[i] - c.mean) * (column_[i] - c.mean);
  c.sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  std::copy(column_.begin(), column_.begin() + static_cast<std::ptrdiff_t>(n), scratch_.begin());
  c.median = MedianOf(n);
  for (std::size_t i = 0; i < n; ++i) scratch_[i] = std::fabs(column_[i] - c.median);
  c.spread = 1.4826 * MedianOf(n);
  // A spread of 0 means more than half the samples share one quantisation step; the standard
  // deviation then says how far the rest reach.
  const double clip = kClipSpreads * (c.spread > 0.0 ? c.spread : c.sd);
  double kept_sum = 0.0;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::fabs(column_[i] - c.median) <= clip) {
      kept_sum += column_[i];
      ++kept;
    }
  }
  c.clipped_mean = kept > 0 ? kept_sum / static_cast<double>(kept) : c.median;
  return c;
}

bool RestWindow::Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept {
  // Samples are in time order, so the qualifying ones are a prefix of the buffer.
  std::size_t n = 0;
  while (n < samples_.size() && samples_[n].t_ns <= cutoff_t_ns) ++n;
  if (n < std::max<std::size_t>(min_count, 1)) return false;

  RestStats s;
  s.count = static_cast<std::uint32_t>(n);
  s.first_t_ns = samples_.front().t_ns;
  s.last_t_ns = samples_[n - 1].t_ns;
  for (int channel = 0; channel < 6; ++channel) {
    const int axis = channel % 3;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const ImuSample& e = samples_[i];
      column_[i] = channel < 3 ? e.accel_m_s2[axis] : e.gyro_rad_s[axis];
      sum += column_[i];
    }
    const Channel c = Describe(n, sum);
    if (channel < 3) {
      s.accel_median[axis] = c.median;
      s.accel_clipped_mean[axis] = c.clipped_mean;
      s.accel_spread[axis] = c.spread;
      s.accel_mean[axis] = c.mean;
      s.accel_std[axis] = c.sd;
    } else {
      s.gyro_median[axis] = c.median;
      s.gyro_clipped_mean[axis] = c.clipped_mean;
      s.gyro_spread[axis] = c.spread;
      s.gyro_std[axis] = c.sd;
    }
  }
  *out = s;
  return true;
}

double RestWindow::GyroBlockMeanStd(std::int64_t block_ns) const noexcept {
  if (samples_.empty() || block_ns <= 0) return 0.0;
  Eigen::Vector3d block_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  std::size_t in_block = 0, blocks = 0;
  std::int64_t block_start = samples_.front().t_ns;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const ImuSample& e = samples_[i];
    if (e.t_ns - block_start >= block_ns) {
      if (in_block > 0) {
        const Eigen::Vector3d m = block_sum / static_cast<double>(in_block);
        sum += m;
        sum_sq += m.cwiseProduct(m);
        ++blocks;
      }
      block_sum.setZero();
      in_block = 0;
      block_start = e.t_ns;
    }
    block_sum += e.gyro_rad_s;
    ++in_block;
  }
  if (blocks < 4) return 0.0;
  const double b = static_cast<double>(blocks);
  const Eigen::Vector3d var = (sum_sq - sum.cwiseProduct(sum) / b) / (b - 1.0);
  return std::sqrt(std::max(0.0, var.sum() / 3.0));
}

}  // namespace imupos::core
