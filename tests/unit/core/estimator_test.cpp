#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "analytic.hpp"
#include "imupos/core/estimator.hpp"

namespace imupos::core {
namespace {

using test::kG;

struct Trace {
  std::vector<PoseEstimate> poses;
  std::vector<StillnessInfo> still;
};

Trace Replay(DeviceEstimator& e, const std::vector<ImuSample>& samples) {
  Trace r;
  for (const auto& s : samples) {
    if (e.Step(s).accepted()) {
      r.poses.push_back(e.pose());
      r.still.push_back(e.stillness());
    }
  }
  return r;
}

// Angle between the body's view of nav up and body z: the tilt of an attitude from level.
double TiltFromLevelRad(const Eigen::Quaterniond& q_nav_body) {
  const Eigen::Vector3d up = q_nav_body.conjugate() * Eigen::Vector3d::UnitZ();
  return std::atan2(up.head<2>().norm(), up.z());
}

TEST(Estimator, StillDeviceAlignsAndStaysAtTheOrigin) {
  DeviceEstimator e;
  const auto samples =
      test::RestMoveRest(400, 10, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise());
  const Trace r = Replay(e, samples);
  EXPECT_FALSE(r.poses.front().valid);  // no rest seen yet at the first sample
  ASSERT_TRUE(r.poses.back().valid);
  EXPECT_TRUE(r.poses.back().still);
  EXPECT_EQ(r.poses.back().p_nav_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.poses.back().v_nav_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.poses.back().time_since_zupt_s, 0.0);
  EXPECT_GT(e.accel_noise_m_s2(), 0.015);
  EXPECT_LT(e.accel_noise_m_s2(), 0.025);
}

TEST(Estimator, LearnsTheGyroBiasAndGravityAtRest) {
  DeviceEstimator e;
  const test::Noise noise = test::MemsNoise();
  Replay(e, test::RestMoveRest(400, 10, 0, 0, Eigen::Vector3d::Zero(), noise));
  const BiasEstimate& b = e.bias();
  ASSERT_TRUE(b.valid);
  EXPECT_TRUE(b.accepted);
  // Median of ~1000 samples of sigma 0.003: standard error about 1.2e-4.
  EXPECT_LT((b.gyro_body_rad_s - noise.gyro_bias_rad_s).norm(), 6e-4);
  EXPECT_NEAR(b.gravity_m_s2, (Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2).norm(), 2e-3);
  EXPECT_GE(b.sample_count, 500u);
  EXPECT_LT(b.window_start_ns, b.window_end_ns);
}

TEST(Estimator, ThePosesAngularRateIsTheReadingsLessTheGyroBiasInUse) {
  DeviceEstimator e;
  const auto samples = test::RestThenSpin(400, 3, 1, 0.5, test::MemsNoise(3));
  for (const auto& s : samples) {
    if (!e.Step(s).accepted()) continue;
    ASSERT_EQ(e.pose().w_body_rad_s, s.gyro_rad_s - e.bias().gyro_body_rad_s);
  }
  // While spinning at 0.5 rad/s about z: the rate less the learned bias.
  EXPECT_NEAR(e.pose().w_body_rad_s.z(), 0.5, 0.02);
  EXPECT_NEAR(e.pose().w_body_rad_s.head<2>().norm(), 0.0, 0.02);
}

TEST(Estimator, RecoversAOneMetreMoveBetweenRests) {
  DeviceEstimator e;
  const auto samples =
      test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(1.0, 0.0, 0.0), test::MemsNoise(7));
  const Trace r = Replay(e, samples);
  const PoseEstimate& last = r.poses.back();
  ASSERT_TRUE(last.valid);
  EXPECT_TRUE(last.still);
  EXPECT_NEAR(last.p_nav_m.x(), 1.0, 0.02);
  EXPECT_NEAR(last.p_nav_m.y(), 0.0, 0.02);
  EXPECT_NEAR(last.p_nav_m.z(), 0.0, 0.02);
  // Motion was seen as motion, and the rests as rests.
  std::size_t moving_in_motion = 0, n_motion = 0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const double t = NsToS(r.poses[i].t_ns);
    if (t > 4.3 && t < 6.2) {
      ++n_motion;
      moving_in_motion += r.poses[i].still ? 0 : 1;
    }
  }
  EXPECT_EQ(moving_in_motion, n_motion);
  EXPECT_EQ(r.still.back().transitions, 2u);
}

TEST(Estimator, ReadingsLostInAMotionMakeThePoseInvalidUntilTheNextRest) {
  // A device that lost 2418 readings in small holes once reported x = 29.8 m with valid true.
  DeviceEstimator e;
  const auto samples =
      test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(1.0, 0.0, 0.0), test::MemsNoise(7));
  bool lost_noted = false, invalid_in_motion = false, valid_at_end = false;
  for (const ImuSample& s : samples) {
    const double t = NsToS(s.t_ns);
    if (!lost_noted && t > 5.0) {
      ASSERT_TRUE(e.pose().valid);
      ASSERT_FALSE(e.pose().still);
      e.NoteLostReadings(12);
      lost_noted = true;
      EXPECT_FALSE(e.pose().valid);
      EXPECT_EQ(e.counters().motions_lost, 1u);
      continue;
    }
    e.Step(s);
    if (lost_noted && t > 5.0 && t < 6.2) invalid_in_motion = invalid_in_motion || !e.pose().valid;
    valid_at_end = e.pose().valid;
  }
  EXPECT_TRUE(invalid_in_motion);
  EXPECT_TRUE(valid_at_end);  // re-aligned at the final rest
  EXPECT_EQ(e.counters().realignments, 1u);
  // At rest a lost reading costs nothing but itself.
  DeviceEstimator still;
  Replay(still, test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise()));
  still.NoteLostReadings(5);
  EXPECT_TRUE(still.pose().valid);
  EXPECT_EQ(still.counters().motions_lost, 0u);
}

TEST(Estimator, APauseShorterThanTStopMaxPublishesItsOwnGravityAsAnEstimate) {
  // 4 s rest, 2.5 s move, then a 0.9 s pause: too short for the medians (t_stop_max 1 s), long
  // enough for the rest comparison (0.5 s). The reference force in use must be published.
  DeviceEstimator e;
  const auto samples =
      test::RestMoveRest(400, 4, 2.5, 0.9, Eigen::Vector3d(1.0, 0.0, 0.0), test::MemsNoise(4));
  std::uint64_t sequence_before_stop = 0;
  for (const auto& s : samples) {
    e.Step(s);
    if (NsToS(s.t_ns) < 6.5) sequence_before_stop = e.bias().sequence;
  }
  const BiasEstimate& b = e.bias();
  ASSERT_TRUE(e.pose().still);
  EXPECT_EQ(b.sequence, sequence_before_stop + 1);
  EXPECT_TRUE(b.accepted);
  EXPECT_GE(NsToS(b.window_start_ns), 6.5);  // this pause's samples only
  EXPECT_GT(b.window_end_ns, b.window_start_ns);
  EXPECT_EQ(b.accel_nav_m_s2.head<2>(), Eigen::Vector2d::Zero());
  EXPECT_LT(std::abs(b.accel_nav_m_s2.z()), 0.01);  // the same gravity as the first rest's
}

// Largest change of the published tilt over the rest after a pure translation, against the
// tilt just before the move: the true attitude never changes.
// Largest tilt of the published attitude over the second after the stop of a pure translation
// (the device never turns) whose braking leaves a slow tail: 0.04 m/s^2 fading to zero over
// 0.35 s, gentle enough for the window test to call rest during it.
double TiltAfterABrakingTailRad(const EstimatorConfig& config) {
  test::Noise quiet;
  quiet.accel_sigma_m_s2 = 0.005;
  quiet.gyro_sigma_rad_s = 1e-4;
  auto samples = test::RestMoveRest(400, 4, 2, 3, Eigen::Vector3d(1.0, 0.0, 0.0), quiet);
  constexpr double kTailStart_s = 6.0, kTail_s = 0.35, kTailForce_m_s2 = 0.04;
  for (auto& s : samples) {
    const double u = (NsToS(s.t_ns) - kTailStart_s) / kTail_s;
    if (u >= 0.0 && u < 1.0) s.accel_m_s2.x() -= kTailForce_m_s2 * (1.0 - u);
  }
  DeviceEstimator e(config);
  double worst = 0.0, stop_s = -1.0;
  for (const auto& s : samples) {
    e.Step(s);
    const double t = NsToS(s.t_ns);
    if (t > 5.0 && stop_s < 0.0 && e.pose().still) stop_s = t;
    if (stop_s > 0.0 && t < stop_s + 1.0) {
      worst = std::max(worst, TiltFromLevelRad(e.pose().q_nav_body));
    }
  }
  return worst;
}

TEST(Estimator, TheBrakingTailAtAStopIsNotTakenForATilt) {
  EstimatorConfig held;
  EstimatorConfig chasing;
  chasing.attitude.relevel_hold_s = 0.0;
  const double with_hold = TiltAfterABrakingTailRad(held);
  const double without = TiltAfterABrakingTailRad(chasing);
  // Measured: 0.08 mrad held (the alignment's own noise), 0.40 mrad levelled to the tail.
  EXPECT_LT(with_hold, 0.15e-3);
  EXPECT_LT(with_hold, 0.25 * without);
}

// Largest tilt change of the published attitude between 5 s and 20 s into a rest.
double TiltWanderInALongRestRad(const EstimatorConfig& config) {
  DeviceEstimator e(config);
  Eigen::Vector3d up_ref = Eigen::Vector3d::UnitZ();
  double worst = 0.0;
  // A quiet gyro against a phone-class accelerometer: the level may average over about 7 s.
  test::Noise noise = test::MemsNoise(5);
  noise.gyro_sigma_rad_s = 3e-4;
  for (const auto& s : test::RestMoveRest(400, 20, 0, 0, Eigen::Vector3d::Zero(), noise)) {
    e.Step(s);
    const double t = NsToS(s.t_ns);
    const Eigen::Vector3d up = e.pose().q_nav_body.conjugate() * Eigen::Vector3d::UnitZ();
    if (t <= 5.0) up_ref = up;
    if (t > 5.0) worst = std::max(worst, std::atan2(up.cross(up_ref).norm(), up.dot(up_ref)));
  }
  return worst;
}

TEST(Estimator, ALongRestAveragesItsLevelInsteadOfFollowingTheWindowNoise) {
  EstimatorConfig averaging;  // the pull slows to sigma_a / (g sigma_w), about 7 s
  EstimatorConfig fixed;
  fixed.attitude.relevel_max_time_constant_s = 0.0;  // stays at relevel_time_constant_s (0.5 s)
  const double wander_averaging = TiltWanderInALongRestRad(averaging);
  const double wander_fixed = TiltWanderInALongRestRad(fixed);
  // Window-mean noise through a first-order pull scales as 1/sqrt(time constant).
  // Measured: 0.08 mrad against 0.45 mrad.
  EXPECT_LT(wander_averaging, 0.4 * wander_fixed);
}

TEST(Estimator, ThePapersMedianBiasIsSelectableAndSnapsToTheQuantisationStep) {
  // A quantised gyro (1 mrad/s steps, noise 3.7 steps, true z rate 0.3 steps) at rest for 10 s.
  constexpr double kStep = 1e-3, kTrueZ = 0.3e-3;
  test::Noise noise;
  noise.accel_sigma_m_s2 = 0.02;
  noise.gyro_sigma_rad_s = 3.7e-3;
  noise.gyro_bias_rad_s = Eigen::Vector3d(0.0, 0.0, kTrueZ);
  auto samples = test::RestMoveRest(400, 10, 0, 0, Eigen::Vector3d::Zero(), noise);
  for (auto& s : samples) {
    for (int i = 0; i < 3; ++i) s.gyro_rad_s[i] = kStep * std::round(s.gyro_rad_s[i] / kStep);
  }
  EstimatorConfig paper;
  paper.bias.estimator = BiasEstimatorKind::kMedian;
  DeviceEstimator with_median(paper), with_clipped_mean;
  Replay(with_median, samples);
  Replay(with_clipped_mean, samples);
  const double median_z = with_median.bias().gyro_body_rad_s.z();
  const double clipped_z = with_clipped_mean.bias().gyro_body_rad_s.z();
  EXPECT_DOUBLE_EQ(2.0 * median_z / kStep, std::round(2.0 * median_z / kStep));  // on the grid
  EXPECT_NEAR(clipped_z, kTrueZ, 0.25e-3);  // standard error about 0.07e-3 over 3000 samples
  EXPECT_LT(std::abs(clipped_z - kTrueZ), std::abs(median_z - kTrueZ));
}

// Largest tilt of the published attitude during motion (after 5 s), against level (the truth).
double PublishedTiltInMotionRad(const EstimatorConfig& config,
                                const std::vector<ImuSample>& samples) {
  DeviceEstimator e(config);
  double worst = 0.0;
  for (const auto& s : samples) {
    e.Step(s);
    if (NsToS(s.t_ns) <= 5.0 || e.pose().still) continue;
    worst = std::max(worst, TiltFromLevelRad(e.pose().q_nav_body));
  }
  return worst;
}

// The correction as it was before it knew the gyro: a fixed 0.2 mrad/s whatever the motion.
EstimatorConfig FixedTiltCorrectionRate() {
  EstimatorConfig c;
  c.attitude.gyro_rate_error_fraction = 0.0;
  c.attitude.tilt_correction_max_rate_rad_s = 2e-4;
  return c;
}

EstimatorConfig GyroOnlyTilt() {
  EstimatorConfig c;
  c.attitude.tilt_lowpass_time_constant_s = 0.0;
  return c;
}

TEST(Estimator, ASmoothTranslationDoesNotLeakIntoThePublishedTilt) {
  // A level 1 m move in 3 s with a quiet gyro: the gyro attitude cannot have tilted beyond its
  // bias's standard error times 3 s, so the low-passed acceleration must not be taken for a tilt.
  test::Noise quiet;
  quiet.accel_sigma_m_s2 = 0.005;
  quiet.gyro_sigma_rad_s = 5e-4;
  const auto samples = test::RestMoveRest(400, 5, 3, 3, Eigen::Vector3d(1, 0, 0), quiet);
  const double bounded = PublishedTiltInMotionRad(EstimatorConfig{}, samples);
  const double fixed = PublishedTiltInMotionRad(FixedTiltCorrectionRate(), samples);
  const double gyro_only = PublishedTiltInMotionRad(GyroOnlyTilt(), samples);
  // Measured: 0.176 mrad, 0.163 mrad with the gyro alone (its noise and the alignment's), and
  // 0.597 mrad at the fixed rate.
  EXPECT_LT(bounded, gyro_only + 0.05e-3);
  EXPECT_GT(fixed, gyro_only + 0.3e-3);
}

TEST(Estimator, WhileTurningThePublishedTiltFollowsAGyroAxisError) {
  // A level spin about z at 0.5 rad/s whose gyro leaks 1 % of the rate into body x (an axis
  // misalignment): the gyro attitude tilts by up to 2 % rad, and the device does not accelerate,
  // so the low-passed force shows the true up. The correction may follow it at 0.5 % of the rate.
  test::Noise quiet;
  quiet.accel_sigma_m_s2 = 0.005;
  quiet.gyro_sigma_rad_s = 5e-4;
  auto samples = test::RestThenSpin(400, 5, 8, 0.5, quiet);
  for (auto& s : samples) s.gyro_rad_s.x() += 0.01 * (NsToS(s.t_ns) > 5.0 ? 0.5 : 0.0);
  const double bounded = PublishedTiltInMotionRad(EstimatorConfig{}, samples);
  const double fixed = PublishedTiltInMotionRad(FixedTiltCorrectionRate(), samples);
  const double gyro_only = PublishedTiltInMotionRad(GyroOnlyTilt(), samples);
  // Measured: 12.1 mrad, against 19.9 mrad with the gyro alone and 19.3 mrad at the fixed rate
  // (the 5 s low-pass, not the rate bound, lags a tilt that turns with the body).
  EXPECT_LT(bounded, 0.7 * gyro_only);
  EXPECT_GT(fixed, 0.9 * gyro_only);
}

// Velocity error along the move at its middle, where the true speed peaks (1.875 D / T),
// averaged over seeds so that what is left is the systematic part.
double MidMoveVelocityErrorMs(const EstimatorConfig& config) {
  constexpr double kRest_s = 5.0, kMove_s = 4.0, kDistance_m = 1.0;
  constexpr int kSeeds = 8;
  double sum = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    test::Noise noise;
    noise.accel_sigma_m_s2 = 0.03;  // the window test then needs about 0.1 m/s^2 to see motion
    noise.gyro_sigma_rad_s = 5e-4;
    noise.seed = static_cast<std::uint32_t>(seed);
    DeviceEstimator e(config);
    bool taken = false;
    for (const auto& s :
         test::RestMoveRest(400, kRest_s, kMove_s, 3, Eigen::Vector3d(kDistance_m, 0, 0), noise)) {
      e.Step(s);
      if (!taken && NsToS(s.t_ns) >= kRest_s + 0.5 * kMove_s) {
        sum += e.pose().v_nav_m_s.x() - 1.875 * kDistance_m / kMove_s;
        taken = true;
      }
    }
  }
  return sum / kSeeds;
}

TEST(Estimator, ASmoothStartIsIntegratedFromBeforeTheWindowCouldSeeIt) {
  // A minimum-jerk start: the acceleration rises from zero, so the device has moved before the
  // 0.1 s window's energy crosses its threshold, and that velocity would be lost.
  EstimatorConfig at_lag;
  at_lag.integration.onset_margin_s = 0.0;
  const double with_margin = MidMoveVelocityErrorMs(EstimatorConfig{});
  const double without = MidMoveVelocityErrorMs(at_lag);
  // Measured: -1.6 mm/s against -2.9 mm/s at the lag (a 0.1 s margin: -0.5 mm/s, but on the
  // real recordings the extra rest samples' noise then costs more than it gains).
  EXPECT_LT(std::abs(with_margin), 0.7 * std::abs(without));
  EXPECT_LT(with_margin, 0.0);  // what is left is still a loss, not an overshoot
}

TEST(Estimator, DriftAgeGrowsDuringMotionAndResetsAtRest) {
  DeviceEstimator e;
  const Trace r =
      Replay(e, test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(0, 1, 0), test::MemsNoise(3)));
  double max_age = 0.0;
  for (const auto& p : r.poses) max_age = std::max(max_age, p.time_since_zupt_s);
  EXPECT_GT(max_age, 2.0);
  EXPECT_LT(max_age, 3.5);
  EXPECT_EQ(r.poses.back().time_since_zupt_s, 0.0);
}

TEST(Estimator, ConstantRotationNeverPassesAsRest) {
  DeviceEstimator e;
  const auto samples = test::RestThenSpin(400, 3, 20, 0.5, test::MemsNoise(5));
  const Trace r = Replay(e, samples);
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    if (NsToS(r.poses[i].t_ns) > 3.2) {
      ASSERT_FALSE(r.poses[i].still) << "at t=" << NsToS(r.poses[i].t_ns);
    }
  }
  // And the attitude follows the turn: 0.5 rad/s for 20 s about nav z.
  const double yaw = 2.0 * std::atan2(r.poses.back().q_nav_body.z(), r.poses.back().q_nav_body.w());
  EXPECT_NEAR(std::remainder(yaw - 10.0, 2 * test::kPi), 0.0, 0.02);
}

// A hand takes hold of the device and turns it (0.03 rad/s about z, with a 0.03 m/s^2 grip force
// below the window's noise) for 1 s, then pushes it to 0.5 m/s and lets it coast: level body,
// 400 Hz, phone-grade noise. Times of the phases in s.
std::vector<ImuSample> TurnPushCoast(double turn_s, double push_s, double coast_s) {
  const test::Noise noise = test::MemsNoise(7);
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<ImuSample> out;
  const double rest_s = 2.0, rate_hz = 400.0;
  const auto n =
      static_cast<std::int64_t>(std::llround((rest_s + turn_s + push_s + coast_s) * rate_hz));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    ImuSample s;
    s.t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    s.accel_m_s2 = Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2;
    s.gyro_rad_s = noise.gyro_bias_rad_s;
    if (t > rest_s && t <= rest_s + turn_s) {
      s.gyro_rad_s.z() += 0.03;
      s.accel_m_s2.x() += 0.03;
    } else if (t > rest_s + turn_s && t <= rest_s + turn_s + push_s) {
      s.accel_m_s2.x() += 1.0;
    }
    for (int i = 0; i < 3; ++i) {
      s.accel_m_s2[i] += noise.accel_sigma_m_s2 * n01(rng);
      s.gyro_rad_s[i] += noise.gyro_sigma_rad_s * n01(rng);
    }
    out.push_back(s);
  }
  return out;
}

TEST(Estimator, ATurnInPlaceBeforeAMoveHoldsTheVelocityAtZeroButAMoveThatTranslatedCoasts) {
  const auto samples = TurnPushCoast(1.0, 0.5, 0.3);
  const auto run = [&samples](bool turning_zupt) {
    EstimatorConfig c;
    c.stillness.zero_velocity_while_turning = turning_zupt;
    DeviceEstimator e(c);
    return Replay(e, samples);
  };
  const auto at = [](const Trace& r, double t_s) {
    std::size_t i = 0;
    while (i + 1 < r.poses.size() && NsToS(r.poses[i + 1].t_ns) <= t_s) ++i;
    return i;
  };
  const Trace with = run(true);
  const Trace without = run(false);
  // The gyro sees the turn: the device is moving, not still, for both.
  const std::size_t turn_end = at(with, 3.0);
  ASSERT_EQ(with.still[turn_end].state, MotionState::kMoving);
  ASSERT_EQ(without.still[turn_end].state, MotionState::kMoving);
  // Without the update the grip force is integrated: about 0.03 m/s after the turn.
  EXPECT_GT(without.poses[turn_end].v_nav_m_s.norm(), 0.015);
  EXPECT_EQ(without.still[turn_end].turning_zero_velocity_updates, 0u);
  // With it the turn is a zero-velocity update: the velocity stays at zero, the drift age with it.
  for (std::size_t i = at(with, 2.3); i <= turn_end; ++i) {
    ASSERT_LT(with.poses[i].v_nav_m_s.norm(), 3e-3) << "at t=" << NsToS(with.poses[i].t_ns);
  }
  EXPECT_LT(with.poses[turn_end].time_since_zupt_s, 0.05);
  const std::uint64_t turn_updates = with.still[turn_end].turning_zero_velocity_updates;
  EXPECT_GT(turn_updates, 100u);
  EXPECT_FALSE(with.poses[turn_end].still);
  // Once pushed to 0.5 m/s the motion has translated: coasting without force or turn (what the
  // accelerometer alone cannot tell from rest) keeps its speed and is no update.
  const std::size_t coast_end = at(with, 3.8);
  EXPECT_EQ(with.still[coast_end].state, MotionState::kMoving);
  EXPECT_NEAR(with.poses[coast_end].v_nav_m_s.x(), 0.5, 0.05);
  EXPECT_EQ(with.still[coast_end].turning_zero_velocity_updates, turn_updates);
}

TEST(Estimator, SameSamplesGiveBitIdenticalOutput) {
  const auto samples =
      test::RestMoveRest(400, 3, 2, 3, Eigen::Vector3d(0.5, 0.5, 0.1), test::MemsNoise(11));
  DeviceEstimator a, b;
  const Trace ra = Replay(a, samples), rb = Replay(b, samples);
  ASSERT_EQ(ra.poses.size(), rb.poses.size());
  for (std::size_t i = 0; i < ra.poses.size(); ++i) {
    ASSERT_EQ(ra.poses[i].p_nav_m, rb.poses[i].p_nav_m);
    ASSERT_EQ(ra.poses[i].q_nav_body.coeffs(), rb.poses[i].q_nav_body.coeffs());
  }
  a.Reset();
  const Trace again = Replay(a, samples);
  EXPECT_EQ(again.poses.back().p_nav_m, ra.poses.back().p_nav_m);
}

TEST(Estimator, BadSamplesAreCountedAndDoNotDisturbTheEstimate) {
  const auto clean = test::RestMoveRest(400, 3, 2, 3, Eigen::Vector3d(1, 0, 0), test::MemsNoise(2));
  std::vector<ImuSample> dirty;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < clean.size(); ++i) {
    dirty.push_back(clean[i]);
    if (i % 97 == 5) dirty.push_back(clean[i]);  // duplicate (dt = 0)
    if (i % 89 == 3) {
      ImuSample back = clean[i];
      back.t_ns -= 1'000'000;
      dirty.push_back(back);  // time going backwards
    }
    if (i % 101 == 7) {
      ImuSample bad = clean[i];
      bad.t_ns += 1;
      bad.accel_m_s2.y() = nan;
      dirty.push_back(bad);
    }
    if (i % 103 == 9) {
      ImuSample bad = clean[i];
      bad.t_ns += 1;
      bad.gyro_rad_s.x() = 1e6;
      dirty.push_back(bad);
    }
  }
  DeviceEstimator a, b;
  const Trace ra = Replay(a, clean), rb = Replay(b, dirty);
  ASSERT_EQ(ra.poses.size(), rb.poses.size());
  EXPECT_EQ(ra.poses.back().p_nav_m, rb.poses.back().p_nav_m);
  const SampleCounters& c = b.counters();
  EXPECT_EQ(c.accepted, clean.size());
  EXPECT_EQ(c.received, dirty.size());
  EXPECT_GT(c.rejected[static_cast<std::size_t>(SampleVerdict::kDuplicate)], 0u);
  EXPECT_GT(c.rejected[static_cast<std::size_t>(SampleVerdict::kTimeBackwards)], 0u);
  EXPECT_GT(c.rejected[static_cast<std::size_t>(SampleVerdict::kNonFinite)], 0u);
  EXPECT_GT(c.rejected[static_cast<std::size_t>(SampleVerdict::kOutOfRange)], 0u);
  EXPECT_EQ(c.accepted + c.rejected_total(), c.received);
}

TEST(Estimator, AGapForgetsTheMotionAndRealignsAtTheNextRest) {
  auto samples = test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise(4));
  auto after = test::RestMoveRest(400, 3, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise(5));
  const std::int64_t shift = samples.back().t_ns + 500'000'000;  // 0.5 s without data
  for (auto& s : after) {
    s.t_ns += shift;
    samples.push_back(s);
  }
  DeviceEstimator e;
  bool invalid_after_gap = false;
  for (const auto& s : samples) {
    const StepResult r = e.Step(s);
    if (r.gap) invalid_after_gap = !e.pose().valid;
  }
  EXPECT_TRUE(invalid_after_gap);
  EXPECT_EQ(e.counters().gaps, 1u);
  EXPECT_EQ(e.counters().realignments, 1u);
  EXPECT_TRUE(e.pose().valid);
}

// A 1 m move along x in 2.5 s after a 4 s rest, with an accelerometer bias only while it moves.
std::vector<ImuSample> MoveWithBiasWhileMoving(const Eigen::Vector3d& bias_m_s2) {
  auto samples = test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(1, 0, 0), test::MemsNoise(8));
  for (auto& s : samples) {
    const double t = NsToS(s.t_ns);
    if (t > 4.0 && t < 6.5) s.accel_m_s2 += bias_m_s2;
  }
  return samples;
}

TEST(Estimator, DedriftAtStopRemovesTheErrorOfALinearVelocityDrift) {
  // A bias that appears only during the motion makes the velocity error grow linearly: the
  // stop-time correction then removes the position error it caused.
  const auto samples = MoveWithBiasWhileMoving(Eigen::Vector3d(0, 0.03, 0));
  EstimatorConfig on, off;
  off.integration.dedrift_at_stop = false;
  DeviceEstimator e_on(on), e_off(off);
  const Trace r_on = Replay(e_on, samples), r_off = Replay(e_off, samples);
  const double err_on = std::fabs(r_on.poses.back().p_nav_m.y());
  const double err_off = std::fabs(r_off.poses.back().p_nav_m.y());
  EXPECT_GT(err_off, 0.05);  // about 0.03 * 2.5^2 / 2 plus the detection delay
  EXPECT_LT(err_on, 0.3 * err_off);
}

TEST(Estimator, AStopOnTheSameLevelFloorKeepsItsHeightAndAStairStepIsKept) {
  // A 1 m move on a level floor with a vertical bias during the motion: it ends a few cm off in
  // height, put back on the floor with integration.level_floor_step_m. A move that rises 0.17 m
  // (a stair's riser) keeps its rise.
  const auto level = MoveWithBiasWhileMoving(Eigen::Vector3d(0, 0, 0.02));
  EstimatorConfig on, off;
  on.integration.level_floor_step_m = 0.08;
  DeviceEstimator e_on(on), e_off(off);
  const Trace r_on = Replay(e_on, level), r_off = Replay(e_off, level);
  ASSERT_TRUE(r_on.poses.back().still);
  EXPECT_GT(std::fabs(r_off.poses.back().p_nav_m.z()), 0.003) << "the bias left a height error";
  EXPECT_LT(std::fabs(r_on.poses.back().p_nav_m.z()), 1e-9) << "put back at the floor's height";
  EXPECT_NEAR(r_on.poses.back().p_nav_m.x(), r_off.poses.back().p_nav_m.x(), 1e-12);
  EXPECT_EQ(r_on.still.back().level_floor_stops, 1u);
  EXPECT_EQ(r_off.still.back().level_floor_stops, 0u);

  // A step up takes about a second (a slower one would show the stillness test a pause).
  const auto stair =
      test::RestMoveRest(400, 4, 1.0, 4, Eigen::Vector3d(0.3, 0, 0.17), test::MemsNoise(9));
  DeviceEstimator e_stair(on);
  const Trace r_stair = Replay(e_stair, stair);
  ASSERT_TRUE(r_stair.poses.back().still);
  EXPECT_NEAR(r_stair.poses.back().p_nav_m.z(), 0.17, 0.02) << "a riser is not a floor's error";
  EXPECT_EQ(r_stair.still.back().level_floor_stops, 0u);
  EXPECT_EQ(r_stair.still.back().transitions, 2u) << "one motion, one stop";
}

TEST(Estimator, PaperDetectorIsSelectableAndWorksOnAQuietSensor) {
  EstimatorConfig c;
  c.stillness.detector = DetectorKind::kPaper;
  c.stillness.step_s = 0.25;
  test::Noise quiet;
  quiet.accel_sigma_m_s2 = 1e-4;
  quiet.gyro_sigma_rad_s = 1e-5;
  DeviceEstimator e(c);
  const Trace r = Replay(e, test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(1, 0, 0), quiet));
  ASSERT_TRUE(r.poses.back().valid);
  EXPECT_TRUE(r.poses.back().still);
  EXPECT_NEAR(r.poses.back().p_nav_m.x(), 1.0, 0.05);
}

// What a previous run learned: a device that aligned, moved 1 m and rested again.
LearnedState LearnedAfterAOneMetreMove() {
  DeviceEstimator e;
  Replay(e, test::RestMoveRest(400, 4, 2.5, 4, Eigen::Vector3d(1, 0, 0), test::MemsNoise(7)));
  LearnedState learned;
  EXPECT_TRUE(e.Learned(&learned));
  return learned;
}

// The same sensor after a restart: a rest too short for a first alignment (alignment.rest_s
// 0.3 s), a second 1 m move, then a long rest.
std::vector<ImuSample> ShortRestThenAMove(std::int64_t t0_ns) {
  auto samples =
      test::RestMoveRest(400, 0.25, 2.5, 3, Eigen::Vector3d(1, 0, 0), test::MemsNoise(8));
  for (auto& s : samples) s.t_ns += t0_ns;
  return samples;
}

TEST(Estimator, AResumedDeviceIsValidAfterARestTooShortForAFirstAlignment) {
  const LearnedState learned = LearnedAfterAOneMetreMove();
  ASSERT_NEAR(learned.p_nav_m.x(), 1.0, 0.05);
  const auto samples = ShortRestThenAMove(learned.t_ns + 60'000'000'000);
  const std::int64_t move_start_ns = samples.front().t_ns + 250'000'000;

  DeviceEstimator fresh, resumed;
  ASSERT_TRUE(resumed.Resume(learned));
  bool fresh_valid_before_move = false, resumed_valid_before_move = false;
  for (const auto& s : samples) {
    fresh.Step(s);
    resumed.Step(s);
    if (s.t_ns < move_start_ns) {
      fresh_valid_before_move = fresh_valid_before_move || fresh.pose().valid;
      resumed_valid_before_move = resumed_valid_before_move || resumed.pose().valid;
    }
  }
  EXPECT_FALSE(fresh_valid_before_move) << "the rest is too short for a first alignment";
  EXPECT_TRUE(resumed_valid_before_move);
  // The restarted device goes on in the same nav frame: the origin and heading were kept, so
  // the second move ends near x = 2 m, where a fresh start (aligned as the slow start of the
  // move still looked like rest) makes the start of this move its origin.
  ASSERT_TRUE(resumed.pose().valid);
  EXPECT_NEAR(resumed.pose().p_nav_m.x(), 2.0, 0.06);
  EXPECT_NEAR(resumed.pose().p_nav_m.y(), learned.p_nav_m.y(), 0.06);
  EXPECT_EQ(resumed.counters().realignments, 0u) << "resuming is not a re-alignment after a gap";
  ASSERT_TRUE(fresh.pose().valid);
  EXPECT_NEAR(fresh.pose().p_nav_m.x(), 1.0, 0.06);
}

TEST(Estimator, AResumedDeviceFindsItsRestsWhenItsGyroBiasChangedSincePowerUp) {
  // A gyro's turn-on bias differs at each power-up: judged against the restored bias, every rest
  // of the new run would look like a slow turn and the device would never be valid again.
  const LearnedState learned = LearnedAfterAOneMetreMove();
  test::Noise other = test::MemsNoise(9);
  other.gyro_bias_rad_s += Eigen::Vector3d(0.004, 0.003, -0.005);
  auto samples = test::RestMoveRest(400, 0.25, 2.5, 3, Eigen::Vector3d(1, 0, 0), other);
  for (auto& s : samples) s.t_ns += learned.t_ns + 1'000'000'000;
  DeviceEstimator e;
  ASSERT_TRUE(e.Resume(learned));
  bool valid_in_first_rest = false;
  for (const auto& s : samples) {
    e.Step(s);
    if (s.t_ns < samples.front().t_ns + 250'000'000) valid_in_first_rest |= e.pose().valid;
  }
  EXPECT_TRUE(valid_in_first_rest);
  ASSERT_TRUE(e.pose().valid);
  EXPECT_TRUE(e.pose().still);
  EXPECT_LT((e.bias().gyro_body_rad_s - other.gyro_bias_rad_s).norm(), 6e-4)
      << "the new bias, not the restored one";
  EXPECT_NEAR(e.pose().p_nav_m.x(), 2.0, 0.1);
}

TEST(Estimator, AResumedDeviceStartsWithTheLearnedNoiseBiasAndAttitude) {
  const LearnedState learned = LearnedAfterAOneMetreMove();
  DeviceEstimator e;
  ASSERT_TRUE(e.Resume(learned));
  EXPECT_EQ(e.accel_noise_m_s2(), learned.accel_noise_m_s2);
  EXPECT_EQ(e.gyro_noise_rad_s(), learned.gyro_noise_rad_s);
  EXPECT_EQ(e.bias().gyro_body_rad_s, learned.gyro_bias_body_rad_s);
  EXPECT_TRUE(e.bias().accepted);
  EXPECT_EQ(e.pose().p_nav_m, learned.p_nav_m);
  EXPECT_FALSE(e.pose().valid);
  const auto samples = ShortRestThenAMove(learned.t_ns + 1'000'000'000);
  EXPECT_TRUE(e.Step(samples.front()).bias_updated) << "the restored bias is published";
  LearnedState again;
  ASSERT_TRUE(e.Learned(&again));
  EXPECT_EQ(again.gravity_m_s2, learned.gravity_m_s2);
  EXPECT_EQ(again.gyro_window_mean_sigma_rad_s, learned.gyro_window_mean_sigma_rad_s);
  EXPECT_GT(learned.gyro_window_mean_sigma_rad_s, 0.0) << "a 4 s rest measures it";
}

TEST(Estimator, AResumedGyroBiasIsCombinedWithTheShortRestsByTheirErrors) {
  const LearnedState learned = LearnedAfterAOneMetreMove();
  DeviceEstimator e;
  ASSERT_TRUE(e.Resume(learned));
  for (const auto& s : ShortRestThenAMove(learned.t_ns + 1'000'000'000)) {
    e.Step(s);
    if (e.pose().valid) break;  // the re-alignment at the short rest
  }
  ASSERT_TRUE(e.pose().valid);
  // The 4 s rest's bias has about a third of the 0.15 s rest's standard error: the combination
  // stays closer to it than to the short rest's centre, and is more precise than either.
  LearnedState now;
  ASSERT_TRUE(e.Learned(&now));
  EXPECT_LT(now.gyro_bias_sigma_rad_s, learned.gyro_bias_sigma_rad_s);
  EXPECT_LT((now.gyro_bias_body_rad_s - test::MemsNoise().gyro_bias_rad_s).norm(), 6e-4);
}

TEST(Estimator, ResumeRefusesAnImplausibleStateAndADeviceAlreadyRunning) {
  DeviceEstimator unaligned;
  LearnedState none;
  EXPECT_FALSE(unaligned.Learned(&none)) << "nothing learned before the first alignment";
  const LearnedState good = LearnedAfterAOneMetreMove();
  ASSERT_EQ(WhyNotPlausible(good), nullptr);
  auto refused = [](LearnedState s) {
    DeviceEstimator e;
    const bool taken = e.Resume(s);
    return !taken && !e.pose().valid && e.accel_noise_m_s2() == 0.0;
  };
  LearnedState s = good;
  s.accel_noise_m_s2 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refused(s));
  s = good;
  s.gyro_noise_rad_s = -1e-3;
  EXPECT_TRUE(refused(s));
  s = good;
  s.gravity_m_s2 = 3.7;  // Mars
  EXPECT_TRUE(refused(s));
  s = good;
  s.q_nav_body.coeffs() *= 2.0;
  EXPECT_TRUE(refused(s));
  s = good;
  s.p_nav_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refused(s));
  DeviceEstimator running;
  running.Step(ShortRestThenAMove(0).front());
  EXPECT_FALSE(running.Resume(good)) << "a device already taking samples is not resumed";
  running.Reset();
  EXPECT_TRUE(running.Resume(good)) << "after a reset it may be";
}

// Seconds spent stepping a fresh estimator through the samples (a ratio of two such runs in the
// same process is what a test may compare; never an absolute time).
double StepSeconds(const std::vector<ImuSample>& samples) {
  DeviceEstimator e{EstimatorConfig{}};
  const auto start = std::chrono::steady_clock::now();
  for (const auto& s : samples) e.Step(s);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(Estimator, AConstantSensorOutputCostsNoMoreThanANoisyOne) {
  // A gyro whose output does not move at all (constant, or quantised coarsely) measured a zero
  // window-mean noise, and the calibration retried a whole-window pass on every sample of the
  // rest: 450 us per sample instead of about 1, a device that could stall the service's worker.
  std::vector<ImuSample> constant, noisy;
  const auto noisy_rest =
      test::RestMoveRest(400, 30, 0, 0, Eigen::Vector3d::Zero(), test::MemsNoise());
  for (std::size_t k = 0; k < noisy_rest.size(); ++k) {
    ImuSample s;
    s.t_ns = noisy_rest[k].t_ns;
    s.accel_m_s2 = Eigen::Vector3d(0, 0, kG);
    s.gyro_rad_s.setZero();
    constant.push_back(s);
  }
  noisy = noisy_rest;
  // Warm both code paths once, then compare.
  StepSeconds(noisy);
  const double noisy_s = StepSeconds(noisy);
  const double constant_s = StepSeconds(constant);
  EXPECT_LT(constant_s, 20.0 * noisy_s) << constant_s << " s against " << noisy_s << " s";
}

}  // namespace
}  // namespace imupos::core
