#include "imupos/core/published_tilt.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"

namespace imupos::core {
namespace {

using test::kG;

const Eigen::Vector3d kUp(0, 0, kG);
constexpr double kDt = 0.0025;

// The force a level device feels, seen through a gyro attitude tilted by angle about nav x.
Eigen::Vector3d SeenTilted(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitX()) * kUp;
}

TEST(PublishedTilt, TheDriftBoundIsTheLargestOfFloorModelAndMeasurement) {
  AttitudeConfig c;
  c.gyro_rate_error_fraction = 0.01;
  c.tilt_correction_max_rate_rad_s = 1e-4;
  const PublishedTilt tilt(c);
  const Eigen::Vector3d w(0, 0, 0.5);
  EXPECT_DOUBLE_EQ(tilt.MaxTiltDriftRate(Eigen::Vector3d::Zero(), {}), 1e-4);  // the floor
  EXPECT_DOUBLE_EQ(tilt.MaxTiltDriftRate(w, {2e-5, 0.0}), 2e-5 + 0.005);       // bias + rate
  EXPECT_DOUBLE_EQ(tilt.MaxTiltDriftRate(w, {2e-5, 0.02}), 0.02);              // measured
}

TEST(PublishedTilt, TheCorrectionFollowsTheLowPassNoFasterThanTheBound) {
  PublishedTilt tilt(AttitudeConfig{});
  tilt.Restart(kUp);
  // A gyro attitude 10 mrad off, no rotation, a bias known to 1e-4 rad/s: for 1 s the
  // correction may move 0.1 mrad.
  for (int k = 0; k < 400; ++k) {
    tilt.Update(SeenTilted(0.01), Eigen::Vector3d::Zero(), kDt, kUp, {1e-4, 0.0});
  }
  EXPECT_NEAR(tilt.correction_rad().norm(), 1e-4, 1e-9);
  // Toward level: the correction turns the published attitude back about -x.
  EXPECT_LT(tilt.correction_rad().x(), 0.0);
}

TEST(PublishedTilt, WithRoomToMoveItFollowsTheLowPassedForce) {
  AttitudeConfig c;
  c.tilt_lowpass_time_constant_s = 1.0;
  PublishedTilt tilt(c);
  tilt.Restart(kUp);
  for (int k = 0; k < 4000; ++k) {  // 10 time constants
    tilt.Update(SeenTilted(0.01), Eigen::Vector3d::Zero(), kDt, kUp, {0.0, 1.0});
  }
  EXPECT_NEAR(tilt.correction_rad().x(), -0.01, 1e-6);
  // Applied to the tilted gyro attitude, the published one is level again.
  const Eigen::Quaterniond gyro(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond published = tilt.Apply(gyro);
  EXPECT_NEAR((published * kUp - kUp).norm(), 0.0, 1e-5);
}

TEST(PublishedTilt, OffItPublishesTheGyroAttitude) {
  AttitudeConfig c;
  c.tilt_lowpass_time_constant_s = 0.0;
  PublishedTilt tilt(c);
  tilt.Restart(kUp);
  tilt.Update(SeenTilted(0.01), Eigen::Vector3d::Zero(), kDt, kUp, {0.0, 1.0});
  EXPECT_EQ(tilt.correction_rad(), Eigen::Vector3d::Zero());
  const Eigen::Quaterniond gyro(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(tilt.Apply(gyro).coeffs(), gyro.coeffs());
}

TEST(PublishedTilt, BeforeAMotionStartsItPublishesTheGyroAttitude) {
  PublishedTilt tilt(AttitudeConfig{});
  const Eigen::Quaterniond gyro(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(tilt.Apply(gyro).coeffs(), gyro.coeffs());
  tilt.Restart(kUp);
  tilt.Update(SeenTilted(0.01), Eigen::Vector3d::Zero(), kDt, kUp, {0.0, 1.0});
  tilt.Reset();
  EXPECT_EQ(tilt.Apply(gyro).coeffs(), gyro.coeffs());
}

}  // namespace
}  // namespace imupos::core
