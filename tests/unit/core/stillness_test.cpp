#include <gtest/gtest.h>

#include "analytic.hpp"
#include "imupos/core/stillness.hpp"

namespace imupos::core {
namespace {

using test::kG;

// Feeds samples and returns the share of them the detector called still.
double StillShare(StillnessDetector& d, const std::vector<ImuSample>& samples, double from_s,
                  double to_s) {
  std::size_t n = 0, still = 0;
  for (const auto& s : samples) {
    d.Update(s);
    const double t = NsToS(s.t_ns);
    if (t >= from_s && t <= to_s) {
      ++n;
      still += d.still() ? 1 : 0;
    }
  }
  return n ? static_cast<double>(still) / static_cast<double>(n) : 0.0;
}

TEST(StatisticalDetector, CallsANoisyRestStillOnceCalibrated) {
  StillnessConfig c;
  StillnessDetector d(c);
  test::Noise noise = test::MemsNoise();
  d.SetNoise(noise.accel_sigma_m_s2, noise.gyro_sigma_rad_s,
             (Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2).norm());
  d.SetGyroBias(noise.gyro_bias_rad_s);
  const auto samples = test::RestMoveRest(400, 10, 0, 0, Eigen::Vector3d::Zero(), noise);
  EXPECT_GT(StillShare(d, samples, 1.0, 10.0), 0.99);
}

TEST(StatisticalDetector, BootstrapLimitsAcceptARestBeforeNoiseIsKnown) {
  StillnessDetector d(StillnessConfig{});
  const auto samples = test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise());
  EXPECT_GT(StillShare(d, samples, 0.5, 3.0), 0.99);
  EXPECT_FALSE(d.calibrated());
}

TEST(StatisticalDetector, SlowSteadyRotationIsNotRest) {
  StillnessConfig c;
  StillnessDetector d(c);
  test::Noise noise = test::MemsNoise();
  d.SetNoise(noise.accel_sigma_m_s2, noise.gyro_sigma_rad_s,
             (Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2).norm());
  d.SetGyroBias(noise.gyro_bias_rad_s);
  // 1 deg/s about the vertical: gravity does not change, only the gyro shows the turn.
  const auto samples = test::RestThenSpin(400, 2, 20, 1.0 * test::kPi / 180.0, noise);
  EXPECT_LT(StillShare(d, samples, 2.2, 22.0), 0.01);
}

TEST(StatisticalDetector, AMoveIsNotRest) {
  StillnessDetector d(StillnessConfig{});
  test::Noise noise = test::MemsNoise();
  d.SetNoise(noise.accel_sigma_m_s2, noise.gyro_sigma_rad_s,
             (Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2).norm());
  d.SetGyroBias(noise.gyro_bias_rad_s);
  const auto samples = test::RestMoveRest(400, 2, 2, 2, Eigen::Vector3d(1, 0, 0), noise);
  // The middle of a 1 m / 2 s minimum-jerk move has accelerations far above the noise except
  // right at its zero crossing (t = 3 s), which the window spans.
  EXPECT_LT(StillShare(d, samples, 2.1, 3.9), 0.05);
}

TEST(PaperDetector, UsesStepMeansAgainstTheNonmovingLimit) {
  StillnessConfig c;
  c.detector = DetectorKind::kPaper;
  c.step_s = 0.5;
  StillnessDetector d(c);
  EXPECT_DOUBLE_EQ(d.threshold(), 1.5e-3);
  // Noise-free rest: consecutive step means are equal, so the test says still.
  const auto quiet = test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::Noise{});
  EXPECT_GT(StillShare(d, quiet, 1.1, 3.0), 0.99);
}

TEST(PaperDetector, RawSampleDifferencesOnARealSensorNeverSayStill) {
  // The paper's limit applied to single samples (a step of one sample) with MEMS noise.
  StillnessConfig c;
  c.detector = DetectorKind::kPaper;
  c.step_s = 1e-9;
  StillnessDetector d(c);
  const auto samples = test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise());
  EXPECT_LT(StillShare(d, samples, 0.5, 3.0), 0.01);
}

}  // namespace
}  // namespace imupos::core
