// RestWindow: the samples of the current rest (the last N of them, bias.rest_window) and the
// statistics the estimator takes from them: medians (the paper's zero bias), clipped means,
// robust spreads, means and noise. Medians cost O(N) and are taken a few times per rest, never
// per sample.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "imupos/core/ring_buffer.hpp"
#include "imupos/core/types.hpp"

namespace imupos::core {

// Samples further than this many robust spreads from the median are left out of the clipped
// mean: Gaussian noise reaches it once in 16000 samples, a tap or a spike far more often.
inline constexpr double kClipSpreads = 4.0;

// A rest must hold at least this many samples before its statistics are trusted.
inline constexpr std::size_t kMinRestSamples = 16;

struct RestStats {
  std::uint32_t count = 0;
  std::int64_t first_t_ns = 0, last_t_ns = 0;
  Eigen::Vector3d accel_median = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_median = Eigen::Vector3d::Zero();
  // Mean of the samples within kClipSpreads spreads of the median: as robust to spikes, and not
  // locked to the quantisation step as a median is.
  Eigen::Vector3d accel_clipped_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_clipped_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_spread = Eigen::Vector3d::Zero();  // 1.4826 * median absolute deviation
  Eigen::Vector3d gyro_spread = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_std = Eigen::Vector3d::Zero();  // per axis
  Eigen::Vector3d gyro_std = Eigen::Vector3d::Zero();
};

class RestWindow {
 public:
  explicit RestWindow(std::size_t capacity);
  // The memory of a window of this capacity (its samples and one channel's scratch).
  static std::size_t MemoryBytes(std::size_t capacity) {
    return capacity * (sizeof(ImuSample) + 2 * sizeof(double));
  }

  void Push(const ImuSample& sample) noexcept { samples_.PushBack(sample); }
  void Clear() noexcept { samples_.Clear(); }
  std::size_t size() const noexcept { return samples_.size(); }

  // Statistics over the buffered samples no later than cutoff_t_ns (later ones may belong to a
  // motion the detector has not seen yet). False when fewer than min_count qualify.
  bool Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept;

  // Per-axis standard deviation of the gyro means over consecutive blocks of block_ns (pooled
  // over axes): the noise a window mean really has, filtered sensors included. 0 when fewer
  // than four blocks fit.
  double GyroBlockMeanStd(std::int64_t block_ns) const noexcept;

 private:
  // One channel's statistics over column_[0..n), whose sum is sum.
  struct Channel {
    double mean, sd, median, spread, clipped_mean;
  };
  Channel Describe(std::size_t n, double sum) noexcept;
  double MedianOf(std::size_t n) noexcept;  // of scratch_[0..n), reorders it

  RingBuffer<ImuSample> samples_;
  std::vector<double> scratch_, column_;  // one channel's values, sized once
};

}  // namespace imupos::core
