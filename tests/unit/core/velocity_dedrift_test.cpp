#include "imupos/core/velocity_dedrift.hpp"

#include <gtest/gtest.h>

namespace imupos::core {
namespace {

TEST(VelocityDedrift, RemovesThePositionErrorOfAVelocityErrorGrowingLinearlyOverTheSpan) {
  // A velocity error growing linearly to v_stop over the 2.8 s from the restart to the detected
  // stop: integrate the position error it made and compare.
  const Eigen::Vector3d v_stop(0.04, -0.02, 0.01);
  constexpr double kSpan_s = 2.8, kDt = 1e-4;
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  for (double t = 0.5 * kDt; t < kSpan_s; t += kDt) error += v_stop * (t / kSpan_s) * kDt;
  const Eigen::Vector3d removed = VelocityDriftPositionError(v_stop, kSpan_s);
  EXPECT_NEAR((removed - error).norm(), 0.0, 1e-6);
  EXPECT_NEAR(removed.x(), 0.04 * 1.4, 1e-15);
}

TEST(VelocityDedrift, NoVelocityErrorNoCorrection) {
  EXPECT_EQ(VelocityDriftPositionError(Eigen::Vector3d::Zero(), 3.0), Eigen::Vector3d::Zero());
}

TEST(VelocityDedrift, NoSpanNoCorrection) {
  EXPECT_EQ(VelocityDriftPositionError(Eigen::Vector3d(0.1, 0.2, 0.3), 0.0),
            Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace imupos::core
