#include "imupos/core/rest_window.hpp"

#include <algorithm>
#include <cmath>

namespace imupos::core {

RestWindow::RestWindow(std::size_t window, std::int64_t hold_lag_ns)
    : window_(std::max<std::size_t>(window, 1)),
      hold_lag_ns_(hold_lag_ns > 0 ? hold_lag_ns : 0),
      samples_(SampleCapacity(window, hold_lag_ns)),
      ordered_(kChannels, SortedBlocks(window_)) {}

std::size_t RestWindow::SampleCapacity(std::size_t window, std::int64_t hold_lag_ns) {
  const double lag_s = hold_lag_ns > 0 ? static_cast<double>(hold_lag_ns) * 1e-9 : 0.0;
  return std::max<std::size_t>(window, 1) +
         static_cast<std::size_t>(std::ceil(lag_s * kMaxRateHz)) + 1;
}

void RestWindow::Hold(std::size_t i) noexcept {
  for (int c = 0; c < kChannels; ++c) ordered_[c].Insert(Value(samples_[i], c));
}

void RestWindow::Release(std::size_t i) noexcept {
  for (int c = 0; c < kChannels; ++c) ordered_[c].Erase(Value(samples_[i], c));
}

void RestWindow::HoldSlice(std::size_t begin, std::size_t end) noexcept {
  // Out first, so that the ordered values never exceed the window: those before the new
  // beginning, then those from the new end on.
  for (std::size_t i = begin_; i < std::min(begin, end_); ++i) Release(i);
  for (std::size_t i = std::max(end, begin_); i < end_; ++i) Release(i);
  for (std::size_t i = begin; i < std::min(end, begin_); ++i) Hold(i);
  for (std::size_t i = std::max(begin, end_); i < end; ++i) Hold(i);
  begin_ = begin;
  end_ = end;
}

void RestWindow::SliceUpTo(std::int64_t cutoff_t_ns, std::size_t* begin,
                           std::size_t* end) const noexcept {
  // Samples are in time order, so the later ones are the last few (a detector lag), found from
  // the newest.
  std::size_t n = samples_.size();
  while (n > 0 && samples_[n - 1].t_ns > cutoff_t_ns) --n;
  *end = n;
  *begin = n > window_ ? n - window_ : 0;
}

void RestWindow::HoldLagging() noexcept {
  if (samples_.empty()) return;
  std::size_t begin, end;
  SliceUpTo(samples_.back().t_ns - hold_lag_ns_, &begin, &end);
  HoldSlice(begin, end);
}

void RestWindow::Push(const ImuSample& sample) noexcept {
  if (samples_.full()) {
    // The oldest leaves: out of the ordered values if they hold it, and every index moves down.
    if (begin_ > 0) {
      --begin_;
    } else if (end_ > 0) {
      Release(0);
    }
    if (end_ > 0) --end_;
  }
  samples_.PushBack(sample);
  // The slice is the lagging one between queries, and time only goes on: it moves forward, by
  // about one sample (the oldest out first: the ordered values hold window_ at most).
  const std::int64_t limit = sample.t_ns - hold_lag_ns_;
  for (; end_ < samples_.size() && samples_[end_].t_ns <= limit; ++end_) {
    if (end_ - begin_ == window_) Release(begin_++);
    Hold(end_);
  }
}

void RestWindow::Clear() noexcept {
  samples_.Clear();
  begin_ = end_ = 0;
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
  double mad;
  if (n % 2 == 0) {
    double mad_upper, mad_lower;  // the middle pair of the ordered distances, from one search
    KthPairOfTwo(up, n_up, down, below, n / 2, &mad_upper, &mad_lower);
    mad = 0.5 * (mad_upper + mad_lower);
  } else {
    mad = KthOfTwo(up, n_up, down, below, n / 2);
  }
  o.spread = 1.4826 * mad;
  return o;
}

bool RestWindow::Compute(std::int64_t cutoff_t_ns, std::size_t min_count, RestStats* out) noexcept {
  std::size_t begin, end;
  SliceUpTo(cutoff_t_ns, &begin, &end);
  const std::size_t n = end - begin;
  if (n < std::max<std::size_t>(min_count, 1)) return false;

  // A cut-off later than the held slice's end (a query of the whole window, the lag included):
  // the order statistics stay those of the held slice, the samples the detector has judged, as
  // long as it holds at least half as many as asked for, and the sums take the difference in and
  // out (O(lag)). Any other cut-off moves the held slice there and back, exactly.
  const bool beside = end > end_ && 2 * (end_ - begin_) >= n;
  // Held but not asked for, and asked for but not held (begin >= begin_ as end > end_).
  const std::size_t out_end = std::min(begin, end_), in_begin = std::max(begin, end_);
  if (!beside) HoldSlice(begin, end);
  Order order[kChannels];
  double mean[kChannels], sd[kChannels], clipped_mean[kChannels];
  const double count = static_cast<double>(n);
  for (int c = 0; c < kChannels; ++c) {
    const SortedBlocks& values = ordered_[c];
    order[c] = Describe(values);
    SortedBlocks::Wide sum = values.Sum(), sum_sq = values.SumOfSquares();
    if (beside) {
      const auto add = [&](std::size_t i, int sign) {
        const SortedBlocks::Wide q = SortedBlocks::Fixed(Value(samples_[i], c));
        sum += sign * q;
        sum_sq += sign * q * q;
      };
      for (std::size_t i = begin_; i < out_end; ++i) add(i, -1);
      for (std::size_t i = in_begin; i < end; ++i) add(i, +1);
    }
    // From the exact fixed-point sums: n * sum of squares - sum^2 is n (n - 1) times the
    // variance, exactly, in fixed-point units squared.
    mean[c] = SortedBlocks::FromFixed(sum) / count;
    const SortedBlocks::Wide scatter = static_cast<SortedBlocks::Wide>(n) * sum_sq - sum * sum;
    sd[c] =
        n > 1 ? std::sqrt(SortedBlocks::FromFixedSquared(scatter) / (count * (count - 1.0))) : 0.0;
    // A spread of 0 means more than half the samples share one quantisation step; the standard
    // deviation then says how far the rest reach.
    const double clip = kClipSpreads * (order[c].spread > 0.0 ? order[c].spread : sd[c]);
    const double lo = order[c].median - clip, hi = order[c].median + clip;
    SortedBlocks::RangeSum kept = values.Within(lo, hi);
    if (beside) {
      const auto keep = [&](std::size_t i, int sign) {
        const double x = Value(samples_[i], c);
        if (!(x >= lo && x <= hi)) return;
        kept.count = sign > 0 ? kept.count + 1 : kept.count - 1;
        kept.sum += sign * static_cast<SortedBlocks::Wide>(SortedBlocks::Fixed(x));
      };
      for (std::size_t i = begin_; i < out_end; ++i) keep(i, -1);
      for (std::size_t i = in_begin; i < end; ++i) keep(i, +1);
    }
    clipped_mean[c] = kept.count > 0
                          ? SortedBlocks::FromFixed(kept.sum) / static_cast<double>(kept.count)
                          : order[c].median;
  }
  HoldLagging();

  RestStats s;
  s.count = static_cast<std::uint32_t>(n);
  s.first_t_ns = samples_[begin].t_ns;
  s.last_t_ns = samples_[end - 1].t_ns;
  for (int c = 0; c < kChannels; ++c) {
    const int axis = c % 3;
    if (c < 3) {
      s.accel_median[axis] = order[c].median;
      s.accel_clipped_mean[axis] = clipped_mean[c];
      s.accel_spread[axis] = order[c].spread;
      s.accel_mean[axis] = mean[c];
      s.accel_std[axis] = sd[c];
    } else {
      s.gyro_median[axis] = order[c].median;
      s.gyro_clipped_mean[axis] = clipped_mean[c];
      s.gyro_spread[axis] = order[c].spread;
      s.gyro_std[axis] = sd[c];
    }
  }
  *out = s;
  return true;
}

double RestWindow::GyroBlockMeanStd(std::int64_t block_ns) const noexcept {
  if (end_ <= begin_ || block_ns <= 0) return 0.0;
  Eigen::Vector3d block_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  std::size_t in_block = 0, blocks = 0;
  std::int64_t block_start = samples_[begin_].t_ns;
  for (std::size_t i = begin_; i < end_; ++i) {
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
