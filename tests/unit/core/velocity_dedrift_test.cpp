#include "imupos/core/velocity_dedrift.hpp"

#include <gtest/gtest.h>

namespace imupos::core {
namespace {

TEST(VelocityDedrift, RemovesThePositionErrorOfALinearlyGrowingVelocityError) {
  // A velocity error growing linearly to v_stop over 2.5 s of motion, then held for 0.3 s until
  // the stop is seen: integrate the position error it made and compare.
  const Eigen::Vector3d v_stop(0.04, -0.02, 0.01);
  constexpr double kMotion_s = 2.5, kSinceStop_s = 0.3, kDt = 1e-4;
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  for (double t = 0.5 * kDt; t < kMotion_s + kSinceStop_s; t += kDt) {
    error += (t < kMotion_s ? v_stop * (t / kMotion_s) : v_stop) * kDt;
  }
  const Eigen::Vector3d removed = VelocityDriftPositionError(v_stop, kMotion_s, kSinceStop_s);
  EXPECT_NEAR((removed - error).norm(), 0.0, 1e-6);
  EXPECT_NEAR(removed.x(), 0.04 * (1.25 + 0.3), 1e-15);
}

TEST(VelocityDedrift, NoVelocityErrorNoCorrection) {
  EXPECT_EQ(VelocityDriftPositionError(Eigen::Vector3d::Zero(), 3.0, 1.0), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace imupos::core
