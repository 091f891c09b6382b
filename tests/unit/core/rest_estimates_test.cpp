#include "imupos/core/rest_estimates.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "analytic.hpp"

namespace imupos::core {
namespace {

using test::kG;

constexpr std::int64_t kStepNs = 2'500'000;  // 400 Hz

// n rest samples from t0_ns on: force f, gyro w, white noise of the given sigmas.
void AddRest(RestEstimates* e, std::int64_t t0_ns, int n, const Eigen::Vector3d& f,
             const Eigen::Vector3d& w, double accel_sigma, double gyro_sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t_ns = t0_ns + k * kStepNs;
    s.accel_m_s2 = f + accel_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    s.gyro_rad_s = w + gyro_sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    e->Add(s);
  }
}

const Eigen::Vector3d kGyroBias(0.002, -0.001, 0.003);
const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

// An estimator aligned on 400 quiet samples (1 s) of a level rest.
RestEstimates Aligned(const BiasConfig& bias = {}) {
  RestEstimates e(bias, StillnessConfig{}, 0);
  e.Reset();
  AddRest(&e, 0, 400, Eigen::Vector3d(0.01, 0, kG), kGyroBias, 0.02, 0.003, 1);
  RestStats st;
  EXPECT_TRUE(e.Stats(400 * kStepNs, &st));
  e.MeasureNoise(st);
  e.TakeAlignment(st, kLevel);
  e.BeginRest(true);
  return e;
}

TEST(RestEstimates, TheAlignmentRestGivesTheNoiseGravityAndFirstBiases) {
  const RestEstimates e = Aligned();
  EXPECT_NEAR(e.noise().accel_m_s2, 0.02, 0.002);
  EXPECT_NEAR(e.noise().gyro_rad_s, 0.003, 0.0003);
  EXPECT_NEAR(e.noise().gravity_m_s2, std::hypot(0.01, kG), 0.005);
  const BiasEstimate& b = e.bias();
  EXPECT_TRUE(b.valid);
  EXPECT_TRUE(b.accepted);
  EXPECT_EQ(b.sequence, 1u);
  EXPECT_EQ(b.sample_count, 400u);
  EXPECT_EQ(b.window_start_ns, 0);
  EXPECT_EQ(b.window_end_ns, 399 * kStepNs);
  EXPECT_EQ(b.gravity_m_s2, e.noise().gravity_m_s2);
  EXPECT_LT((b.gyro_body_rad_s - kGyroBias).norm(), 5e-4);
  // The nav-frame offset absorbs the horizontal force of the rest, and only g is taken out.
  EXPECT_NEAR(b.accel_nav_m_s2.x(), 0.01, 0.005);
  EXPECT_NEAR(b.accel_nav_m_s2.z(), kG - e.noise().gravity_m_s2, 0.005);
  EXPECT_EQ(e.ReferenceForceNav(),
            Eigen::Vector3d(0, 0, e.noise().gravity_m_s2) + b.accel_nav_m_s2);
  EXPECT_DOUBLE_EQ(e.gyro_bias_sigma_rad_s(), e.noise().gyro_rad_s / 20.0);  // sqrt(400)
}

TEST(RestEstimates, TheBiasIsTakenWithTheAttitudeGiven) {
  RestEstimates e = Aligned();
  AddRest(&e, 400 * kStepNs, 400, Eigen::Vector3d(0.01, 0, kG), kGyroBias, 0.02, 0.003, 2);
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(0.5 * test::kPi, Eigen::Vector3d::UnitZ()));
  e.TakeBias(800 * kStepNs, yawed);
  EXPECT_EQ(e.bias().sequence, 2u);
  EXPECT_NEAR(e.bias().accel_nav_m_s2.y(), 0.01, 0.005);  // body x is nav y
  EXPECT_NEAR(e.bias().accel_nav_m_s2.x(), 0.0, 0.005);
}

TEST(RestEstimates, ARestSpreadBeyondTheRatioIsBookedButNotUsed) {
  RestEstimates e = Aligned();
  const Eigen::Vector3d gyro_before = e.bias().gyro_body_rad_s;
  // Four times the first rest's accelerometer noise: beyond max_spread_ratio 3.
  e.ClearWindow();
  AddRest(&e, 400 * kStepNs, 400, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero(), 0.08, 0.003,
          3);
  e.TakeBias(800 * kStepNs, kLevel);
  const BiasEstimate& b = e.bias();
  EXPECT_EQ(b.sequence, 2u);
  EXPECT_TRUE(b.valid);
  EXPECT_FALSE(b.accepted);
  EXPECT_STREQ(b.reject_reason, "accelerometer spread above bias.max_spread_ratio x rest noise");
  EXPECT_EQ(b.window_start_ns, 400 * kStepNs);
  EXPECT_EQ(b.gyro_body_rad_s, gyro_before);
}

TEST(RestEstimates, ANoisyGyroIsRejectedWithItsOwnReason) {
  RestEstimates e = Aligned();
  e.ClearWindow();
  AddRest(&e, 400 * kStepNs, 400, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.012, 4);
  e.TakeBias(800 * kStepNs, kLevel);
  EXPECT_FALSE(e.bias().accepted);
  EXPECT_STREQ(e.bias().reject_reason, "gyro spread above bias.max_spread_ratio x rest noise");
}

TEST(RestEstimates, AGyroCentreFarFromTheBiasInUseIsARotationNotABias) {
  // A foot rolling through a stance: quiet enough for the spread check, but the gyro mean is a
  // turn of 0.05 rad/s, five times bias.max_gyro_change_rad_s from the bias in use.
  RestEstimates e = Aligned();
  e.ClearWindow();
  const Eigen::Vector3d turning = kGyroBias + Eigen::Vector3d(0.0, 0.05, 0.0);
  AddRest(&e, 400 * kStepNs, 400, Eigen::Vector3d(0.01, 0, kG), turning, 0.02, 0.003, 5);
  e.TakeBias(800 * kStepNs, kLevel);
  EXPECT_FALSE(e.bias().accepted);
  EXPECT_STREQ(e.bias().reject_reason, "gyro centre beyond bias.max_gyro_change_rad_s of the bias");
  EXPECT_LT(std::strlen(e.bias().reject_reason), 64u);  // the IDL's string<63>
  EXPECT_LT((e.bias().gyro_body_rad_s - kGyroBias).norm(), 5e-4);
  // The same rest's force still gives the rest gravity: only the gyro centre is in doubt.
  RestStats st;
  ASSERT_TRUE(e.Stats(800 * kStepNs, &st));
  e.TakeRestGravity(st);
  EXPECT_TRUE(e.bias().accepted);
}

TEST(RestEstimates, ABiasThatMovedWithinTheLimitIsTaken) {
  RestEstimates e = Aligned();
  e.ClearWindow();
  const Eigen::Vector3d moved = kGyroBias + Eigen::Vector3d(0.006, 0.0, 0.0);  // below 0.01
  AddRest(&e, 400 * kStepNs, 400, Eigen::Vector3d(0.01, 0, kG), moved, 0.02, 0.003, 6);
  e.TakeBias(800 * kStepNs, kLevel);
  EXPECT_TRUE(e.bias().accepted);
  EXPECT_LT((e.bias().gyro_body_rad_s - moved).norm(), 5e-4);
  // And with the check off (a limit of infinity is not a key value; 10 rad/s is the top).
  BiasConfig loose;
  loose.max_gyro_change_rad_s = 10.0;
  RestEstimates f = Aligned(loose);
  f.ClearWindow();
  AddRest(&f, 400 * kStepNs, 400, Eigen::Vector3d(0.01, 0, kG),
          kGyroBias + Eigen::Vector3d(0.0, 0.05, 0.0), 0.02, 0.003, 5);
  f.TakeBias(800 * kStepNs, kLevel);
  EXPECT_TRUE(f.bias().accepted);
}

TEST(RestEstimates, TheRefreshComesAtTStopMaxThenAsTheWindowDoubles) {
  BiasConfig c;
  c.rest_window = 1000;
  RestEstimates e = Aligned(c);  // the alignment estimate had 400 samples
  e.BeginRest(false);            // a new rest after a motion: no estimate from it yet
  EXPECT_FALSE(e.RefreshDue(0.9));
  EXPECT_TRUE(e.RefreshDue(1.0));  // t_stop_max_s
  e.ClearWindow();
  AddRest(&e, 0, 500, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 5);
  e.TakeBias(500 * kStepNs, kLevel);  // 500 samples in this estimate
  EXPECT_FALSE(e.RefreshDue(2.0));
  AddRest(&e, 500 * kStepNs, 499, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 6);
  EXPECT_FALSE(e.RefreshDue(2.0));
  AddRest(&e, 999 * kStepNs, 1, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 7);
  EXPECT_TRUE(e.RefreshDue(2.0));  // as many new samples as the last estimate had
  e.TakeBias(1000 * kStepNs, kLevel);
  EXPECT_EQ(e.bias().sample_count, 1000u);
  // From a full window on, every bias.rest_window samples.
  AddRest(&e, 1000 * kStepNs, 999, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 8);
  EXPECT_FALSE(e.RefreshDue(5.0));
  AddRest(&e, 1999 * kStepNs, 1, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 9);
  EXPECT_TRUE(e.RefreshDue(5.0));
}

TEST(RestEstimates, AtTheOnsetTheRestGivesItsLastBiasFromBeforeTheOnset) {
  RestEstimates e = Aligned();
  const std::uint64_t sequence = e.bias().sequence;
  e.EndRest(0.9, 300 * kStepNs, kLevel);  // shorter than t_stop_max_s: no bias
  EXPECT_EQ(e.bias().sequence, sequence);
  EXPECT_EQ(e.window().size(), 0u);
  AddRest(&e, 0, 400, Eigen::Vector3d(0, 0, kG), kGyroBias, 0.02, 0.003, 10);
  e.EndRest(1.0, 299 * kStepNs, kLevel);
  EXPECT_EQ(e.bias().sequence, sequence + 1);
  EXPECT_EQ(e.bias().sample_count, 300u);  // none after the onset
  EXPECT_EQ(e.bias().window_end_ns, 299 * kStepNs);
  EXPECT_EQ(e.window().size(), 0u);
}

TEST(RestEstimates, ARestsOwnGravityIsPublishedAsAnEstimate) {
  RestEstimates e = Aligned();
  const double g = e.noise().gravity_m_s2;
  e.ClearWindow();
  AddRest(&e, 0, 200, Eigen::Vector3d(0, 0.03, g + 0.004), kGyroBias, 0.0, 0.0, 11);
  RestStats st;
  ASSERT_TRUE(e.Stats(200 * kStepNs, &st));
  const Eigen::Vector3d gyro_before = e.bias().gyro_body_rad_s;
  e.TakeRestGravity(st);
  const BiasEstimate& b = e.bias();
  EXPECT_EQ(b.sequence, 2u);
  EXPECT_TRUE(b.accepted);
  EXPECT_EQ(b.sample_count, 200u);
  EXPECT_EQ(b.accel_nav_m_s2.head<2>(), Eigen::Vector2d::Zero());  // vertical only
  // Within the fixed-point sums' rounding (half a step).
  EXPECT_NEAR(b.accel_nav_m_s2.z(), std::hypot(0.03, g + 0.004) - g,
              0.5 / (1 << SortedBlocks::kFixedBits));
  EXPECT_EQ(b.gyro_body_rad_s, gyro_before);  // the gyro bias stays the last rest's
}

TEST(RestEstimates, ThePapersMedianOrTheClippedMeanByConfiguration) {
  // Three quantisation levels of the gyro (60 % at 0, 20 % each at 1 and 2 mrad/s): the median
  // sits on one, the clipped mean between them.
  auto centre = [](BiasEstimatorKind kind) {
    BiasConfig c;
    c.estimator = kind;
    RestEstimates e(c, StillnessConfig{}, 0);
    e.Reset();
    for (int k = 0; k < 100; ++k) {
      ImuSample s;
      s.t_ns = k * kStepNs;
      s.accel_m_s2 = Eigen::Vector3d(0, 0, kG);
      s.gyro_rad_s = Eigen::Vector3d(0, 0, 1e-3 * (k % 5 == 3 ? 1 : k % 5 == 4 ? 2 : 0));
      e.Add(s);
    }
    RestStats st;
    EXPECT_TRUE(e.Stats(100 * kStepNs, &st));
    e.MeasureNoise(st);
    e.TakeAlignment(st, kLevel);
    return e.bias().gyro_body_rad_s.z();
  };
  EXPECT_DOUBLE_EQ(centre(BiasEstimatorKind::kMedian), 0.0);
  // None is clipped; within the fixed-point sums' rounding (half a step).
  EXPECT_NEAR(centre(BiasEstimatorKind::kClippedMean), 0.6e-3,
              0.5 / (1 << SortedBlocks::kFixedBits));
}

}  // namespace
}  // namespace imupos::core
