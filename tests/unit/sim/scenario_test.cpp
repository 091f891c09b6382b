#include "imupos/sim/scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "test_util.hpp"

namespace imupos::sim {
namespace {

using Eigen::Vector3d;

TEST(Scenarios, TheSevenNamedScenariosExist) {
  const std::vector<std::string> expected = {
      "still",           "forward_1m",       "forward_back_1m", "diagonal_return_1m",
      "vertical_circle", "angular_vertical", "slow_rotation"};
  EXPECT_EQ(ScenarioNames(), expected);
  for (const auto& name : expected) {
    EXPECT_TRUE(IsScenario(name));
    EXPECT_FALSE(ScenarioDescription(name).empty());
  }
  EXPECT_FALSE(IsScenario("forward_2m"));
  EXPECT_TRUE(ScenarioDescription("forward_2m").empty());
}

TEST(Scenarios, UnknownNameIsRejectedListingTheKnownOnes) {
  try {
    MakeScenario("circle");
    FAIL() << "accepted an unknown scenario";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertical_circle"), std::string::npos);
  }
}

TEST(Scenarios, InvalidOptionsAreAllListedInOneMessage) {
  ScenarioOptions o;
  o.rest_before_s = 1.0;
  o.leg_duration_s = -2.0;
  const std::string problems = ValidateScenarioOptions(o);
  EXPECT_NE(problems.find("rest_before_s = 1"), std::string::npos);
  EXPECT_NE(problems.find("leg_duration_s = -2"), std::string::npos);
  EXPECT_THROW(MakeScenario("forward_1m", o), std::invalid_argument);
  EXPECT_EQ(ValidateScenarioOptions(ScenarioOptions{}), "");
}

TEST(Scenarios, EveryScenarioStartsAndEndsWithARestOfAtLeastThreeSeconds) {
  for (const auto& name : ScenarioNames()) {
    const Trajectory t = MakeScenario(name);
    ASSERT_FALSE(t.segments().empty());
    EXPECT_TRUE(t.segments().front().IsRest()) << name;
    EXPECT_TRUE(t.segments().back().IsRest()) << name;
    EXPECT_GE(t.segments().front().duration_s, 3.0) << name;
    EXPECT_GE(t.segments().back().duration_s, 3.0) << name;
    EXPECT_TRUE(t.At(0.0).still) << name;
    EXPECT_TRUE(t.At(t.duration_s()).still) << name;
    EXPECT_EQ(t.At(t.duration_s()).v_nav_m_s, Vector3d::Zero()) << name;
    EXPECT_EQ(t.At(t.duration_s()).w_body_rad_s, Vector3d::Zero()) << name;
    std::size_t moving = 0;
    for (const auto& segment : t.segments()) moving += !segment.IsRest();
    EXPECT_EQ(moving == 0, name == "still") << name;
  }
}

// Largest |p . direction| and the largest speed and acceleration over a trajectory.
struct Extent {
  double max_along = 0.0;
  double max_speed = 0.0;
  double max_accel = 0.0;
  Vector3d max_abs = Vector3d::Zero();
};
Extent Measure(const Trajectory& t, const Vector3d& direction) {
  Extent e;
  for (double s = 0.0; s <= t.duration_s(); s += 0.001) {
    const TruthState x = t.At(s);
    e.max_along = std::max(e.max_along, x.p_nav_m.dot(direction));
    e.max_speed = std::max(e.max_speed, x.v_nav_m_s.norm());
    e.max_accel = std::max(e.max_accel, x.a_nav_m_s2.norm());
    e.max_abs = e.max_abs.cwiseMax(x.p_nav_m.cwiseAbs());
  }
  return e;
}

TEST(Scenarios, ForwardOneMetreEndsOneMetreAheadAtRest) {
  const Trajectory t = MakeScenario("forward_1m");
  const TruthState end = t.At(t.duration_s());
  EXPECT_LT((end.p_nav_m - Vector3d(1.0, 0.0, 0.0)).norm(), 1e-15);
  const Extent e = Measure(t, Vector3d::UnitX());
  EXPECT_EQ(e.max_abs.y(), 0.0);
  EXPECT_EQ(e.max_abs.z(), 0.0);
  // A hand move: 1 m in 3 s peaks at 1.875 / 3 m/s and 5.77 / 9 m/s^2 (minimum jerk).
  EXPECT_NEAR(e.max_speed, 0.625, 1e-6);
  EXPECT_NEAR(e.max_accel, 10.0 / std::sqrt(3.0) / 9.0, 1e-4);
}

TEST(Scenarios, ForwardAndBackReachesOneMetreAndReturnsToTheStart) {
  const Trajectory t = MakeScenario("forward_back_1m");
  EXPECT_LT(t.At(t.duration_s()).p_nav_m.norm(), 1e-15);
  const Extent e = Measure(t, Vector3d::UnitX());
  EXPECT_NEAR(e.max_along, 1.0, 1e-15);
  // The pause at the far end is a rest at exactly 1 m.
  const TruthState far = t.At(5.0 + 3.0 + 0.5);
  EXPECT_TRUE(far.still);
  EXPECT_LT((far.p_nav_m - Vector3d(1.0, 0.0, 0.0)).norm(), 1e-15);
}

TEST(Scenarios, DiagonalGoesOneMetreForwardRightAndReturns) {
  const Trajectory t = MakeScenario("diagonal_return_1m");
  EXPECT_LT(t.At(t.duration_s()).p_nav_m.norm(), 1e-15);
  const Vector3d diagonal = Vector3d(1.0, -1.0, 0.0).normalized();  // forward and right
  const TruthState far = t.At(5.0 + 3.0 + 0.5);
  EXPECT_TRUE(far.still);
  EXPECT_NEAR(far.p_nav_m.norm(), 1.0, 1e-15);
  EXPECT_NEAR(far.p_nav_m.dot(diagonal), 1.0, 1e-15);
  EXPECT_EQ(Measure(t, diagonal).max_abs.z(), 0.0);
}

TEST(Scenarios, VerticalCircleStaysInTheRightUpPlaneAndCloses) {
  const Trajectory t = MakeScenario("vertical_circle");
  const TruthState end = t.At(t.duration_s());
  EXPECT_LT(end.p_nav_m.norm(), 1e-15);
  const Extent e = Measure(t, Vector3d::UnitZ());
  EXPECT_EQ(e.max_abs.x(), 0.0);          // never forward or back
  EXPECT_NEAR(e.max_along, 1.0, 1e-6);    // the top is one diameter up
  EXPECT_NEAR(e.max_abs.y(), 0.5, 1e-6);  // half a diameter to each side
  // It starts to the right (-y), and the attitude never changes.
  EXPECT_LT(t.At(5.1).p_nav_m.y(), 0.0);
  for (double s = 0.0; s <= t.duration_s(); s += 0.01) {
    ASSERT_EQ(t.At(s).q_nav_body.coeffs(), Eigen::Quaterniond::Identity().coeffs());
    ASSERT_NEAR((t.At(s).p_nav_m - Vector3d(0.0, 0.0, 0.5)).norm(), 0.5, 1e-12);  // on the circle
  }
}

TEST(Scenarios, AngularVerticalRollsToPlusAndMinusTiltAboutForwardAndBack) {
  const Trajectory t = MakeScenario("angular_vertical");
  double max_roll = 0.0;
  double min_roll = 0.0;
  for (double s = 0.0; s <= t.duration_s(); s += 0.005) {
    const TruthState x = t.At(s);
    ASSERT_EQ(x.p_nav_m, Vector3d::Zero());
    ASSERT_EQ(x.w_body_rad_s.y(), 0.0);
    ASSERT_EQ(x.w_body_rad_s.z(), 0.0);
    const double roll = 2.0 * std::atan2(x.q_nav_body.x(), x.q_nav_body.w());
    max_roll = std::max(max_roll, roll);
    min_roll = std::min(min_roll, roll);
  }
  EXPECT_NEAR(max_roll, 45.0 * kRadPerDeg, 1e-12);
  EXPECT_NEAR(min_roll, -45.0 * kRadPerDeg, 1e-12);
  EXPECT_LT(test::AngleBetween(t.At(t.duration_s()).q_nav_body, Eigen::Quaterniond::Identity()),
            1e-14);
}

TEST(Scenarios, SlowRotationTurnsSteadilyWhileTheAccelerometerSeesOnlyGravity) {
  const Trajectory t = MakeScenario("slow_rotation");
  // 5 s rest, 1 s ramp, 20 s steady at 2 deg/s, 1 s ramp, 5 s rest.
  EXPECT_DOUBLE_EQ(t.duration_s(), 32.0);
  for (double s = 6.0; s <= 26.0; s += 0.1) {
    const TruthState x = t.At(s);
    ASSERT_FALSE(x.still);
    ASSERT_NEAR(x.w_body_rad_s.z(), 2.0 * kRadPerDeg, 1e-16);
    ASSERT_EQ(x.f_body_m_s2, Vector3d(0.0, 0.0, kStandardGravity_m_s2));
  }
  const Eigen::Quaterniond end = t.At(t.duration_s()).q_nav_body;
  EXPECT_NEAR(2.0 * std::atan2(end.z(), end.w()), 21.0 * 2.0 * kRadPerDeg, 1e-13);
}

TEST(Scenarios, ATiltedStartIsHeldThroughoutTheRests) {
  ScenarioOptions o;
  o.roll_rad = 5.0 * kRadPerDeg;
  o.pitch_rad = -3.0 * kRadPerDeg;
  o.gravity_m_s2 = 9.81;
  const Trajectory t = MakeScenario("forward_1m", o);
  const TruthState s = t.At(1.0);
  const Vector3d f_expected =
      AttitudeFromRollPitch(o.roll_rad, o.pitch_rad).toRotationMatrix().transpose() *
      Vector3d(0.0, 0.0, 9.81);
  EXPECT_LT((s.f_body_m_s2 - f_expected).norm(), 1e-14);
  EXPECT_LT(test::AngleBetween(t.At(t.duration_s()).q_nav_body, s.q_nav_body), 1e-15);
  EXPECT_LT((t.At(t.duration_s()).p_nav_m - Vector3d::UnitX()).norm(), 1e-15);
}

TEST(Scenarios, OptionsChangeDurations) {
  ScenarioOptions o;
  o.rest_before_s = 3.0;
  o.rest_after_s = 4.0;
  o.leg_duration_s = 2.0;
  o.pause_s = 0.0;
  const Trajectory t = MakeScenario("forward_back_1m", o);
  EXPECT_DOUBLE_EQ(t.duration_s(), 3.0 + 2.0 + 2.0 + 4.0);
  EXPECT_EQ(t.segments().size(), 4u);  // no pause segment
}

}  // namespace
}  // namespace imupos::sim
