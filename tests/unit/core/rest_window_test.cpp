#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "imupos/core/rest_window.hpp"

namespace imupos::core {
namespace {

ImuSample Sample(std::int64_t t, double ax, double gz) {
  ImuSample s;
  s.t_ns = t;
  s.accel_m_s2 = {ax, 0, 9.8};
  s.gyro_rad_s = {0, 0, gz};
  return s;
}

// The statistics as a pass over the whole window computes them (nth_element for the medians, sums
// in time order): what RestWindow gave before its values were kept in order. The order statistics
// must still be the same bit for bit; the sums are now exact sums of fixed-point values, so the
// means and standard deviations may differ by the fixed-point rounding (half a step per value).
struct Reference {
  double mean, sd, median, spread, clipped_mean;
  // A value at the clip's edge (quantised values and a clip of 4 standard deviations, which the
  // fixed point moves by its rounding): kept by one and not the other, so not compared.
  bool clip_edge;
};

double ReferenceMedian(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

// x: the values the sums are of; ordered: those the order statistics are of (the same, or the
// held slice when a cut-off is later than it).
Reference ReferenceChannel(const std::vector<double>& x, const std::vector<double>& ordered) {
  Reference r{};
  const std::size_t n = x.size();
  double sum = 0.0;
  for (double v : x) sum += v;
  r.mean = sum / static_cast<double>(n);
  double ss = 0.0;
  for (double v : x) ss += (v - r.mean) * (v - r.mean);
  r.sd = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
  r.median = ReferenceMedian(ordered);
  std::vector<double> dev(ordered.size());
  for (std::size_t i = 0; i < ordered.size(); ++i) dev[i] = std::fabs(ordered[i] - r.median);
  r.spread = 1.4826 * ReferenceMedian(dev);
  const double clip = kClipSpreads * (r.spread > 0.0 ? r.spread : r.sd);
  double kept_sum = 0.0;
  std::size_t kept = 0;
  for (double v : x) {
    r.clip_edge = r.clip_edge || std::fabs(std::fabs(v - r.median) - clip) <= 1e-9 * clip;
    if (std::fabs(v - r.median) <= clip) {
      kept_sum += v;
      ++kept;
    }
  }
  r.clipped_mean = kept > 0 ? kept_sum / static_cast<double>(kept) : r.median;
  return r;
}

// Half a fixed-point step: how far a mean of rounded values can be from the mean of the values.
constexpr double kHalfStep = 0.5 / (1 << SortedBlocks::kFixedBits);

void ExpectLikeAPass(const std::vector<ImuSample>& used, const std::vector<ImuSample>& ordered,
                     const RestStats& st) {
  ASSERT_EQ(st.count, used.size());
  EXPECT_EQ(st.first_t_ns, used.front().t_ns);
  EXPECT_EQ(st.last_t_ns, used.back().t_ns);
  for (int c = 0; c < 6; ++c) {
    std::vector<double> x, o;
    for (const ImuSample& s : used) x.push_back(c < 3 ? s.accel_m_s2[c] : s.gyro_rad_s[c - 3]);
    for (const ImuSample& s : ordered) o.push_back(c < 3 ? s.accel_m_s2[c] : s.gyro_rad_s[c - 3]);
    const Reference r = ReferenceChannel(x, o);
    const int a = c % 3;
    if (c < 3) {
      EXPECT_EQ(st.accel_median[a], r.median) << "channel " << c;
      EXPECT_EQ(st.accel_spread[a], r.spread) << "channel " << c;
      if (!r.clip_edge) {
        EXPECT_NEAR(st.accel_clipped_mean[a], r.clipped_mean, kHalfStep) << "channel " << c;
      }
      EXPECT_NEAR(st.accel_mean[a], r.mean, kHalfStep) << "channel " << c;
      EXPECT_NEAR(st.accel_std[a], r.sd, 2.0 * kHalfStep) << "channel " << c;
    } else {
      EXPECT_EQ(st.gyro_median[a], r.median) << "channel " << c;
      EXPECT_EQ(st.gyro_spread[a], r.spread) << "channel " << c;
      if (!r.clip_edge) {
        EXPECT_NEAR(st.gyro_clipped_mean[a], r.clipped_mean, kHalfStep) << "channel " << c;
      }
      EXPECT_NEAR(st.gyro_std[a], r.sd, 2.0 * kHalfStep) << "channel " << c;
    }
  }
}

// Windows that slide, cut-offs a detector lag back and none, quantised values (many equal, odd and
// even counts) and spikes: the order statistics equal the whole-window pass's bit for bit, the
// sums within the fixed-point rounding.
TEST(RestWindow, StatisticsAreThoseOfAPassOverTheWholeWindow) {
  std::mt19937_64 rng(19);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // 1 kHz; the window holds 40 ms of samples beyond the lag it keeps its values at (10 ms).
  constexpr std::int64_t kStepNs = 1'000'000;
  // (4: a window shorter than the lag, whose held slice and whole window do not overlap.)
  for (const std::size_t capacity : {4u, 16u, 17u, 100u, 1000u}) {
    RestWindow w(capacity, 10 * kStepNs);
    std::vector<ImuSample> all;
    for (int i = 0; i < 2500; ++i) {
      ImuSample s;
      s.t_ns = kStepNs * static_cast<std::int64_t>(i);
      const double step = i % 700 < 350 ? 0.0 : 1e-3;  // quantised half of the time
      for (int a = 0; a < 3; ++a) {
        double f = (a == 2 ? 9.8 : 0.1) + 0.01 * noise(rng);
        double g = 0.002 + 0.001 * noise(rng);
        if (step > 0.0) {
          f = step * std::round(f / step);
          g = step * std::round(g / step);
        }
        if (unit(rng) < 0.01) f += 5.0;  // a tap
        s.accel_m_s2[a] = f;
        s.gyro_rad_s[a] = g;
      }
      w.Push(s);
      all.push_back(s);
      if (i % 37 != 0) continue;
      // The statistics of a cut-off: the last `capacity` samples no later than it. The order
      // statistics of a cut-off later than the held slice (10 samples back) are the held
      // slice's when that holds at least half as many.
      const auto last_before = [&](std::size_t back) {
        const std::size_t upto = all.size() > back ? all.size() - back : 0;
        const std::size_t n = std::min(upto, capacity);
        return std::vector<ImuSample>(all.begin() + static_cast<std::ptrdiff_t>(upto - n),
                                      all.begin() + static_cast<std::ptrdiff_t>(upto));
      };
      const std::vector<ImuSample> held = last_before(10);
      for (const std::size_t lag : {0u, 1u, 5u, 10u, 40u}) {
        if (lag >= all.size()) continue;
        const std::int64_t cutoff = all[all.size() - 1 - lag].t_ns;
        const std::vector<ImuSample> used = last_before(lag);
        const bool beside = lag < 10 && 2 * held.size() >= used.size();
        SCOPED_TRACE("capacity " + std::to_string(capacity) + ", sample " + std::to_string(i) +
                     ", cut-off " + std::to_string(lag) + " back");
        RestStats st;
        ASSERT_TRUE(w.Compute(cutoff, 1, &st));
        ExpectLikeAPass(used, beside ? held : used, st);
      }
    }
  }
}

void ExpectSame(const RestStats& a, const RestStats& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.accel_median, b.accel_median);
  EXPECT_EQ(a.gyro_median, b.gyro_median);
  EXPECT_EQ(a.accel_clipped_mean, b.accel_clipped_mean);
  EXPECT_EQ(a.gyro_clipped_mean, b.gyro_clipped_mean);
  EXPECT_EQ(a.accel_spread, b.accel_spread);
  EXPECT_EQ(a.gyro_spread, b.gyro_spread);
  EXPECT_EQ(a.accel_mean, b.accel_mean);
  EXPECT_EQ(a.accel_std, b.accel_std);
  EXPECT_EQ(a.gyro_std, b.gyro_std);
}

// The sums are exact: a window that has slid over thousands of samples (each added, taken in and
// out for cut-offs, and removed) gives the same statistics, bit for bit, as a new window given
// only the samples it now holds. A running floating-point sum would carry its history.
TEST(RestWindow, ASlidWindowsStatisticsEqualThoseOfANewWindowWithItsSamples) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  constexpr std::size_t kCapacity = 300;
  RestWindow slid(kCapacity);
  std::vector<ImuSample> all;
  for (int i = 0; i < 6000; ++i) {
    ImuSample s;
    s.t_ns = 1000 * static_cast<std::int64_t>(i);
    for (int a = 0; a < 3; ++a) {
      // Large values early (a motion's, 1e3 m/s^2), small ones late: a float sum would keep the
      // large ones' rounding.
      const double scale = i < 3000 ? 1000.0 : 0.01;
      s.accel_m_s2[a] = (a == 2 ? 9.8 : 0.0) + scale * noise(rng);
      s.gyro_rad_s[a] = 1e-3 * noise(rng) + (i < 3000 ? 10.0 : 0.0);
    }
    slid.Push(s);
    all.push_back(s);
    if (i % 101 == 0) {
      RestStats ignored;
      slid.Compute(s.t_ns - 20000, 1, &ignored);  // a cut-off 20 samples back
    }
  }
  RestWindow fresh(kCapacity);
  // More than it keeps: it ends with the same samples as the slid one.
  for (std::size_t i = all.size() - 2 * kCapacity; i < all.size(); ++i) fresh.Push(all[i]);
  for (const std::int64_t back_ns : {0, 5000, 40000}) {
    RestStats a, b;
    ASSERT_TRUE(slid.Compute(all.back().t_ns - back_ns, 1, &a));
    ASSERT_TRUE(fresh.Compute(all.back().t_ns - back_ns, 1, &b));
    ExpectSame(a, b);
  }
}

TEST(RestWindow, MedianIgnoresOutliersUnlikeTheMean) {
  RestWindow b(64);
  for (int i = 0; i < 20; ++i) b.Push(Sample(i, i == 7 ? 100.0 : 1.0 + 0.01 * (i % 3), 0.5));
  RestStats st;
  ASSERT_TRUE(b.Compute(1000, 16, &st));
  EXPECT_NEAR(st.accel_median.x(), 1.01, 1e-12);
  EXPECT_GT(st.accel_mean.x(), 5.0);
  EXPECT_EQ(st.count, 20u);
  EXPECT_DOUBLE_EQ(st.gyro_median.z(), 0.5);
  EXPECT_LT(st.accel_spread.x(), 0.02);
}

TEST(RestWindow, KeepsOnlyTheLastNSamples) {
  RestWindow b(16);
  for (int i = 0; i < 40; ++i) b.Push(Sample(i, i < 24 ? 5.0 : 1.0, 0));
  RestStats st;
  ASSERT_TRUE(b.Compute(1000, 16, &st));
  EXPECT_DOUBLE_EQ(st.accel_median.x(), 1.0);
  EXPECT_EQ(st.first_t_ns, 24);
  EXPECT_EQ(st.last_t_ns, 39);
}

TEST(RestWindow, ExcludesSamplesAfterTheCutoff) {
  RestWindow b(64);
  for (int i = 0; i < 40; ++i) b.Push(Sample(i, i < 30 ? 1.0 : 9.0, 0));
  RestStats st;
  ASSERT_TRUE(b.Compute(29, 16, &st));
  EXPECT_DOUBLE_EQ(st.accel_median.x(), 1.0);
  EXPECT_EQ(st.count, 30u);
  EXPECT_FALSE(b.Compute(10, 16, &st));  // too few before the cut-off
}

TEST(RestWindow, EvenCountMedianAveragesTheMiddlePair) {
  RestWindow b(64);
  for (int i = 0; i < 16; ++i) b.Push(Sample(i, static_cast<double>(i), 0));
  RestStats st;
  ASSERT_TRUE(b.Compute(1000, 16, &st));
  EXPECT_DOUBLE_EQ(st.accel_median.x(), 7.5);
}

TEST(RestWindow, ClippedMeanIgnoresASpikeAsTheMedianDoes) {
  RestWindow b(64);
  for (int i = 0; i < 20; ++i) b.Push(Sample(i, i == 7 ? 100.0 : 1.0 + 0.01 * (i % 3), 0.5));
  RestStats st;
  ASSERT_TRUE(b.Compute(1000, 16, &st));
  // The 19 samples without the spike: 1.00 x7, 1.01 x6, 1.02 x6.
  EXPECT_NEAR(st.accel_clipped_mean.x(), (7 * 1.00 + 6 * 1.01 + 6 * 1.02) / 19.0, kHalfStep);
  EXPECT_DOUBLE_EQ(st.gyro_clipped_mean.z(), 0.5);  // all samples equal: spread 0
}

TEST(RestWindow, ClippedMeanOfQuantisedSamplesIsFinerThanTheirStep) {
  // A phone gyro's output step (1/16.4 deg/s), noise of about 3.7 steps, a true rate of 0.3
  // steps: the median can only land on a step or halfway between two.
  constexpr double kStep = 1.0e-3, kTrue = 0.3e-3, kSigma = 3.7e-3;
  RestWindow b(2048);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, kSigma);
  for (int i = 0; i < 2048; ++i) {
    b.Push(Sample(i, 0.0, kStep * std::round((kTrue + noise(rng)) / kStep)));
  }
  RestStats st;
  ASSERT_TRUE(b.Compute(1 << 20, 16, &st));
  const double median_steps = st.gyro_median.z() / kStep;
  EXPECT_DOUBLE_EQ(2.0 * median_steps, std::round(2.0 * median_steps));
  // Standard error of the mean: 3.7e-3 / sqrt(2048) = 0.08e-3.
  EXPECT_NEAR(st.gyro_clipped_mean.z(), kTrue, 0.25e-3);
  EXPECT_LT(std::fabs(st.gyro_clipped_mean.z() - kTrue), std::fabs(st.gyro_median.z() - kTrue));
}

TEST(RestWindow, BlockMeanNoiseOfWhiteNoiseFallsAsTheRootOfTheBlockLength) {
  // 4000 samples of white gyro noise in blocks of 40: each block mean has sigma / sqrt(40).
  constexpr double kSigma = 2e-3;
  RestWindow b(4000);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, kSigma);
  for (int i = 0; i < 4000; ++i) {
    ImuSample s = Sample(i, 0.0, 0.0);
    s.gyro_rad_s = {noise(rng), noise(rng), noise(rng)};
    b.Push(s);
  }
  const double block_std = b.GyroBlockMeanStd(40);
  EXPECT_NEAR(block_std, kSigma / std::sqrt(40.0), 0.1 * kSigma / std::sqrt(40.0));
  EXPECT_EQ(b.GyroBlockMeanStd(2000), 0.0);  // two blocks: fewer than four fit
  EXPECT_EQ(b.GyroBlockMeanStd(0), 0.0);
}

TEST(RestWindow, ClearForgetsTheSamples) {
  RestWindow b(64);
  for (int i = 0; i < 20; ++i) b.Push(Sample(i, 1.0, 0));
  b.Clear();
  EXPECT_EQ(b.size(), 0u);
  RestStats st;
  EXPECT_FALSE(b.Compute(1000, 1, &st));
  for (int i = 100; i < 116; ++i) b.Push(Sample(i, 2.0, 0));
  ASSERT_TRUE(b.Compute(1000, kMinRestSamples, &st));
  EXPECT_EQ(st.first_t_ns, 100);
  EXPECT_DOUBLE_EQ(st.accel_mean.x(), 2.0);
}

}  // namespace
}  // namespace imupos::core
