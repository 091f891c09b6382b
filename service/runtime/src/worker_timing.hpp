// The worker's own timing, for the TimingSplit on imupos/status: per stage of a reading's way
// through the service (DDS transit, the hand-over queue, the estimator, the writes) the mean, a
// 99th percentile and the maximum over one status period, plus the longest write and the longest
// pass away from the queue. Fixed storage, no allocation: the worker observes every reading.
// Private to the runtime.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "imupos/dds/status.hpp"

namespace imupos::runtime {

// Durations in ns into buckets a quarter of an octave wide, so that a percentile read from them
// (a bucket's upper edge) is at most 25 % above the true one; the last bucket (from about
// 2^40 ns, 18 min) takes everything longer.
class DurationStats {
 public:
  static constexpr std::size_t kBuckets = 160;

  void Observe(std::int64_t ns) noexcept {
    const std::uint64_t v = ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
    ++counts_[Bucket(v)];
    ++count_;
    sum_ns_ += static_cast<double>(v);
    max_ns_ = std::max(max_ns_, v);
  }

  std::uint64_t count() const noexcept { return count_; }
  double mean_s() const noexcept {
    return count_ == 0 ? 0.0 : sum_ns_ / static_cast<double>(count_) * 1e-9;
  }
  double max_s() const noexcept { return static_cast<double>(max_ns_) * 1e-9; }
  // The upper edge of the bucket that holds the q-quantile (0 < q <= 1), never above the maximum.
  double quantile_s(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const double rank = q * static_cast<double>(count_);
    std::uint64_t seen = 0;
    for (std::size_t k = 0; k < kBuckets; ++k) {
      seen += counts_[k];
      if (static_cast<double>(seen) >= rank) {
        return std::min(UpperEdgeNs(k), static_cast<double>(max_ns_)) * 1e-9;
      }
    }
    return max_s();
  }
  dds::StageTiming Summary() const noexcept { return {mean_s(), quantile_s(0.99), max_s()}; }
  void Reset() noexcept { *this = DurationStats(); }

  // Below 8 ns one bucket per value; above, four per octave: [(4 + q) 2^(o-2), (5 + q) 2^(o-2))
  // for the octave o (2^o <= ns < 2^(o+1)) and its quarter q.
  static std::size_t Bucket(std::uint64_t ns) noexcept {
    if (ns < 8) return static_cast<std::size_t>(ns);
    const int octave = 63 - __builtin_clzll(ns);
    const std::size_t quarter = static_cast<std::size_t>((ns >> (octave - 2)) & 3U);
    return std::min(8 + 4 * static_cast<std::size_t>(octave - 3) + quarter, kBuckets - 1);
  }
  // The first ns above bucket k.
  static double UpperEdgeNs(std::size_t k) noexcept {
    if (k < 8) return static_cast<double>(k + 1);
    const std::size_t octave = 3 + (k - 8) / 4;
    const std::size_t quarter = (k - 8) % 4;
    return static_cast<double>(5 + quarter) * static_cast<double>(std::uint64_t{1} << (octave - 2));
  }

 private:
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  double sum_ns_ = 0.0;
  std::uint64_t max_ns_ = 0;
};

// One status period of the worker: the stages of every reading processed, the longest write and
// the longest pass.
class WorkerTiming {
 public:
  explicit WorkerTiming(std::int64_t start_ns) : period_start_ns_(start_ns) {}

  void ObserveReading(std::int64_t transit_ns, std::int64_t queued_ns, std::int64_t step_ns,
                      std::int64_t out_ns) noexcept {
    dds_in_.Observe(transit_ns);
    queue_.Observe(queued_ns);
    estimator_.Observe(step_ns);
    dds_out_.Observe(out_ns);
  }
  // topic: a name that outlives the period (the writer's topic's).
  void ObserveWrite(std::int64_t ns, const char* topic) noexcept {
    if (ns > write_max_ns_ || write_max_topic_ == nullptr) {
      write_max_ns_ = ns;
      write_max_topic_ = topic;
    }
  }
  void ObservePass(std::int64_t ns) noexcept { pass_max_ns_ = std::max(pass_max_ns_, ns); }

  // The period up to now_ns into out (its write_max_topic's capacity kept: no allocation once it
  // holds 31 characters), and a new period starts.
  void Close(std::int64_t now_ns, dds::TimingSplit* out) noexcept {
    out->period_s = static_cast<double>(now_ns - period_start_ns_) * 1e-9;
    out->readings = estimator_.count();
    out->dds_in = dds_in_.Summary();
    out->queue = queue_.Summary();
    out->estimator = estimator_.Summary();
    out->dds_out = dds_out_.Summary();
    out->write_max_s = static_cast<double>(std::max<std::int64_t>(write_max_ns_, 0)) * 1e-9;
    out->write_max_topic.assign(write_max_topic_ == nullptr ? "" : write_max_topic_);
    out->pass_max_s = static_cast<double>(pass_max_ns_) * 1e-9;
    dds_in_.Reset();
    queue_.Reset();
    estimator_.Reset();
    dds_out_.Reset();
    write_max_ns_ = 0;
    write_max_topic_ = nullptr;
    pass_max_ns_ = 0;
    period_start_ns_ = now_ns;
  }

 private:
  std::int64_t period_start_ns_;
  DurationStats dds_in_, queue_, estimator_, dds_out_;
  std::int64_t write_max_ns_ = 0;
  const char* write_max_topic_ = nullptr;
  std::int64_t pass_max_ns_ = 0;
};

}  // namespace imupos::runtime
