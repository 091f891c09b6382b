#include "imupos/sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "imupos/sim/scenarios.hpp"
#include "test_util.hpp"

namespace imupos::sim {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

// A trajectory that moves and turns at once: a circle while rolling about a body axis, then a
// line with ramped (constant-speed) profile while yawing about a nav axis.
Trajectory Combined() {
  Trajectory t(AttitudeFromRollPitch(0.05, 0.1));
  t.Rest(1.0);
  Segment circle;
  circle.duration_s = 4.0;
  circle.path = PathKind::kCircle;
  circle.circle_start_dir_nav = Vector3d(1.0, 1.0, 0.0);
  circle.circle_centre_dir_nav = Vector3d(0.0, 0.0, -1.0);
  circle.circle_radius_m = 0.3;
  circle.circle_turns = 1.5;
  circle.rotates = true;
  circle.rotation_axis = Vector3d(1.0, 2.0, 3.0);
  circle.rotation_angle_rad = 1.2;
  t.Add(circle);
  Segment line;
  line.path = PathKind::kLine;
  line.rotates = true;
  line.rotation_axis = Vector3d::UnitZ();
  line.rotation_axis_frame = AxisFrame::kNav;
  line.duration_s = 1.0;
  line.displacement_nav_m = Vector3d(0.2, 0.0, 0.1);
  line.path_profile = line.rotation_profile = Profile::kRampUp;
  line.rotation_angle_rad = 0.3;
  t.Add(line);
  // Ramping up over 1 s ends at twice the mean rate: 0.4 m/s along x and 0.6 rad/s, held here.
  line.path_profile = line.rotation_profile = Profile::kConstantRate;
  line.displacement_nav_m = Vector3d(0.4, 0.0, 0.2);
  line.rotation_angle_rad = 0.6;
  t.Add(line);
  line.path_profile = line.rotation_profile = Profile::kRampDown;
  line.displacement_nav_m = Vector3d(0.2, 0.0, 0.1);
  line.rotation_angle_rad = 0.3;
  t.Add(line);
  return t.Rest(1.0);
}

// Every scenario, once level and once from a tilted start, and the combined motion.
std::vector<Trajectory> AllScenarios() {
  std::vector<Trajectory> out{Combined()};
  ScenarioOptions tilted;
  tilted.roll_rad = 4.0 * kRadPerDeg;
  tilted.pitch_rad = -7.0 * kRadPerDeg;
  for (const auto& name : ScenarioNames()) {
    out.push_back(MakeScenario(name));
    out.push_back(MakeScenario(name, tilted));
  }
  return out;
}

Quaterniond Derivative(const Quaterniond& a, const Quaterniond& b, double two_h) {
  return Quaterniond((b.w() - a.w()) / two_h, (b.x() - a.x()) / two_h, (b.y() - a.y()) / two_h,
                     (b.z() - a.z()) / two_h);
}

TEST(Trajectory, VelocityAndAccelerationAreTheDerivativesOfPositionAndVelocity) {
  const double h = 1e-5;
  for (const auto& traj : AllScenarios()) {
    for (double t = h; t < traj.duration_s() - h; t += 0.01) {
      const TruthState s = traj.At(t);
      const TruthState before = traj.At(t - h);
      const TruthState after = traj.At(t + h);
      const Vector3d dp = (after.p_nav_m - before.p_nav_m) / (2 * h);
      const Vector3d dv = (after.v_nav_m_s - before.v_nav_m_s) / (2 * h);
      ASSERT_LT((s.v_nav_m_s - dp).norm(), 1e-7) << "t = " << t;
      // Jerk may jump at a segment boundary: central differences then err by about h * jump.
      ASSERT_LT((s.a_nav_m_s2 - dv).norm(), 1e-4) << "t = " << t;
    }
  }
}

TEST(Trajectory, AngularRateAndAccelerationAreTheDerivativesOfTheAttitude) {
  const double h = 1e-5;
  for (const auto& traj : AllScenarios()) {
    for (double t = h; t < traj.duration_s() - h; t += 0.01) {
      const TruthState s = traj.At(t);
      const TruthState before = traj.At(t - h);
      const TruthState after = traj.At(t + h);
      // dq/dt = 1/2 q * (0, w_body).
      const Quaterniond dq = Derivative(before.q_nav_body, after.q_nav_body, 2 * h);
      const Quaterniond w(0.0, s.w_body_rad_s.x(), s.w_body_rad_s.y(), s.w_body_rad_s.z());
      const Quaterniond expected = s.q_nav_body * w;
      ASSERT_LT((dq.coeffs() - 0.5 * expected.coeffs()).norm(), 1e-8) << "t = " << t;
      const Vector3d dw = (after.w_body_rad_s - before.w_body_rad_s) / (2 * h);
      ASSERT_LT((s.dw_body_rad_s2 - dw).norm(), 1e-4) << "t = " << t;
      ASSERT_NEAR(s.q_nav_body.norm(), 1.0, 1e-14);
    }
  }
}

TEST(Trajectory, SpecificForceIsTheAccelerationMinusGravityInBodyAxes) {
  for (const auto& traj : AllScenarios()) {
    for (double t = 0.0; t <= traj.duration_s(); t += 0.005) {
      const TruthState s = traj.At(t);
      const Vector3d f_nav = s.q_nav_body.toRotationMatrix() * s.f_body_m_s2;
      const Vector3d a = f_nav + Vector3d(0.0, 0.0, -traj.gravity_m_s2());
      ASSERT_LT((a - s.a_nav_m_s2).norm(), 1e-12) << "t = " << t;
    }
  }
}

TEST(Trajectory, StillExactlyInRestSegmentsWhereNothingMoves) {
  for (const auto& traj : AllScenarios()) {
    for (double t = 0.0; t <= traj.duration_s(); t += 0.003) {
      const TruthState s = traj.At(t);
      ASSERT_EQ(s.still, traj.segments()[s.segment].IsRest());
      ASSERT_EQ(s.still, traj.RestAt(t));
      if (s.still) {
        ASSERT_EQ(s.v_nav_m_s, Vector3d::Zero());
        ASSERT_EQ(s.a_nav_m_s2, Vector3d::Zero());
        ASSERT_EQ(s.w_body_rad_s, Vector3d::Zero());
      }
    }
  }
}

TEST(Trajectory, MotionIsContinuousAcrossSegmentBoundaries) {
  for (const auto& traj : AllScenarios()) {
    for (std::size_t i = 1; i < traj.segments().size(); ++i) {
      const double t = traj.segment_start_s(i);
      const TruthState a = traj.At(t - 1e-9);
      const TruthState b = traj.At(t);
      ASSERT_LT((a.p_nav_m - b.p_nav_m).norm(), 1e-8);
      ASSERT_LT((a.v_nav_m_s - b.v_nav_m_s).norm(), 1e-7);
      ASSERT_LT((a.a_nav_m_s2 - b.a_nav_m_s2).norm(), 1e-6);
      ASSERT_LT(test::AngleBetween(a.q_nav_body, b.q_nav_body), 1e-8);
      ASSERT_LT((a.w_body_rad_s - b.w_body_rad_s).norm(), 1e-7);
    }
  }
}

TEST(Trajectory, RotationAboutANavAxisKeepsTheRateOnThatAxis) {
  Trajectory traj(AttitudeFromRollPitch(0.1, -0.2));
  traj.Rest(1.0).Rotate(Vector3d::UnitX(), AxisFrame::kNav, 1.0, 2.0).Rest(1.0);
  for (double t = 1.01; t < 3.0; t += 0.01) {
    const TruthState s = traj.At(t);
    const Vector3d w_nav = s.q_nav_body.toRotationMatrix() * s.w_body_rad_s;
    ASSERT_GT(w_nav.x(), 0.0);
    ASSERT_NEAR(w_nav.y(), 0.0, 1e-15);
    ASSERT_NEAR(w_nav.z(), 0.0, 1e-15);
  }
  // Rotating about nav x by 1 rad turns the start attitude by exactly that.
  const Quaterniond expected =
      Quaterniond(Eigen::AngleAxisd(1.0, Vector3d::UnitX())) * AttitudeFromRollPitch(0.1, -0.2);
  EXPECT_LT(test::AngleBetween(traj.At(4.0).q_nav_body, expected), 1e-14);
}

TEST(Trajectory, RotationAboutABodyAxisKeepsTheRateOnThatBodyAxis) {
  Trajectory traj(AttitudeFromRollPitch(0.3, 0.0));
  traj.Rotate(Vector3d(0.0, 2.0, 0.0), AxisFrame::kBody, -0.5, 1.5);
  for (double t = 0.01; t < 1.5; t += 0.01) {
    const TruthState s = traj.At(t);
    ASSERT_LT(s.w_body_rad_s.y(), 0.0);
    ASSERT_EQ(s.w_body_rad_s.x(), 0.0);
    ASSERT_EQ(s.w_body_rad_s.z(), 0.0);
  }
  const Quaterniond expected =
      AttitudeFromRollPitch(0.3, 0.0) * Quaterniond(Eigen::AngleAxisd(-0.5, Vector3d::UnitY()));
  EXPECT_LT(test::AngleBetween(traj.At(1.5).q_nav_body, expected), 1e-14);
}

TEST(Trajectory, SpinRampsIntoASteadyRate) {
  Trajectory traj;
  traj.Spin(Vector3d::UnitZ(), AxisFrame::kNav, 0.2, 3.0, 1.0);
  ASSERT_EQ(traj.segments().size(), 3u);
  EXPECT_DOUBLE_EQ(traj.duration_s(), 5.0);
  EXPECT_EQ(traj.At(0.0).w_body_rad_s.z(), 0.0);
  for (double t = 1.0; t <= 4.0; t += 0.1) EXPECT_NEAR(traj.At(t).w_body_rad_s.z(), 0.2, 1e-15);
  EXPECT_NEAR(traj.At(5.0).w_body_rad_s.z(), 0.0, 1e-15);
  // Total turn: two half ramps and the steady part.
  const double yaw = 2.0 * std::atan2(traj.At(5.0).q_nav_body.z(), traj.At(5.0).q_nav_body.w());
  EXPECT_NEAR(yaw, 0.2 * (3.0 + 1.0), 1e-14);
}

TEST(Trajectory, TimesOutsideAreClampedToTheEnds) {
  Trajectory traj;
  traj.Rest(1.0).Translate(Vector3d(0.0, 0.0, 0.5), 2.0).Rest(1.0);
  EXPECT_EQ(traj.At(-5.0).p_nav_m, Vector3d::Zero());
  EXPECT_TRUE(traj.RestAt(-5.0));
  EXPECT_EQ(traj.At(100.0).p_nav_m, Vector3d(0.0, 0.0, 0.5));
  EXPECT_TRUE(traj.At(100.0).still);
  EXPECT_EQ(traj.At(100.0).segment, 2u);
}

TEST(Trajectory, AnEmptyTrajectoryIsARestAtTheStart) {
  const Trajectory traj(AttitudeFromRollPitch(0.0, 0.25), 9.81);
  EXPECT_EQ(traj.duration_s(), 0.0);
  const TruthState s = traj.At(0.0);
  EXPECT_TRUE(s.still);
  EXPECT_LT((s.f_body_m_s2 - Vector3d(-9.81 * std::sin(0.25), 0.0, 9.81 * std::cos(0.25))).norm(),
            1e-14);
}

TEST(Trajectory, InvalidSegmentsAreRejectedWithTheReason) {
  Trajectory traj;
  auto message = [&traj](const Segment& s) {
    try {
      traj.Add(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Segment s;
  s.duration_s = 0.0;
  EXPECT_NE(message(s).find("duration_s"), std::string::npos);
  s.duration_s = std::nan("");
  EXPECT_NE(message(s).find("duration_s"), std::string::npos);
  s.duration_s = 1.0;
  s.rotates = true;
  s.rotation_axis = Vector3d::Zero();
  EXPECT_NE(message(s).find("rotation_axis"), std::string::npos);
  s.rotates = false;
  s.path = PathKind::kCircle;
  s.circle_radius_m = 0.5;
  s.circle_start_dir_nav = Vector3d::UnitZ();
  s.circle_centre_dir_nav = Vector3d::UnitZ();  // parallel: no plane
  EXPECT_NE(message(s).find("circle_centre_dir_nav"), std::string::npos);
  s.circle_radius_m = -1.0;
  EXPECT_NE(message(s).find("circle_radius_m"), std::string::npos);
  EXPECT_TRUE(traj.segments().empty());
  EXPECT_THROW(Trajectory(Quaterniond::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW(Trajectory(Quaterniond(2.0, 0.0, 0.0, 0.0)), std::invalid_argument);
}

TEST(Trajectory, RollAndPitchStartAttitudeIsRyTimesRx) {
  const Quaterniond q = AttitudeFromRollPitch(0.2, -0.1);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(-0.1, Vector3d::UnitY()) * Eigen::AngleAxisd(0.2, Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((q.toRotationMatrix() - expected).norm(), 1e-15);
  // Body x projects onto nav x (no yaw), as the nav frame's definition requires.
  const Vector3d body_x_nav = q.toRotationMatrix().col(0);
  EXPECT_NEAR(body_x_nav.y(), 0.0, 1e-16);
  EXPECT_GT(body_x_nav.x(), 0.0);
}

}  // namespace
}  // namespace imupos::sim
