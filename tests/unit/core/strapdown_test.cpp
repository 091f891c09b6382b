#include "imupos/core/strapdown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analytic.hpp"

namespace imupos::core {
namespace {

using test::kG;

constexpr double kRateHz = 400.0;
constexpr double kDt = 1.0 / kRateHz;

ImuSample At(int k, const Eigen::Vector3d& accel, const Eigen::Vector3d& gyro) {
  ImuSample s;
  s.t_ns = static_cast<std::int64_t>(std::llround(k * kDt * 1e9));
  s.accel_m_s2 = accel;
  s.gyro_rad_s = gyro;
  return s;
}

StrapdownModel LevelModel() {
  StrapdownModel m;
  m.reference_force_nav_m_s2 = Eigen::Vector3d(0, 0, kG);
  return m;
}

double Yaw(const Eigen::Quaterniond& q) { return 2.0 * std::atan2(q.z(), q.w()); }

TEST(Strapdown, HistoryHoldsTheLagAndTheMarginAtTheHighestRate) {
  EXPECT_EQ(Strapdown::HistoryCapacity(0.1, 0.025), 504u);  // 0.125 s at 4 kHz, and 4 spare
}

TEST(Strapdown, AtRestTheAttitudeFollowsTheGyroLessItsBiasAndPositionHolds) {
  Strapdown sd(16);
  sd.Reset();
  const Eigen::Vector3d bias(0.01, -0.02, 0.03);
  for (int k = 0; k <= 400; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(0, 0, 0.5) + bias);
    sd.BeginSample(s);
    if (k > 0) sd.HoldStill(s, kDt, bias);
    sd.EndSample(s, k > 0 ? kDt : 0.0);
  }
  EXPECT_NEAR(Yaw(sd.attitude()), 0.5, 1e-9);  // 0.5 rad/s for 1 s
  EXPECT_EQ(sd.position(), Eigen::Vector3d::Zero());
  EXPECT_EQ(sd.velocity(), Eigen::Vector3d::Zero());
}

TEST(Strapdown, IntegratesAConstantAccelerationTwice) {
  Strapdown sd(16);
  sd.Reset();
  constexpr double kA = 0.2;
  constexpr int kSteps = 400;  // 1 s
  for (int k = 0; k <= kSteps; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(kA, 0, kG), Eigen::Vector3d::Zero());
    sd.BeginSample(s);
    if (k > 0) sd.Integrate(s, kDt, LevelModel());
    sd.EndSample(s, kDt);
  }
  // From a stop the first step averages the acceleration with zero: half a step late.
  const double t = kSteps * kDt - 0.5 * kDt;
  EXPECT_NEAR(sd.velocity().x(), kA * t, 1e-12);
  EXPECT_NEAR(sd.position().x(), 0.5 * kA * t * t, 1e-6);
  EXPECT_NEAR(sd.velocity().z(), 0.0, 1e-12);
}

TEST(Strapdown, AMovingStepRemovesTheLearnedTiltDriftAndReportsWhatItMeasured) {
  Strapdown sd(16);
  sd.Reset();
  StrapdownModel m = LevelModel();
  m.drift_rate_nav_rad_s = Eigen::Vector3d(1e-3, 0, 0);
  StrapdownStep step{};
  for (int k = 0; k <= 400; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(0, 0, 0.1));
    sd.BeginSample(s);
    if (k > 0) step = sd.Integrate(s, kDt, m);
    sd.EndSample(s, kDt);
  }
  // The learned drift turns the attitude about nav x at 1 mrad/s: after 1 s it is 1 mrad from
  // level (the rate about body z is yaw only).
  const Eigen::Vector3d up_body = sd.attitude().conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(up_body.head<2>().norm()), 1e-3, 1e-6);
  EXPECT_EQ(step.w_body_rad_s, Eigen::Vector3d(0, 0, 0.1));
  EXPECT_EQ(step.f_nav_m_s2, sd.attitude() * Eigen::Vector3d(0, 0, kG));
}

TEST(Strapdown, AlignLevelsTheFirstTimeAndThenCorrectsOnlyTheTilt) {
  Strapdown sd(16);
  sd.Reset();
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d f_body = tilt.conjugate() * Eigen::Vector3d(0, 0, kG);
  sd.Align(f_body, true);
  EXPECT_NEAR((sd.attitude() * f_body - Eigen::Vector3d(0, 0, kG)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Yaw(sd.attitude()), 0.0, 1e-12);
  // A heading of 1 rad with a tilt error: realigning keeps the heading.
  const Eigen::Quaterniond headed(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()));
  sd.SetAttitude(headed);
  sd.Align(Eigen::Vector3d(0, 0, kG), false);
  EXPECT_NEAR((sd.attitude() * Eigen::Vector3d(0, 0, kG) - Eigen::Vector3d(0, 0, kG)).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(Yaw(sd.attitude()), 1.0, 2e-3);
}

TEST(Strapdown, RewindReturnsToTheAttitudeBeforeTheFirstSampleAfterTheRestart) {
  Strapdown sd(64);
  sd.Reset();
  std::vector<Eigen::Quaterniond> before;
  for (int k = 0; k < 40; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d(0, 0, 1.0));
    sd.BeginSample(s);
    before.push_back(sd.attitude());
    sd.HoldStill(s, kDt, Eigen::Vector3d::Zero());
    sd.EndSample(s, kDt);
  }
  const std::size_t first =
      sd.Rewind(At(25, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).t_ns);
  EXPECT_EQ(first, 26u);
  EXPECT_EQ(sd.attitude().coeffs(), before[26].coeffs());
  // A restart before every recorded sample goes back to the first.
  EXPECT_EQ(sd.Rewind(-1), 0u);
  EXPECT_EQ(sd.attitude().coeffs(), before[0].coeffs());
}

TEST(Strapdown, AlignmentHoldsForTheRecordedSamples) {
  Strapdown sd(64);
  sd.Reset();
  for (int k = 0; k < 10; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(0, 0, kG), Eigen::Vector3d::Zero());
    sd.BeginSample(s);
    sd.EndSample(s, kDt);
  }
  const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  sd.Align(tilt.conjugate() * Eigen::Vector3d(0, 0, kG), true);
  const Eigen::Quaterniond aligned = sd.attitude();
  sd.SetAttitude(Eigen::Quaterniond::Identity());
  sd.Rewind(-1);
  EXPECT_EQ(sd.attitude().coeffs(), aligned.coeffs());
}

TEST(Strapdown, ReintegrationEqualsIntegratingTheSamplesAsTheyCame) {
  // A: integrates live from sample 0 (a step of dt 0 there sets its acceleration). B: only
  // records, then is rewound to sample 0 and integrates the record again.
  std::vector<ImuSample> samples;
  for (int k = 0; k < 50; ++k) {
    samples.push_back(At(k, Eigen::Vector3d(0.3 * std::sin(0.2 * k), 0.1, kG + 0.01 * k),
                         Eigen::Vector3d(0.01 * k, -0.02, 0.05)));
  }
  const StrapdownModel m = LevelModel();
  Strapdown a(64), b(64);
  a.Reset();
  b.Reset();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double dt = k == 0 ? 0.0 : kDt;
    a.BeginSample(samples[k]);
    a.Integrate(samples[k], dt, m);
    a.EndSample(samples[k], dt);
    b.BeginSample(samples[k]);
    b.EndSample(samples[k], dt);
  }
  int steps = 0;
  b.Reintegrate(b.Rewind(samples[0].t_ns), m, [&steps](const StrapdownStep&, double dt_s) {
    EXPECT_EQ(dt_s, kDt);
    ++steps;
  });
  EXPECT_EQ(steps, 49);
  EXPECT_EQ(b.position(), a.position());
  EXPECT_EQ(b.velocity(), a.velocity());
  EXPECT_EQ(b.attitude().coeffs(), a.attitude().coeffs());
}

TEST(Strapdown, AGapLosesTheMotionButKeepsAttitudeAndPosition) {
  Strapdown sd(16);
  sd.Reset();
  for (int k = 0; k <= 40; ++k) {
    const ImuSample s = At(k, Eigen::Vector3d(1.0, 0, kG), Eigen::Vector3d(0, 0, 0.2));
    sd.BeginSample(s);
    if (k > 0) sd.Integrate(s, kDt, LevelModel());
    sd.EndSample(s, kDt);
  }
  const Eigen::Vector3d p = sd.position();
  const Eigen::Quaterniond q = sd.attitude();
  sd.ForgetMotion();
  EXPECT_EQ(sd.velocity(), Eigen::Vector3d::Zero());
  EXPECT_EQ(sd.history_size(), 0u);
  EXPECT_EQ(sd.position(), p);
  EXPECT_EQ(sd.attitude().coeffs(), q.coeffs());
  sd.RemovePositionError(p);
  EXPECT_EQ(sd.position(), Eigen::Vector3d::Zero());
  sd.Reset();
  EXPECT_EQ(sd.attitude().coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

}  // namespace
}  // namespace imupos::core
