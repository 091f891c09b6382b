#include "imupos/core/bias.hpp"

#include <algorithm>
#include <cmath>

namespace imupos::core {

RestBuffer::RestBuffer(std::size_t capacity)
    : ring_(std::max<std::size_t>(capacity, 1)), scratch_(ring_.size()), column_(ring_.size()) {}

void RestBuffer::Push(const ImuSample& sample) noexcept {
  ring_[head_] = sample;
  head_ = (head_ + 1) % ring_.size();
  if (count_ < ring_.size()) ++count_;
}

double RestBuffer::MedianOf(std::size_t n) noexcept {
  const auto mid = scratch_.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(scratch_.begin(), mid, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  double m = *mid;
  if (n % 2 == 0) {
    m = 0.5 * (m + *std::max_element(scratch_.begin(), mid));
  }
  return m;
}

bool RestBuffer::Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept {
  const std::size_t cap = ring_.size();
  const std::size_t start = (head_ + cap - count_) % cap;
  // Samples are in time order, so the qualifying ones are a prefix of the buffer.
  std::size_t n = 0;
  while (n < count_ && ring_[(start + n) % cap].t_ns <= cutoff_t_ns) ++n;
  if (n < std::max<std::size_t>(min_count, 1)) return false;

  RestStats s;
  s.count = static_cast<std::uint32_t>(n);
  s.first_t_ns = ring_[start].t_ns;
  s.last_t_ns = ring_[(start + n - 1) % cap].t_ns;
  for (int channel = 0; channel < 6; ++channel) {
    const int axis = channel % 3;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const ImuSample& e = ring_[(start + i) % cap];
      column_[i] = channel < 3 ? e.accel_m_s2[axis] : e.gyro_rad_s[axis];
      sum += column_[i];
    }
    const double mean = sum / static_cast<double>(n);
    double ss = 0.0;
    for (std::size_t i = 0; i < n; ++i) ss += (column_[i] - mean) * (column_[i] - mean);
    const double sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
    std::copy(column_.begin(), column_.begin() + static_cast<std::ptrdiff_t>(n), scratch_.begin());
    const double median = MedianOf(n);
    for (std::size_t i = 0; i < n; ++i) scratch_[i] = std::fabs(column_[i] - median);
    const double spread = 1.4826 * MedianOf(n);
    // A spread of 0 means more than half the samples share one quantisation step; the standard
    // deviation then says how far the rest reach.
    const double clip = kClipSpreads * (spread > 0.0 ? spread : sd);
    double kept_sum = 0.0;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::fabs(column_[i] - median) <= clip) {
        kept_sum += column_[i];
        ++kept;
      }
    }
    const double clipped_mean = kept > 0 ? kept_sum / static_cast<double>(kept) : median;
    if (channel < 3) {
      s.accel_median[axis] = median;
      s.accel_clipped_mean[axis] = clipped_mean;
      s.accel_spread[axis] = spread;
      s.accel_mean[axis] = mean;
      s.accel_std[axis] = sd;
    } else {
      s.gyro_median[axis] = median;
      s.gyro_clipped_mean[axis] = clipped_mean;
      s.gyro_spread[axis] = spread;
      s.gyro_std[axis] = sd;
    }
  }
  *out = s;
  return true;
}

double RestBuffer::GyroBlockMeanStd(std::int64_t block_ns) const noexcept {
  const std::size_t cap = ring_.size();
  const std::size_t start = (head_ + cap - count_) % cap;
  if (count_ == 0 || block_ns <= 0) return 0.0;
  Eigen::Vector3d block_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  std::size_t in_block = 0, blocks = 0;
  std::int64_t block_start = ring_[start].t_ns;
  for (std::size_t i = 0; i < count_; ++i) {
    const ImuSample& e = ring_[(start + i) % cap];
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
