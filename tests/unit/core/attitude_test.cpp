#include <gtest/gtest.h>

#include <cmath>

#include "imupos/core/attitude.hpp"

namespace imupos::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Attitude, LevelFromGravityPutsMeasuredUpOnNavZWithZeroYaw) {
  // Body tilted: roll 10 deg, pitch -5 deg, some yaw (which alignment must not recover).
  const Eigen::Quaterniond truth = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                   Eigen::AngleAxisd(-5 * kPi / 180, Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(10 * kPi / 180, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d f_body = truth.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  const Eigen::Quaterniond q = LevelFromGravity(f_body);
  EXPECT_NEAR(((q * f_body).normalized() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  const Eigen::Vector3d x_nav = q * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_nav.y(), 0.0, 1e-12);  // body x projects onto nav x: yaw 0
  EXPECT_GT(x_nav.x(), 0.0);
}

TEST(Attitude, QuaternionPropagationMatchesAnExactRotation) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d w(0.3, -0.2, 1.1);
  for (int i = 0; i < 1000; ++i) q = PropagateBodyRate(q, w, 0.001);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(w.norm(), w.normalized()));
  EXPECT_NEAR(q.angularDistance(expected), 0.0, 1e-10);
}

// The small-angle series (up to 0.1 rad) and sin/cos above it: both the rotation of the vector,
// unit length, to the last bits of a double, on each side of the switch.
TEST(Attitude, RotationVectorsGiveTheirExactRotationOnEachSideOfTheSeriesLimit) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (const double angle :
       {0.0, 1e-300, 1e-12, 1e-6, 1e-3, 0.01, 0.0999999, 0.1, 0.1000001, 0.5, 3.0}) {
    const Eigen::Quaterniond q = RotationVectorToQuaternion(angle * axis);
    const Eigen::Quaterniond exact(std::cos(0.5 * angle), std::sin(0.5 * angle) * axis.x(),
                                   std::sin(0.5 * angle) * axis.y(),
                                   std::sin(0.5 * angle) * axis.z());
    EXPECT_NEAR(q.w(), exact.w(), 4e-16) << angle;
    EXPECT_NEAR((q.vec() - exact.vec()).norm(), 0.0, 4e-16) << angle;
    EXPECT_NEAR(q.norm(), 1.0, 4e-16) << angle;
  }
}

// atan2(s, c) / s and 2 asin(x) by their series below 0.05 and by libm above: the same angles,
// to the last bits of a double, on each side of the switch and at its ends.
TEST(Attitude, SmallAngleSeriesGiveTheExactAngleOnEachSideOfTheirLimit) {
  for (const double angle : {1e-300, 1e-12, 1e-6, 1e-3, 0.02, 0.049958, 0.0499584, 0.04995839,
                             0.0499584, 0.05, 0.0500001, 0.2, 1.5, 3.0}) {
    const double s = std::sin(angle), c = std::cos(angle);
    for (const double scale : {1.0, 9.81, 1e-3}) {  // unnormalised s and c have the same angle
      const double ss = scale * s, cc = scale * c;
      const double exact = std::atan2(ss, cc) / ss;
      EXPECT_NEAR(AngleOverSine(ss * ss, cc), exact, 4e-16 * exact) << angle << " " << scale;
    }
  }
  EXPECT_NEAR(AngleOverSine(0.0, 2.0), 0.5, 1e-16);
  EXPECT_NEAR(AngleOverSine(1.0, -1.0), 0.75 * kPi, 4e-16);  // beyond a right angle: libm
  for (const double half : {0.0, 1e-300, 1e-9, 1e-4, 0.03, 0.0499999, 0.05, 0.0500001, 0.4, 0.9}) {
    const double x = std::sin(half);
    EXPECT_NEAR(HalfChordToAngle(x), 2.0 * std::asin(x), 4e-16 * std::max(half, 1e-300)) << half;
  }
  EXPECT_EQ(HalfChordToAngle(1.0 + 1e-12), kPi);  // a rounding above 1 is a half turn
}

// Near unit length by the Newton step, farther by the division: unit length either way, and
// the direction kept.
TEST(Attitude, RenormalisingGivesAUnitQuaternionOfTheSameDirection) {
  const Eigen::Vector4d dir = Eigen::Vector4d(0.7, -0.1, 0.3, 0.64).normalized();
  for (const double stretch :
       {1.0, 1.0 + 1e-16, 1.0 - 3e-16, 1.0 + 4e-9, 1.0 - 4e-9, 1.0 + 1e-8, 1.0 + 1e-3, 0.5, 7.0}) {
    const Eigen::Quaterniond q(Eigen::Vector4d(stretch * dir));
    const Eigen::Quaterniond u = RenormalizedNearUnit(q);
    EXPECT_NEAR(u.norm(), 1.0, 3e-16) << stretch;
    EXPECT_NEAR((u.coeffs() - dir).norm(), 0.0, 4e-16) << stretch;
  }
}

TEST(Attitude, LargeRotationsAreNotSmallAngleIntegrated) {
  // Half a turn about x then half about y is not a turn about (x+y): a single-integrated
  // angle vector would say so.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 500; ++i) q = PropagateBodyRate(q, Eigen::Vector3d(kPi, 0, 0), 0.001);
  for (int i = 0; i < 500; ++i) q = PropagateBodyRate(q, Eigen::Vector3d(0, kPi, 0), 0.001);
  const Eigen::Quaterniond expected = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()) *
                                      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY());
  EXPECT_NEAR(q.angularDistance(expected), 0.0, 1e-9);
}

TEST(Attitude, TiltErrorIsTheRotationThatLevelsTheMeasuredUp) {
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 1, 0).normalized()));
  const Eigen::Vector3d f_body(0, 0, 9.81);
  const Eigen::Vector3d e = TiltError(tilted, f_body);
  EXPECT_NEAR(e.norm(), 0.02, 1e-12);
  const Eigen::Quaterniond fixed = RotationVectorToQuaternion(e) * tilted;
  EXPECT_NEAR(((fixed * f_body).normalized() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace imupos::core
