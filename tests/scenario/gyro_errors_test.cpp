// attitude.motion_tilt_model gyro_errors against drift on a consumer gyro whose scale factor and
// axis misalignment are off within the class the configuration assumes (gyro_rate_error_fraction
// 0.5 %: the BMI model's white noise with scale factors of +-0.4 % and misalignment of +-2 mrad;
// a larger error leaves tilts beyond the budget, which are refused as no drift): a device
// that turns a full circle about one horizontal axis, rests, turns about the other, and does it
// again. What the rests after the first two turns measure tells the rate errors; during the last
// two the gyro_errors model removes them and the published tilt stays nearer the truth. Neither
// triad has a bias, so that the tilt against the truth is the gyro's rate errors' alone (an
// accelerometer bias would tilt every rest's level by its own angle).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "imupos/core/estimator.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/sim/sim.hpp"

namespace imupos {
namespace {

constexpr double kTwoPi = 6.283185307179586;

sim::Trajectory TurnsWithRests() {
  sim::Trajectory t;
  t.Rest(5.0);
  for (int round = 0; round < 2; ++round) {
    t.Rotate(Eigen::Vector3d::UnitX(), sim::AxisFrame::kBody, kTwoPi, 3.0).Rest(3.0);
    t.Rotate(Eigen::Vector3d::UnitY(), sim::AxisFrame::kBody, kTwoPi, 3.0).Rest(3.0);
  }
  return t.Rest(2.0);
}

sim::SensorModel GyroWithRateErrors() {
  sim::SensorModel m = sim::WhiteNoiseOnly(sim::BmiModel());
  m.gyro_scale_factor = 0.004;
  m.gyro_misalignment_rad = 0.002;
  return m;
}

// RMS tilt of the published attitude against the truth over the moving samples after t_from_s.
double TiltRmsDeg(const core::EstimatorConfig& config, std::uint64_t seed, double t_from_s) {
  const sim::Trajectory trajectory = TurnsWithRests();
  const sim::SimulatedRun run = sim::Simulate(trajectory, GyroWithRateErrors(), seed);
  core::DeviceEstimator estimator(config);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    if (!estimator.Step(run.samples[i]).accepted()) continue;
    const double t_s = static_cast<double>(run.samples[i].t_ns) * 1e-9;
    if (!estimator.pose().valid || t_s < t_from_s || trajectory.RestAt(t_s)) continue;
    const double tilt = eval::TiltDeg(estimator.pose().q_nav_body, run.truth[i].q_nav_body);
    sum += tilt * tilt;
    ++n;
  }
  EXPECT_GT(n, 0u);
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

TEST(GyroErrorsModel, LearnsAScaledAndMisalignedGyroAtItsRestsAndKeepsTheLaterTurnsLevel) {
  core::EstimatorConfig none;
  none.attitude.learn_motion_tilt_drift = false;
  core::EstimatorConfig drift;
  core::EstimatorConfig gyro_errors;
  gyro_errors.attitude.motion_tilt_model = core::MotionTiltModel::kGyroErrors;
  const double second_round_s = 5.0 + 2 * (3.0 + 3.0);  // after the first two turns and rests
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const double without = TiltRmsDeg(none, seed, second_round_s);
    const double with_drift = TiltRmsDeg(drift, seed, second_round_s);
    const double with_gyro_errors = TiltRmsDeg(gyro_errors, seed, second_round_s);
    std::printf(
        "seed %d: tilt RMS in the later turns %.3f deg unlearned, %.3f drift, %.3f "
        "gyro_errors\n",
        static_cast<int>(seed), without, with_drift, with_gyro_errors);
    EXPECT_LT(with_gyro_errors, 0.75 * with_drift) << "seed " << seed;
    EXPECT_LT(with_gyro_errors, 0.6 * without) << "seed " << seed;
  }
}

}  // namespace
}  // namespace imupos
