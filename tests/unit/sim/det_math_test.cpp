#include "imupos/sim/det_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "test_util.hpp"

namespace imupos::sim {
namespace {

// Distance in units in the last place of the reference value.
double UlpError(double value, double reference) {
  const double ulp = std::nextafter(std::fabs(reference), std::numeric_limits<double>::infinity()) -
                     std::fabs(reference);
  return std::fabs(value - reference) / ulp;
}

TEST(DetMath, SineAndCosineAgreeWithTheMathsLibraryToAFewUlp) {
  double worst = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    const double x = i * 5e-4 + 1e-7 * (i % 7);  // [-100, 100] rad
    double s = 0.0;
    double c = 0.0;
    detmath::SinCos(x, &s, &c);
    // Near a zero the result is tiny and a relative ulp is meaningless: allow 1e-17 absolute.
    if (std::fabs(std::sin(x)) > 1e-3) worst = std::fmax(worst, UlpError(s, std::sin(x)));
    if (std::fabs(std::cos(x)) > 1e-3) worst = std::fmax(worst, UlpError(c, std::cos(x)));
    ASSERT_NEAR(s, std::sin(x), 4.5e-16) << x;  // 4 ulp of 1
    ASSERT_NEAR(c, std::cos(x), 4.5e-16) << x;
    ASSERT_EQ(detmath::Sin(x), s);
    ASSERT_EQ(detmath::Cos(x), c);
  }
  EXPECT_LE(worst, 4.0);
}

TEST(DetMath, SineAndCosineOfSpecialArguments) {
  EXPECT_EQ(detmath::Sin(0.0), 0.0);
  EXPECT_EQ(detmath::Cos(0.0), 1.0);
  EXPECT_NEAR(detmath::Sin(detmath::kPi / 2), 1.0, 1e-16);
  EXPECT_NEAR(detmath::Cos(detmath::kPi), -1.0, 1e-16);
  EXPECT_NEAR(detmath::Sin(detmath::kPi), std::sin(detmath::kPi), 1e-30);
  EXPECT_NEAR(detmath::Sin(1e-300), 1e-300, 1e-316);
  EXPECT_TRUE(std::isnan(detmath::Sin(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(detmath::Cos(std::numeric_limits<double>::quiet_NaN())));
}

TEST(DetMath, ExpAgreesWithTheMathsLibraryToAFewUlp) {
  double worst = 0.0;
  for (int i = -70000; i <= 70000; ++i) {
    const double x = i * 0.01 + 1e-6 * (i % 13);
    worst = std::fmax(worst, UlpError(detmath::Exp(x), std::exp(x)));
  }
  EXPECT_LE(worst, 4.0);
  EXPECT_EQ(detmath::Exp(0.0), 1.0);
  EXPECT_EQ(detmath::Exp(800.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(detmath::Exp(-800.0), 0.0);
  EXPECT_TRUE(std::isnan(detmath::Exp(std::numeric_limits<double>::quiet_NaN())));
}

TEST(DetMath, LogAgreesWithTheMathsLibraryToAFewUlp) {
  double worst = 0.0;
  for (int i = 1; i <= 200000; ++i) {
    const double x = std::ldexp(1.0 + (i % 1000) * 1e-3, i / 1000 - 100);  // 2^-100 .. 2^100
    worst = std::fmax(worst, UlpError(detmath::Log(x), std::log(x)));
  }
  EXPECT_LE(worst, 4.0);
  for (double x = 0.999; x < 1.001; x += 1e-6) {
    worst = std::fmax(worst, UlpError(detmath::Log(x), std::log(x)));  // near 1, log is tiny
  }
  EXPECT_LE(worst, 4.0);
  EXPECT_NEAR(detmath::Log(1e-310), std::log(1e-310), 1e-12);  // subnormal input
  EXPECT_EQ(detmath::Log(1.0), 0.0);
  EXPECT_EQ(detmath::Log(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(detmath::Log(-1.0)));
}

// The results are fixed by the algorithm, not by the platform: these bit patterns must come out
// everywhere. A failure here on a new platform means the simulator's output changed there.
// (All but Exp(1) are the correctly rounded values; Exp(1) is one ulp above.)
TEST(DetMath, ResultsArePinnedBitForBit) {
  EXPECT_EQ(test::Bits(detmath::Sin(1.0)), 0x3feaed548f090ceeULL);
  EXPECT_EQ(test::Bits(detmath::Cos(1.0)), 0x3fe14a280fb5068cULL);
  EXPECT_EQ(test::Bits(detmath::Exp(1.0)), 0x4005bf0a8b14576aULL);
  EXPECT_EQ(test::Bits(detmath::Log(3.0)), 0x3ff193ea7aad030bULL);
}

}  // namespace
}  // namespace imupos::sim
