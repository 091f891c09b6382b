#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  EXPECT_NEAR(st.accel_clipped_mean.x(), (7 * 1.00 + 6 * 1.01 + 6 * 1.02) / 19.0, 1e-12);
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
