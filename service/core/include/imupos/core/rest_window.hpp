// RestWindow: the samples of the current rest (the last N of them, bias.rest_window) and the
// statistics the estimator takes from them: medians (the paper's zero bias), clipped means,
// robust spreads, means and noise.
//
// Each channel's values are also kept in order (SortedBlocks), so that the medians and robust
// spreads of a window of N samples cost O(log^2 N) plus O(N / kBlock) for the index instead of
// two nth_element passes per channel. The ordered values stay a detector lag behind the newest
// sample (the cut-off a bias is taken at), so that a cut-off costs nothing and a whole-window
// query takes that lag in and out again. They are the same order statistics nth_element gives,
// bit for bit. The means, standard deviations and clipped means are still sums in time order,
// passes over the window (cheap ones: no selection), because a sum kept any other way rounds
// differently and the estimator carries that difference into every later pose.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "imupos/core/ring_buffer.hpp"
#include "imupos/core/sorted_blocks.hpp"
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
  // The memory of a window of this capacity (its samples and each channel's ordered values).
  static std::size_t MemoryBytes(std::size_t capacity) {
    return capacity * sizeof(ImuSample) + kChannels * SortedBlocks::MemoryBytes(capacity);
  }

  // A sample of the rest (finite: the estimator's gate passed it); when full, the oldest leaves.
  void Push(const ImuSample& sample) noexcept;
  void Clear() noexcept;
  std::size_t size() const noexcept { return samples_.size(); }

  // Statistics over the buffered samples no later than cutoff_t_ns (later ones may belong to a
  // motion the detector has not seen yet). False when fewer than min_count qualify. Costs two
  // or three summing passes over the window, O(log^2 N + N / kBlock) per channel for the order
  // statistics, and O(log N) per sample between this cut-off and the last one.
  bool Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept;

  // Per-axis standard deviation of the gyro means over consecutive blocks of block_ns (pooled
  // over axes): the noise a window mean really has, filtered sensors included. 0 when fewer
  // than four blocks fit.
  double GyroBlockMeanStd(std::int64_t block_ns) const noexcept;

 private:
  static constexpr int kChannels = 6;  // accel x, y, z, gyro x, y, z
  static double Value(const ImuSample& s, int channel) noexcept {
    return channel < 3 ? s.accel_m_s2[channel] : s.gyro_rad_s[channel - 3];
  }
  // One channel's order statistics over the values now in order.
  struct Order {
    double median, spread;
  };
  static Order Describe(const SortedBlocks& values) noexcept;

  // The ordered values become those of samples_[0, n).
  void HoldUpTo(std::size_t n) noexcept;

  RingBuffer<ImuSample> samples_;
  std::vector<SortedBlocks> ordered_;  // per channel, the values of samples_[0, held_)
  std::size_t held_ = 0;
  // How far the ordered values stay behind the newest sample: the last cut-off's samples.
  std::size_t lag_samples_ = 0;
};

}  // namespace imupos::core
