#include "imupos/core/gyro_calibration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analytic.hpp"
#include "imupos/core/attitude.hpp"

namespace imupos::core {
namespace {

using test::kG;

constexpr double kDt = 0.005;
constexpr double kFraction = 0.005;  // attitude.gyro_rate_error_fraction's default
constexpr double kDriftPrior = 0.002;
constexpr double kTwo = 2.0;  // rad/s: a full turn in about 3 s

// A gyro whose measured rate is (I + K) w_true, and a device turning at w_true (body) from a
// level start: the true and the gyro attitude side by side, the calibration fed as the
// estimator feeds it (the measured rate less what was learned, the gyro attitude after the step).
struct Device {
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  Eigen::Vector3d drift_nav_rad_s = Eigen::Vector3d::Zero();  // a constant nav drift besides
  Eigen::Quaterniond truth = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond gyro = Eigen::Quaterniond::Identity();

  // seconds at w_true, the learned correction applied; returns the rest's levelling correction.
  Eigen::Vector3d Move(GyroCalibration& cal, const Eigen::Vector3d& w_true, double seconds) {
    cal.Levelled();
    for (double t = 0.0; t < seconds - 1e-9; t += kDt) {
      truth = (truth * RotationVectorToQuaternion(w_true * kDt)).normalized();
      Eigen::Vector3d w = w_true + k * w_true;
      w -= cal.rate_error() * w;
      gyro =
          (RotationVectorToQuaternion((drift_nav_rad_s + cal.drift_correction_nav_rad_s()) * kDt) *
           gyro * RotationVectorToQuaternion(w * kDt))
              .normalized();
      cal.Unlevelled(w, gyro, kDt);
    }
    cal.EnterRest();
    // At the rest the accelerometer shows the true up in body axes.
    Eigen::Vector3d e = TiltError(gyro, truth.conjugate() * Eigen::Vector3d(0, 0, kG));
    e.z() = 0.0;
    return e;
  }
  // The rest levels the gyro attitude (roll and pitch from gravity, the yaw kept).
  void Level(const Eigen::Vector3d& e) {
    gyro = (RotationVectorToQuaternion(e) * gyro).normalized();
  }
};

TEST(GyroCalibration, LearnsScaleAndMisalignmentFromTurnsAboutEachAxisAndRemovesThem) {
  GyroCalibration cal(kFraction, kDriftPrior, true);
  Device d;
  d.k << 0.004, 0.001, -0.002, -0.001, -0.003, 0.002, 0.002, -0.001, 0.003;
  const Eigen::Vector3d turns[] = {{kTwo, 0, 0}, {0, kTwo, 0}, {0, 0, kTwo}, {kTwo, kTwo, 0}};
  constexpr int kRounds = 6;
  double worst[kRounds] = {};
  for (int round = 0; round < kRounds; ++round) {
    for (const Eigen::Vector3d& w : turns) {
      const Eigen::Vector3d e = d.Move(cal, w, 3.0);
      worst[round] = std::max(worst[round], e.norm());
      cal.Learn(e, cal.drift_correction_nav_rad_s());
      d.Level(e);
    }
    std::printf("round %d: worst tilt at a rest %.2f mrad, K(0,0) %.4f K(1,1) %.4f\n", round,
                1e3 * worst[round], cal.rate_error()(0, 0), cal.rate_error()(1, 1));
  }
  // A turn of 6 rad with 0.4 % scale error tilts by about 24 mrad; the rounds of rests leave
  // less and less, as the estimate leaves the prior for the data.
  EXPECT_GT(worst[0], 0.015);
  EXPECT_LT(worst[2], 0.5 * worst[0]);
  EXPECT_LT(worst[kRounds - 1], 0.25 * worst[0]);
  EXPECT_TRUE(cal.learned());
  EXPECT_EQ(cal.rests_learned_from(), 4u * kRounds);
  // The entries the turns about x and y excite most are near the truth.
  EXPECT_NEAR(cal.rate_error()(0, 0), d.k(0, 0), 0.001);
  EXPECT_NEAR(cal.rate_error()(1, 1), d.k(1, 1), 0.001);
}

TEST(GyroCalibration, AMotionThatDoesNotTurnTeachesTheDriftAndNoRateError) {
  GyroCalibration cal(kFraction, kDriftPrior, true);
  Device d;
  d.drift_nav_rad_s = Eigen::Vector3d(0.001, -0.0005, 0.0);
  // Each 10 s rest-to-rest motion measures T d with 1 degree of model error against a prior of
  // kDriftPrior: after n of them the estimate is the drift times n w / (n w + p).
  const double w = 100.0 / (GyroCalibration::kModelErrorRad * GyroCalibration::kModelErrorRad);
  const double p = 1.0 / (kDriftPrior * kDriftPrior);
  for (int n = 1; n <= 8; ++n) {
    const Eigen::Vector3d e = d.Move(cal, Eigen::Vector3d::Zero(), 10.0);
    cal.Learn(e, cal.drift_correction_nav_rad_s());
    d.Level(e);
    const double share = n * w / (n * w + p);
    EXPECT_NEAR(cal.drift_correction_nav_rad_s().x(), -0.001 * share, 2e-6) << n;
    EXPECT_NEAR(cal.drift_correction_nav_rad_s().y(), 0.0005 * share, 2e-6) << n;
  }
  EXPECT_EQ(cal.rate_error(), Eigen::Matrix3d::Zero());
  EXPECT_EQ(cal.drift_correction_nav_rad_s().z(), 0.0);
}

TEST(GyroCalibration, AShortMotionOrLearningSwitchedOffTeachesNothingAndForgetDropsIt) {
  GyroCalibration off(kFraction, kDriftPrior, false);
  Device a;
  a.k = 0.004 * Eigen::Matrix3d::Identity();
  off.Learn(a.Move(off, Eigen::Vector3d(kTwo, 0, 0), 3.0), Eigen::Vector3d::Zero());
  EXPECT_FALSE(off.learned());
  EXPECT_FALSE(off.active());

  GyroCalibration cal(kFraction, kDriftPrior, true);
  Device b;
  b.k = 0.004 * Eigen::Matrix3d::Identity();
  cal.Learn(b.Move(cal, Eigen::Vector3d(kTwo, 0, 0), 0.3), Eigen::Vector3d::Zero());
  EXPECT_FALSE(cal.learned());  // shorter than kMinMotionS
  cal.Learn(b.Move(cal, Eigen::Vector3d(kTwo, 0, 0), 3.0), Eigen::Vector3d::Zero());
  ASSERT_TRUE(cal.learned());
  EXPECT_NE(cal.rate_error(), Eigen::Matrix3d::Zero());
  cal.Forget();
  EXPECT_FALSE(cal.learned());
  EXPECT_EQ(cal.rate_error(), Eigen::Matrix3d::Zero());
  EXPECT_EQ(cal.drift_correction_nav_rad_s(), Eigen::Vector3d::Zero());
}

TEST(GyroCalibration, OneTurnIsExplainedWithinThePriorNotBeyondIt) {
  // A single turn's two equations cannot fix nine entries: the estimate spreads over the ones it
  // excited and stays within the sensor class's bound, and it removes most of that turn's tilt.
  GyroCalibration cal(kFraction, kDriftPrior, true);
  Device d;
  d.k = 0.004 * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d e = d.Move(cal, Eigen::Vector3d(kTwo, 0, 0), 3.0);
  cal.Learn(e, Eigen::Vector3d::Zero());
  EXPECT_LT(cal.rate_error().cwiseAbs().maxCoeff(), kFraction);
  d.Level(e);
  const Eigen::Vector3d again = d.Move(cal, Eigen::Vector3d(kTwo, 0, 0), 3.0);
  EXPECT_LT(again.norm(), 0.5 * e.norm());
}

}  // namespace
}  // namespace imupos::core
