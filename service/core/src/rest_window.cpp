#include "imupos/core/rest_window.hpp"

#include <algorithm>
#include <cmath>

namespace imupos::core {

RestWindow::RestWindow(std::size_t capacity)
    : samples_(capacity), ordered_(kChannels, SortedBlocks(samples_.capacity())) {}

void RestWindow::HoldUpTo(std::size_t n) noexcept {
  for (; held_ < n; ++held_) {
    for (int c = 0; c < kChannels; ++c) ordered_[c].Insert(Value(samples_[held_], c));
  }
  while (held_ > n) {
    --held_;
    for (int c = 0; c < kChannels; ++c) ordered_[c].Erase(Value(samples_[held_], c));
  }
}

void RestWindow::Push(const ImuSample& sample) noexcept {
  if (samples_.full() && held_ > 0) {
    const ImuSample& oldest = samples_.front();
    for (int c = 0; c < kChannels; ++c) ordered_[c].Erase(Value(oldest, c));
    --held_;
  }
  samples_.PushBack(sample);
  HoldUpTo(samples_.size() > lag_samples_ ? samples_.size() - lag_samples_ : 0);
}

void RestWindow::Clear() noexcept {
  samples_.Clear();
  held_ = 0;
  for (SortedBlocks& o : ordered_) o.Clear();
}

RestWindow::Order RestWindow::Describe(const SortedBlocks& values) noexcept {
  Order o{};
  const std::size_t n = values.size();
  if (n == 0) return o;
  // The median as nth_element gives it: the middle value, or for an even count the mean of the
  // middle pair (the upper one first, as the sum was formed before).
  const auto kth = [&values](std::size_t k) { return values.Kth(k); };
  const double upper_middle = kth(n / 2);
  o.median = n % 2 == 0 ? 0.5 * (upper_middle + kth(n / 2 - 1)) : upper_middle;
  // |x - median| in order: the values from the median up (x - median, rounding is monotone)
  // and those below it downward (median - x, which is -(x - median) exactly).
  const std::size_t below = values.CountBelow(o.median);
  const double median = o.median;
  const auto up = [&values, below, median](std::size_t i) {
    return values.Kth(below + i) - median;
  };
  const auto down = [&values, below, median](std::size_t j) {
    return median - values.Kth(below - 1 - j);
  };
  const std::size_t n_up = n - below;
  const double mad_upper = KthOfTwo(up, n_up, down, below, n / 2);
  const double mad =
      n % 2 == 0 ? 0.5 * (mad_upper + KthOfTwo(up, n_up, down, below, n / 2 - 1)) : mad_upper;
  o.spread = 1.4826 * mad;
  return o;
}

bool RestWindow::Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept {
  // Samples are in time order, so the qualifying ones are a prefix of the buffer: the others are
  // the last few (a detector lag), found from the newest.
  std::size_t n = samples_.size();
  while (n > 0 && samples_[n - 1].t_ns > cutoff_t_ns) --n;
  if (n < std::max<std::size_t>(min_count, 1)) return false;

  // The order statistics of the prefix. The ordered values stay as far behind the newest sample
  // as the last cut-off did (a detector lag), so that the next cut-off finds them in place; a
  // query of the whole window takes that tail in and out again.
  if (n < samples_.size()) lag_samples_ = samples_.size() - n;
  HoldUpTo(n);
  Order order[kChannels];
  for (int c = 0; c < kChannels; ++c) order[c] = Describe(ordered_[c]);
  HoldUpTo(samples_.size() > lag_samples_ ? samples_.size() - lag_samples_ : 0);

  // The sums, in time order as they always were (the same bits), the six channels side by side.
  // With every robust spread above 0 the clip is known already and the kept sums ride along
  // with the sums; a spread of 0 clips by the standard deviation, which needs a third pass.
  bool clip_known = true;
  double clip[kChannels];
  for (int c = 0; c < kChannels; ++c) {
    clip_known = clip_known && order[c].spread > 0.0;
    clip[c] = kClipSpreads * order[c].spread;
  }
  double sum[kChannels] = {}, mean[kChannels], ss[kChannels] = {}, kept_sum[kChannels] = {};
  std::size_t kept[kChannels] = {};
  // Adding +0.0 leaves a sum that began at +0.0 unchanged, bit for bit: no branch.
  const auto keep = [&](int c, double x) {
    const bool k = std::fabs(x - order[c].median) <= clip[c];
    kept_sum[c] += k ? x : 0.0;
    kept[c] += k ? 1 : 0;
  };
  if (clip_known) {
    for (std::size_t i = 0; i < n; ++i) {
      const ImuSample& e = samples_[i];
      for (int c = 0; c < kChannels; ++c) {
        const double x = Value(e, c);
        sum[c] += x;
        keep(c, x);
      }
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const ImuSample& e = samples_[i];
      for (int c = 0; c < kChannels; ++c) sum[c] += Value(e, c);
    }
  }
  for (int c = 0; c < kChannels; ++c) mean[c] = sum[c] / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ImuSample& e = samples_[i];
    for (int c = 0; c < kChannels; ++c) {
      const double d = Value(e, c) - mean[c];
      ss[c] += d * d;
    }
  }
  double sd[kChannels];
  for (int c = 0; c < kChannels; ++c) {
    sd[c] = n > 1 ? std::sqrt(ss[c] / static_cast<double>(n - 1)) : 0.0;
    // A spread of 0 means more than half the samples share one quantisation step; the standard
    // deviation then says how far the rest reach.
    if (!(order[c].spread > 0.0)) clip[c] = kClipSpreads * sd[c];
  }
  if (!clip_known) {
    for (std::size_t i = 0; i < n; ++i) {
      const ImuSample& e = samples_[i];
      for (int c = 0; c < kChannels; ++c) keep(c, Value(e, c));
    }
  }

  RestStats s;
  s.count = static_cast<std::uint32_t>(n);
  s.first_t_ns = samples_.front().t_ns;
  s.last_t_ns = samples_[n - 1].t_ns;
  for (int c = 0; c < kChannels; ++c) {
    const int axis = c % 3;
    const double clipped_mean =
        kept[c] > 0 ? kept_sum[c] / static_cast<double>(kept[c]) : order[c].median;
    if (c < 3) {
      s.accel_median[axis] = order[c].median;
      s.accel_clipped_mean[axis] = clipped_mean;
      s.accel_spread[axis] = order[c].spread;
      s.accel_mean[axis] = mean[c];
      s.accel_std[axis] = sd[c];
    } else {
      s.gyro_median[axis] = order[c].median;
      s.gyro_clipped_mean[axis] = clipped_mean;
      s.gyro_spread[axis] = order[c].spread;
      s.gyro_std[axis] = sd[c];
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
