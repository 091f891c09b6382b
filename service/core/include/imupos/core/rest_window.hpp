// RestWindow: the samples of the current rest (the last N of them, bias.rest_window) and the
// statistics the estimator takes from them: medians (the paper's zero bias), clipped means,
// robust spreads, means and noise.
//
// Each channel's values are also kept in order (SortedBlocks), so that the medians and robust
// spreads of a window of N samples cost O(log^2 N) plus O(N / kBlock) for the index instead of
// two nth_element passes per channel. The ordered values stay a detector lag behind the newest
// sample (hold_lag_ns: the detector's lag, the cut-off every statistic is taken at), so that
// such a cut-off costs nothing; another one takes the difference in and out again. They are the
// same order statistics nth_element gives, bit for bit. The means, standard deviations and clipped
// means come from the ordered values' exact fixed-point sums (SortedBlocks::Fixed, 2^-28 steps): no
// pass over the window, and the same result however the window got its samples.
#pragma once

#include <Eigen/Core>
#include <algorithm>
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
  // The statistics are those of the last `window` samples at least hold_lag_ns older than the
  // newest (the detector's lag: the cut-off every statistic is taken at); the window also keeps
  // the samples of that lag at up to kMaxRateHz.
  explicit RestWindow(std::size_t window, std::int64_t hold_lag_ns = 0);
  // The memory of such a window (its samples and each channel's ordered values).
  static std::size_t MemoryBytes(std::size_t window, std::int64_t hold_lag_ns) {
    return SampleCapacity(window, hold_lag_ns) * sizeof(ImuSample) +
           kChannels * SortedBlocks::MemoryBytes(std::max<std::size_t>(window, 1));
  }

  // A sample of the rest (finite: the estimator's gate passed it); when full, the oldest leaves.
  void Push(const ImuSample& sample) noexcept;
  void Clear() noexcept;
  // The samples kept, the lag's included.
  std::size_t size() const noexcept { return samples_.size(); }

  // Statistics over the last `window` buffered samples no later than cutoff_t_ns (later ones may
  // belong to a motion the detector has not seen yet). False when fewer than min_count qualify.
  // For a cut-off later than hold_lag_ns behind the newest sample (the whole window, say), the
  // medians and spreads, and so the clip, are those of the samples that far behind, the ones the
  // detector has judged, when they are at least half as many as asked for; the sums are always
  // of the asked-for samples. Costs O(log^2 N + N / kBlock) per channel, plus O(1) per sample of
  // difference for a later cut-off and O(log N + kBlock) per sample for an earlier one.
  bool Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept;

  // Per-axis standard deviation of the gyro means over consecutive blocks of block_ns (pooled
  // over axes) of the samples the statistics hold: the noise a window mean really has, filtered
  // sensors included. 0 when fewer than four blocks fit.
  double GyroBlockMeanStd(std::int64_t block_ns) const noexcept;

 private:
  static constexpr int kChannels = 6;  // accel x, y, z, gyro x, y, z
  static std::size_t SampleCapacity(std::size_t window, std::int64_t hold_lag_ns);
  static double Value(const ImuSample& s, int channel) noexcept {
    return channel < 3 ? s.accel_m_s2[channel] : s.gyro_rad_s[channel - 3];
  }
  // One channel's order statistics over the values now in order.
  struct Order {
    double median, spread;
  };
  static Order Describe(const SortedBlocks& values) noexcept;

  void Hold(std::size_t i) noexcept;
  void Release(std::size_t i) noexcept;
  // The ordered values become those of samples_[begin, end) (end - begin <= window_).
  void HoldSlice(std::size_t begin, std::size_t end) noexcept;
  // The slice of the last window_ samples no later than cutoff_t_ns.
  void SliceUpTo(std::int64_t cutoff_t_ns, std::size_t* begin, std::size_t* end) const noexcept;
  // Back to the slice hold_lag_ns_ behind the newest sample.
  void HoldLagging() noexcept;

  std::size_t window_;
  std::int64_t hold_lag_ns_;
  RingBuffer<ImuSample> samples_;
  std::vector<SortedBlocks> ordered_;  // per channel, the values of samples_[begin_, end_)
  std::size_t begin_ = 0, end_ = 0;
};

}  // namespace imupos::core
