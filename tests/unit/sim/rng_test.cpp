#include "imupos/sim/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace imupos::sim {
namespace {

// Reference outputs of splitmix64 from state 0 (as published with the algorithm).
TEST(Rng, SplitMix64MatchesItsReferenceOutputs) {
  std::uint64_t state = 0;
  EXPECT_EQ(SplitMix64(&state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(SplitMix64(&state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(SplitMix64(&state), 0x06c45d188009454fULL);
  EXPECT_EQ(SplitMix64(&state), 0xf88bb8a8724c81ecULL);
}

// Reference outputs of xoshiro256** from the state {1, 2, 3, 4}.
TEST(Rng, Xoshiro256StarStarMatchesItsReferenceOutputs) {
  Rng rng = Rng::FromState({1, 2, 3, 4});
  EXPECT_EQ(rng.NextU64(), 11520ULL);
  EXPECT_EQ(rng.NextU64(), 0ULL);
  EXPECT_EQ(rng.NextU64(), 1509978240ULL);
  EXPECT_EQ(rng.NextU64(), 1215971899390074240ULL);
  EXPECT_EQ(rng.NextU64(), 1216172134540287360ULL);
  EXPECT_EQ(rng.NextU64(), 607988272756665600ULL);
}

TEST(Rng, SameSeedAndStreamGiveTheSameSequence) {
  Rng a(42, 3);
  Rng b(42, 3);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.NextU64(), b.NextU64());
    ASSERT_EQ(a.Gaussian(), b.Gaussian());
  }
}

TEST(Rng, DifferentSeedsOrStreamsGiveDifferentSequences) {
  Rng base(42, 0);
  Rng other_seed(43, 0);
  Rng other_stream(42, 1);
  int same_seed_hits = 0;
  int same_stream_hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t v = base.NextU64();
    same_seed_hits += v == other_seed.NextU64();
    same_stream_hits += v == other_stream.NextU64();
  }
  EXPECT_EQ(same_seed_hits, 0);
  EXPECT_EQ(same_stream_hits, 0);
}

TEST(Rng, UniformStaysInItsInterval) {
  Rng rng(7);
  double lo = 1.0;
  double hi = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::fmin(lo, u);
    hi = std::fmax(hi, u);
    const double s = rng.UniformSymmetric(0.25);
    ASSERT_GE(s, -0.25);
    ASSERT_LT(s, 0.25);
  }
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1.0 - 1e-3);
}

TEST(Rng, GaussianHasZeroMeanUnitVarianceAndNormalTails) {
  Rng rng(2024);
  const int n = 400000;
  double sum = 0.0;
  double sum2 = 0.0;
  double sum4 = 0.0;
  int beyond_2_sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Gaussian();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    beyond_2_sigma += std::fabs(x) > 2.0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);                                     // kurtosis of a normal
  EXPECT_NEAR(static_cast<double>(beyond_2_sigma) / n, 0.0455, 0.002);  // P(|x| > 2)
}

}  // namespace
}  // namespace imupos::sim
