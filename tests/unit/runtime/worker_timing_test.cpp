// The worker's timing (the status's TimingSplit): buckets, percentiles, the period's figures.
#include "worker_timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace imupos::runtime {
namespace {

TEST(DurationStats, EveryDurationFallsInABucketWhoseEdgesHoldIt) {
  for (std::uint64_t ns = 0; ns < 100000; ++ns) {
    const std::size_t k = DurationStats::Bucket(ns);
    ASSERT_LT(static_cast<double>(ns), DurationStats::UpperEdgeNs(k)) << ns;
    if (k > 0) {
      ASSERT_GE(static_cast<double>(ns), DurationStats::UpperEdgeNs(k - 1)) << ns;
    }
  }
  // Large values too, up to the last bucket.
  for (std::uint64_t ns = 100000; ns < (std::uint64_t{1} << 39); ns = ns * 5 / 4 + 7) {
    const std::size_t k = DurationStats::Bucket(ns);
    ASSERT_LT(static_cast<double>(ns), DurationStats::UpperEdgeNs(k)) << ns;
    ASSERT_GE(static_cast<double>(ns), DurationStats::UpperEdgeNs(k - 1)) << ns;
  }
  EXPECT_EQ(DurationStats::Bucket(std::uint64_t{1} << 62), DurationStats::kBuckets - 1);
}

TEST(DurationStats, ABucketIsAtMostAQuarterWiderThanItsLowerEdge) {
  for (std::size_t k = 9; k + 1 < DurationStats::kBuckets; ++k) {
    EXPECT_LE(DurationStats::UpperEdgeNs(k) / DurationStats::UpperEdgeNs(k - 1), 1.25 + 1e-12) << k;
  }
}

TEST(DurationStats, P99IsAtOrAboveTheTrueOneAndWithinAQuarterOfIt) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> dist(std::log(2e5), 1.0);  // around 0.2 ms
  DurationStats stats;
  std::vector<std::int64_t> all;
  for (int i = 0; i < 20000; ++i) {
    const auto ns = static_cast<std::int64_t>(dist(rng));
    all.push_back(ns);
    stats.Observe(ns);
  }
  std::sort(all.begin(), all.end());
  const double truth_s =
      static_cast<double>(
          all[static_cast<std::size_t>(0.99 * static_cast<double>(all.size())) - 1]) *
      1e-9;
  EXPECT_GE(stats.quantile_s(0.99), truth_s);
  EXPECT_LE(stats.quantile_s(0.99), truth_s * 1.25);
  EXPECT_DOUBLE_EQ(stats.max_s(), static_cast<double>(all.back()) * 1e-9);
  double sum = 0;
  for (const std::int64_t v : all) sum += static_cast<double>(v);
  EXPECT_NEAR(stats.mean_s(), sum / static_cast<double>(all.size()) * 1e-9, 1e-12);
  EXPECT_EQ(stats.count(), all.size());
}

TEST(DurationStats, OneLongStallShowsInTheMaximumNotInTheP99) {
  DurationStats stats;
  for (int i = 0; i < 999; ++i) stats.Observe(50'000);  // 50 us
  stats.Observe(100'000'000);                           // one 100 ms stall
  EXPECT_LT(stats.quantile_s(0.99), 60e-6);
  EXPECT_DOUBLE_EQ(stats.max_s(), 0.1);
}

TEST(DurationStats, NegativeDurationsCountAsZeroAndEmptyStatsAreZero) {
  DurationStats stats;
  EXPECT_EQ(stats.quantile_s(0.99), 0.0);
  EXPECT_EQ(stats.mean_s(), 0.0);
  stats.Observe(-5000);  // a source clock ahead of this host's
  EXPECT_EQ(stats.count(), 1u);
  EXPECT_EQ(stats.max_s(), 0.0);
  EXPECT_EQ(stats.quantile_s(0.99), 0.0);
}

TEST(WorkerTiming, APeriodReportsItsReadingsLongestWriteAndPassThenStartsAfresh) {
  WorkerTiming timing(1'000'000'000);
  timing.ObserveReading(20'000, 30'000, 400, 5'000);
  timing.ObserveReading(25'000, 35'000, 600, 7'000);
  timing.ObserveWrite(3'000, "imupos/pose");
  timing.ObserveWrite(90'000'000, "imupos/status");
  timing.ObserveWrite(4'000, "imupos/bias");
  timing.ObservePass(120'000);
  timing.ObservePass(95'000'000);
  dds::TimingSplit out;
  timing.Close(3'500'000'000, &out);
  EXPECT_DOUBLE_EQ(out.period_s, 2.5);
  EXPECT_EQ(out.readings, 2u);
  EXPECT_NEAR(out.estimator.mean_s, 500e-9, 1e-15);
  EXPECT_DOUBLE_EQ(out.estimator.max_s, 600e-9);
  EXPECT_DOUBLE_EQ(out.queue.max_s, 35e-6);
  EXPECT_DOUBLE_EQ(out.dds_in.max_s, 25e-6);
  EXPECT_DOUBLE_EQ(out.dds_out.max_s, 7e-6);
  EXPECT_DOUBLE_EQ(out.write_max_s, 0.09);
  EXPECT_EQ(out.write_max_topic, "imupos/status");
  EXPECT_DOUBLE_EQ(out.pass_max_s, 0.095);

  timing.Close(4'500'000'000, &out);
  EXPECT_DOUBLE_EQ(out.period_s, 1.0);
  EXPECT_EQ(out.readings, 0u);
  EXPECT_EQ(out.write_max_s, 0.0);
  EXPECT_EQ(out.write_max_topic, "");
  EXPECT_EQ(out.pass_max_s, 0.0);
}

}  // namespace
}  // namespace imupos::runtime
