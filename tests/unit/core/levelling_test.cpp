#include "imupos/core/levelling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "imupos/core/attitude.hpp"

namespace imupos::core {
namespace {

using test::kG;

const Eigen::Vector3d kUp(0, 0, kG);

Eigen::Quaterniond TiltedAboutX(double angle_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()));
}

// stillness.tilt_drift_allowance_rad_s's default.
constexpr double kAllowance = 0.002;

// seconds of motion at rate_rad_s about x, in 5 ms steps: the tilt budget grows.
void Moved(Levelling& l, double seconds, double rate_rad_s) {
  for (double t = 0.0; t < seconds - 1e-9; t += 0.005) {
    l.Unlevelled(Eigen::Vector3d(rate_rad_s, 0.0, 0.0), 0.005);
  }
}

// The tilt of q against a level body's force.
double Tilt(const Eigen::Quaterniond& q) { return TiltError(q, kUp).norm(); }

TEST(Levelling, HoldsAfterAStopThenPullsWithTheBaseTimeConstant) {
  AttitudeConfig c;  // hold 0.15 s, base 0.5 s
  Levelling l(c, kAllowance);
  EXPECT_FALSE(l.Relevels(0.1));
  EXPECT_TRUE(l.Relevels(0.15));
  // Early in the rest the pull uses the base constant: dt / tau = 0.01 of the error per step.
  const Eigen::Quaterniond q = l.Relevel(TiltedAboutX(0.01), kUp, 0.005, 0.2);
  EXPECT_NEAR(Tilt(q), 0.01 * (1.0 - 0.005 / 0.5), 1e-9);
}

TEST(Levelling, ThePullSlowsAsTheRestAgesUpToTheMeasuredNoiseLimit) {
  Levelling l(AttitudeConfig{}, kAllowance);
  EXPECT_DOUBLE_EQ(l.slowest_time_constant_s(), 10.0);  // the configured maximum
  l.SetNoise(0.02, 0.001, kG);
  const double slowest = 0.02 / (kG * 0.001);  // about 2 s
  EXPECT_DOUBLE_EQ(l.slowest_time_constant_s(), slowest);
  const double dt = 0.005;
  // Levelled for 1 s: a running mean over that second.
  EXPECT_NEAR(Tilt(l.Relevel(TiltedAboutX(0.01), kUp, dt, 1.15)), 0.01 * (1.0 - dt / 1.0), 1e-9);
  // Levelled for 10 s: no slower than the noise limit.
  EXPECT_NEAR(Tilt(l.Relevel(TiltedAboutX(0.01), kUp, dt, 10.15)), 0.01 * (1.0 - dt / slowest),
              1e-9);
  l.Reset();
  EXPECT_DOUBLE_EQ(l.slowest_time_constant_s(), 10.0);
}

TEST(Levelling, ATimeConstantOfZeroLevelsAtOnce) {
  AttitudeConfig c;
  c.relevel_time_constant_s = 0.0;
  c.relevel_max_time_constant_s = 0.0;
  Levelling l(c, kAllowance);
  EXPECT_NEAR(Tilt(l.Relevel(TiltedAboutX(0.01), kUp, 0.005, 1.0)), 0.0, 1e-12);
}

TEST(Levelling, LearnsTheTiltDriftOfAMotionAtTheNextRest) {
  Levelling l(AttitudeConfig{}, kAllowance);
  EXPECT_FALSE(l.ComparisonDue(1.0));  // no rest entered yet
  // A 2 s motion at 1 rad/s (a budget of 2 x 0.002 + 0.005 x 2 = 14 mrad) ends with the gyro
  // attitude 10 mrad off about x.
  Moved(l, 2.0, 1.0);
  l.EnterRest(TiltedAboutX(0.01), 2.0);
  EXPECT_FALSE(l.ComparisonDue(0.4));
  EXPECT_TRUE(l.ComparisonDue(0.5));
  l.MarkCompared();
  EXPECT_TRUE(l.LearnTiltDrift(kUp));
  EXPECT_FALSE(l.ComparisonDue(0.6));  // once per rest
  EXPECT_NEAR(l.tilt_drift_rate_rad_s(), 0.005, 1e-12);
  // Half of the drift measured is carried: the attitude must turn by -0.01 rad about x.
  EXPECT_NEAR(l.drift_rate_nav_rad_s().x(), -0.5 * 0.005, 1e-12);
  // The next motion leaves 1 mrad/s: the measured rate moves halfway toward it.
  l.EnterRest(TiltedAboutX(0.002), 2.0);
  l.LearnTiltDrift(kUp);
  EXPECT_NEAR(l.tilt_drift_rate_rad_s(), 0.005 + 0.5 * (0.001 - 0.005), 1e-12);
  EXPECT_NEAR(l.drift_rate_nav_rad_s().x(), -0.5 * 0.005 - 0.5 * 0.001, 1e-12);
}

TEST(Levelling, AShortMotionTeachesNothingAndHeadingIsNoTilt) {
  Levelling l(AttitudeConfig{}, kAllowance);
  l.EnterRest(TiltedAboutX(0.01), 0.3);  // shorter than kMinMotionForDriftS
  l.LearnTiltDrift(kUp);
  EXPECT_EQ(l.tilt_drift_rate_rad_s(), 0.0);
  const Eigen::Quaterniond heading(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  Moved(l, 2.0, 1.0);
  l.EnterRest(heading, 2.0);
  l.LearnTiltDrift(kUp);
  EXPECT_NEAR(l.tilt_drift_rate_rad_s(), 0.0, 1e-12);
}

TEST(Levelling, WithoutLearningTheDriftIsMeasuredButNotRemoved) {
  AttitudeConfig c;
  c.learn_motion_tilt_drift = false;
  Levelling l(c, kAllowance);
  Moved(l, 2.0, 1.0);
  l.EnterRest(TiltedAboutX(0.01), 2.0);
  l.LearnTiltDrift(kUp);
  EXPECT_NEAR(l.tilt_drift_rate_rad_s(), 0.005, 1e-12);
  EXPECT_EQ(l.drift_rate_nav_rad_s(), Eigen::Vector3d::Zero());
}

TEST(Levelling, TheTiltBudgetGrowsWithTimeAndRateAndStartsOverWhenLevelled) {
  AttitudeConfig c;  // gyro_rate_error_fraction 0.005
  Levelling l(c, kAllowance);
  Moved(l, 1.0, 0.0);
  EXPECT_NEAR(l.tilt_budget_rad(), 0.002, 1e-9);
  Moved(l, 1.0, 2.0);
  EXPECT_NEAR(l.tilt_budget_rad(), 0.002 + 0.002 + 0.005 * 2.0, 1e-9);
  l.Levelled(0);
  EXPECT_EQ(l.tilt_budget_rad(), 0.0);
  EXPECT_DOUBLE_EQ(l.UnlevelledS(2'500'000'000), 2.5);
  EXPECT_EQ(l.UnlevelledS(-1), 0.0);
}

TEST(Levelling, ATiltTheGyroCannotHaveDriftedIsRefusedAndDropsWhatWasLearned) {
  Levelling l(AttitudeConfig{}, kAllowance);
  Moved(l, 2.0, 1.0);
  l.EnterRest(TiltedAboutX(0.01), 2.0);
  ASSERT_TRUE(l.LearnTiltDrift(kUp));
  ASSERT_NE(l.drift_rate_nav_rad_s(), Eigen::Vector3d::Zero());
  l.Levelled(0);
  // A stop after a second of slow motion (budget 2.5 mrad) shows 80 mrad: a false stop, or a
  // force that was no rest. Not a drift: nothing learned, the learned drift dropped, counted.
  Moved(l, 1.0, 0.1);
  l.EnterRest(TiltedAboutX(0.08), 1.0);
  const double rate_before = l.tilt_drift_rate_rad_s();
  EXPECT_FALSE(l.LearnTiltDrift(kUp));
  EXPECT_EQ(l.tilt_drift_rate_rad_s(), rate_before);
  EXPECT_EQ(l.drift_rate_nav_rad_s(), Eigen::Vector3d::Zero());
  EXPECT_EQ(l.implausible_drifts(), 1u);
  l.Reset();
  EXPECT_EQ(l.implausible_drifts(), 0u);
}

TEST(Levelling, ForgettingTheRestCancelsItsComparison) {
  Levelling l(AttitudeConfig{}, kAllowance);
  l.EnterRest(TiltedAboutX(0.01), 2.0);
  l.ForgetRest();
  EXPECT_FALSE(l.ComparisonDue(5.0));
}

}  // namespace
}  // namespace imupos::core
