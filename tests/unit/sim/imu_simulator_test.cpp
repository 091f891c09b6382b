#include "imupos/sim/imu_simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "imupos/sim/scenarios.hpp"
#include "test_util.hpp"

namespace imupos::sim {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kG = kStandardGravity_m_s2;

ScenarioOptions Tilted() {
  ScenarioOptions o;
  o.roll_rad = 3.0 * kRadPerDeg;
  o.pitch_rad = -6.0 * kRadPerDeg;
  return o;
}

// Rotation by the vector phi (axis times angle).
Quaterniond Exp(const Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-300) return Quaterniond::Identity();
  return Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
}

TEST(ImuSimulator, IdealSensorAtRestReadsPlusGAndZeroRate) {
  const SimulatedRun run = Simulate(MakeScenario("still"), IdealModel(), 1);
  ASSERT_EQ(run.samples.size(), 20001u);
  for (const auto& s : run.samples) {
    ASSERT_EQ(s.accel_m_s2, Vector3d(0.0, 0.0, kG));
    ASSERT_EQ(s.gyro_rad_s, Vector3d::Zero());
  }
}

TEST(ImuSimulator, IdealSensorOutputIsTheExactTruth) {
  for (const auto& name : ScenarioNames()) {
    const SimulatedRun run = Simulate(MakeScenario(name, Tilted()), IdealModel(), 5);
    for (std::size_t i = 0; i < run.samples.size(); ++i) {
      ASSERT_EQ(run.samples[i].accel_m_s2, run.truth[i].f_body_m_s2) << name << " " << i;
      ASSERT_EQ(run.samples[i].gyro_rad_s, run.truth[i].w_body_rad_s) << name << " " << i;
    }
  }
}

TEST(ImuSimulator, IdealAccelerometerRotatedToNavPlusGravityIsTheTruthAcceleration) {
  for (const auto& name : ScenarioNames()) {
    const SimulatedRun run = Simulate(MakeScenario(name, Tilted()), IdealModel(), 5);
    for (std::size_t i = 0; i < run.samples.size(); ++i) {
      const TruthState& t = run.truth[i];
      const Vector3d a = t.q_nav_body * run.samples[i].accel_m_s2 + Vector3d(0.0, 0.0, -kG);
      ASSERT_LT((a - t.a_nav_m_s2).norm(), 1e-12) << name << " sample " << i;
    }
  }
}

// Strapdown of the ideal sensor: quaternion propagation with the mean rate of each interval
// plus a coning correction, and trapezoidal velocity and position.
struct Strapdown {
  Quaterniond q;
  Vector3d v = Vector3d::Zero();
  Vector3d p = Vector3d::Zero();
};

TEST(ImuSimulator, IntegratingTheIdealGyroReproducesTheTruthAttitude) {
  for (const auto& name : {"angular_vertical", "slow_rotation", "vertical_circle"}) {
    const SimulatedRun run = Simulate(MakeScenario(name, Tilted()), IdealModel(), 1);
    Quaterniond q = run.truth.front().q_nav_body;
    double worst = 0.0;
    for (std::size_t i = 1; i < run.samples.size(); ++i) {
      const double dt = static_cast<double>(run.samples[i].t_ns - run.samples[i - 1].t_ns) * 1e-9;
      const Vector3d& w0 = run.samples[i - 1].gyro_rad_s;
      const Vector3d& w1 = run.samples[i].gyro_rad_s;
      const Vector3d phi = 0.5 * (w0 + w1) * dt + (dt * dt / 12.0) * w0.cross(w1);
      q = (q * Exp(phi)).normalized();
      worst = std::max(worst, test::AngleBetween(q, run.truth[i].q_nav_body));
    }
    EXPECT_LT(worst, 1e-7) << name;
  }
}

TEST(ImuSimulator, StrapdownOfTheIdealSensorEndsAtTheTruthPosition) {
  for (const auto& name : {"forward_1m", "diagonal_return_1m", "vertical_circle"}) {
    const SimulatedRun run = Simulate(MakeScenario(name, Tilted()), IdealModel(), 1);
    Strapdown s;
    s.q = run.truth.front().q_nav_body;
    const Vector3d g(0.0, 0.0, -kG);
    Vector3d a_prev = s.q * run.samples.front().accel_m_s2 + g;
    for (std::size_t i = 1; i < run.samples.size(); ++i) {
      const double dt = static_cast<double>(run.samples[i].t_ns - run.samples[i - 1].t_ns) * 1e-9;
      const Vector3d& w0 = run.samples[i - 1].gyro_rad_s;
      const Vector3d& w1 = run.samples[i].gyro_rad_s;
      s.q = (s.q * Exp(0.5 * (w0 + w1) * dt)).normalized();
      const Vector3d a = s.q * run.samples[i].accel_m_s2 + g;
      const Vector3d v_next = s.v + 0.5 * (a_prev + a) * dt;
      s.p += 0.5 * (s.v + v_next) * dt + (dt * dt / 12.0) * (a_prev - a);
      s.v = v_next;
      a_prev = a;
    }
    const TruthState& end = run.truth.back();
    EXPECT_LT((s.p - end.p_nav_m).norm(), 1e-6) << name;
    EXPECT_LT(s.v.norm(), 1e-6) << name;
  }
}

// Per-axis standard deviation of the accelerometer and gyro over a run.
struct Spread {
  Vector3d accel = Vector3d::Zero();
  Vector3d gyro = Vector3d::Zero();
  Vector3d accel_mean = Vector3d::Zero();
  Vector3d gyro_mean = Vector3d::Zero();
};
Spread Measure(const std::vector<core::ImuSample>& samples) {
  Spread s;
  const double n = static_cast<double>(samples.size());
  for (const auto& x : samples) {
    s.accel_mean += x.accel_m_s2 / n;
    s.gyro_mean += x.gyro_rad_s / n;
  }
  for (const auto& x : samples) {
    s.accel += (x.accel_m_s2 - s.accel_mean).cwiseAbs2() / (n - 1);
    s.gyro += (x.gyro_rad_s - s.gyro_mean).cwiseAbs2() / (n - 1);
  }
  s.accel = s.accel.cwiseSqrt();
  s.gyro = s.gyro.cwiseSqrt();
  return s;
}

TEST(SensorModels, DatasheetFiguresGiveTheseWhiteNoiseSigmasAt1kHz) {
  // STIM300: VRW 0.06 m/s/sqrt(h) and ARW 0.15 deg/sqrt(h), times sqrt(1000 Hz).
  EXPECT_NEAR(Stim300Model().AccelNoiseSigma_m_s2(1000.0), 0.06 / 60.0 * std::sqrt(1000.0), 1e-15);
  EXPECT_NEAR(Stim300Model().GyroNoiseSigma_rad_s(1000.0),
              0.15 / 60.0 * kRadPerDeg * std::sqrt(1000.0), 1e-15);
  // BMI160: 180 ug/sqrt(Hz) and 0.007 deg/s/sqrt(Hz).
  EXPECT_NEAR(BmiModel().AccelNoiseSigma_m_s2(1000.0), 180e-6 * kG * std::sqrt(1000.0), 1e-15);
  EXPECT_NEAR(BmiModel().GyroNoiseSigma_rad_s(1000.0), 0.007 * kRadPerDeg * std::sqrt(1000.0),
              1e-15);
  // Those are 0.032 m/s^2 and 0.079 deg/s (STIM300), 0.056 m/s^2 and 0.22 deg/s (BMI).
  EXPECT_NEAR(Stim300Model().AccelNoiseSigma_m_s2(1000.0), 0.0316, 1e-4);
  EXPECT_NEAR(BmiModel().AccelNoiseSigma_m_s2(1000.0), 0.0558, 1e-4);
}

TEST(SensorModels, NoiseAtRestMatchesTheDatasheetSigma) {
  for (const auto& model : {Stim300Model(), BmiModel()}) {
    for (double rate : {1000.0, 400.0}) {
      SimulatorOptions options;
      options.rate_hz = rate;
      const SimulatedRun run = Simulate(MakeScenario("still"), model, 99, options);
      const Spread s = Measure(run.samples);
      // White noise plus the uniform quantisation error (lsb^2 / 12).
      const double accel_sigma =
          std::hypot(model.AccelNoiseSigma_m_s2(rate), model.accel_lsb_m_s2 / std::sqrt(12.0));
      const double gyro_sigma =
          std::hypot(model.GyroNoiseSigma_rad_s(rate), model.gyro_lsb_rad_s / std::sqrt(12.0));
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(s.accel[i] / accel_sigma, 1.0, 0.03) << model.name << " " << rate << " " << i;
        EXPECT_NEAR(s.gyro[i] / gyro_sigma, 1.0, 0.03) << model.name << " " << rate << " " << i;
      }
    }
  }
}

TEST(SensorModels, RestMeanIsScaledGravityPlusTheTurnOnBias) {
  const SensorModel model = BmiModel();
  const SimulatedRun run = Simulate(MakeScenario("still"), model, 3);
  const Spread s = Measure(run.samples);
  const Vector3d accel_expected =
      run.errors.accel_m * Vector3d(0.0, 0.0, kG) + run.errors.accel_turn_on_bias_m_s2;
  const double n = static_cast<double>(run.samples.size());
  // Mean of white noise: sigma / sqrt(n); the in-run bias adds its own sigma.
  const double accel_tol = 5.0 * model.AccelNoiseSigma_m_s2(1000.0) / std::sqrt(n) +
                           3.0 * model.accel_bias_instability_m_s2;
  const double gyro_tol = 5.0 * model.GyroNoiseSigma_rad_s(1000.0) / std::sqrt(n) +
                          3.0 * model.gyro_bias_instability_rad_s;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.accel_mean[i], accel_expected[i], accel_tol) << i;
    EXPECT_NEAR(s.gyro_mean[i], run.errors.gyro_turn_on_bias_rad_s[i], gyro_tol) << i;
  }
}

TEST(SensorModels, WhiteNoiseOnlyKeepsTheNoiseAndDropsEveryBiasAndScaleError) {
  const SensorModel model = WhiteNoiseOnly(BmiModel());
  const SimulatedRun run = Simulate(MakeScenario("still"), model, 3);
  const Spread s = Measure(run.samples);
  const double n = static_cast<double>(run.samples.size());
  const double accel_sigma =
      std::hypot(model.AccelNoiseSigma_m_s2(1000.0), model.accel_lsb_m_s2 / std::sqrt(12.0));
  const double gyro_sigma =
      std::hypot(model.GyroNoiseSigma_rad_s(1000.0), model.gyro_lsb_rad_s / std::sqrt(12.0));
  EXPECT_EQ(run.errors.gyro_turn_on_bias_rad_s, Vector3d::Zero());
  EXPECT_EQ(run.errors.accel_turn_on_bias_m_s2, Vector3d::Zero());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.accel[i] / accel_sigma, 1.0, 0.03) << i;
    EXPECT_NEAR(s.gyro[i] / gyro_sigma, 1.0, 0.03) << i;
    // Rest means are exactly g and zero up to the noise: no bias, scale factor or misalignment.
    EXPECT_NEAR(s.accel_mean[i], i == 2 ? kG : 0.0, 5.0 * accel_sigma / std::sqrt(n)) << i;
    EXPECT_NEAR(s.gyro_mean[i], 0.0, 5.0 * gyro_sigma / std::sqrt(n)) << i;
  }
  EXPECT_GT(BmiModel().gyro_turn_on_bias_rad_s, 0.0);  // the full model does have them
}

TEST(SensorModels, PerRunDrawsStayWithinTheirDatasheetBounds) {
  for (const auto& model : {Stim300Model(), BmiModel()}) {
    double largest_sf = 0.0;
    double largest_bias = 0.0;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      const ImuSimulator sim(MakeScenario("still"), model, seed);
      const SensorErrors& e = sim.errors();
      for (int i = 0; i < 3; ++i) {
        ASSERT_LE(std::fabs(e.gyro_m(i, i) - 1.0), model.gyro_scale_factor);
        ASSERT_LE(std::fabs(e.accel_m(i, i) - 1.0), model.accel_scale_factor);
        ASSERT_LE(std::fabs(e.gyro_turn_on_bias_rad_s[i]), model.gyro_turn_on_bias_rad_s);
        ASSERT_LE(std::fabs(e.accel_turn_on_bias_m_s2[i]), model.accel_turn_on_bias_m_s2);
        largest_sf = std::max(largest_sf, std::fabs(e.gyro_m(i, i) - 1.0));
        largest_bias = std::max(largest_bias, std::fabs(e.accel_turn_on_bias_m_s2[i]));
        for (int j = 0; j < 3; ++j) {
          if (i == j) continue;
          ASSERT_LE(std::fabs(e.gyro_m(i, j)), model.gyro_misalignment_rad);
          ASSERT_LE(std::fabs(e.accel_m(i, j)), model.accel_misalignment_rad);
        }
      }
    }
    // The draws use the whole range, not a sliver of it.
    EXPECT_GT(largest_sf, 0.9 * model.gyro_scale_factor) << model.name;
    EXPECT_GT(largest_bias, 0.9 * model.accel_turn_on_bias_m_s2) << model.name;
  }
}

TEST(SensorModels, InRunBiasIsAGaussMarkovProcessWithTheConfiguredSigmaAndTime) {
  SensorModel model = IdealModel();
  model.gyro_bias_instability_rad_s = 0.01;
  model.gyro_bias_corr_time_s = 0.5;
  Trajectory rest;
  rest.Rest(2000.0);  // 4000 correlation times: the lag-tau estimate is good to about 0.02
  ImuSimulator sim(rest, model, 11, SimulatorOptions{100.0, 0});
  std::vector<double> b;
  core::ImuSample s;
  while (sim.Next(&s, nullptr)) b.push_back(s.gyro_rad_s.x());
  const int lag = 50;  // one correlation time at 100 Hz
  double var = 0.0;
  double cov = 0.0;
  for (std::size_t i = 0; i + lag < b.size(); ++i) {
    var += b[i] * b[i];
    cov += b[i] * b[i + lag];
  }
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(b.size())), 0.01, 0.001);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 0.05);
}

TEST(ImuSimulator, SameSeedGivesBitIdenticalSamples) {
  for (const auto& model : {Stim300Model(), BmiModel()}) {
    const SimulatedRun a = Simulate(MakeScenario("vertical_circle"), model, 1234);
    const SimulatedRun b = Simulate(MakeScenario("vertical_circle"), model, 1234);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      ASSERT_EQ(a.samples[i].t_ns, b.samples[i].t_ns);
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(test::Bits(a.samples[i].accel_m_s2[k]), test::Bits(b.samples[i].accel_m_s2[k]));
        ASSERT_EQ(test::Bits(a.samples[i].gyro_rad_s[k]), test::Bits(b.samples[i].gyro_rad_s[k]));
      }
    }
    EXPECT_EQ(test::Digest(a.samples), test::Digest(b.samples));
  }
}

TEST(ImuSimulator, DifferentSeedsGiveDifferentSamples) {
  for (const auto& model : {Stim300Model(), BmiModel()}) {
    const SimulatedRun a = Simulate(MakeScenario("forward_1m"), model, 1);
    const SimulatedRun b = Simulate(MakeScenario("forward_1m"), model, 2);
    std::size_t equal = 0;
    for (std::size_t i = 0; i < a.samples.size(); ++i) {
      equal += a.samples[i].accel_m_s2.x() == b.samples[i].accel_m_s2.x();
    }
    EXPECT_LT(equal, a.samples.size() / 20) << model.name;
    EXPECT_NE(a.errors.accel_turn_on_bias_m_s2, b.errors.accel_turn_on_bias_m_s2);
  }
}

// The output is fixed by the seed on every platform: these digests were recorded on x86-64
// Linux (GCC); a failure elsewhere means the simulator is not portable there.
TEST(ImuSimulator, OutputIsPinnedBitForBitAcrossPlatforms) {
  EXPECT_EQ(test::Digest(Simulate(MakeScenario("forward_1m"), Stim300Model(), 42).samples),
            3225235715956675892ULL);
  EXPECT_EQ(
      test::Digest(Simulate(MakeScenario("vertical_circle", Tilted()), BmiModel(), 7).samples),
      7466769279215836697ULL);
}

TEST(ImuSimulator, TimestampsAreStrictlyIncreasingAndExact) {
  const Trajectory traj = MakeScenario("forward_1m");
  for (double rate : {1000.0, 400.0, 333.0, 1000.0 / 3.0, 2000.0}) {
    SimulatorOptions options;
    options.rate_hz = rate;
    options.t0_ns = 1'700'000'000'123'456'789LL;
    ImuSimulator sim(traj, IdealModel(), 1, options);
    core::ImuSample s;
    TruthState t;
    std::uint64_t k = 0;
    std::int64_t previous = 0;
    while (sim.Next(&s, &t)) {
      // round(k * 1e9 / rate): exact in long double for these k (k * 1e9 < 2^64).
      const long double exact = static_cast<long double>(k) * 1e9L / static_cast<long double>(rate);
      const auto expected = options.t0_ns + static_cast<std::int64_t>(std::floor(exact + 0.5L));
      ASSERT_EQ(s.t_ns, expected) << rate << " k = " << k;
      if (k > 0) {
        ASSERT_GT(s.t_ns, previous);
      }
      ASSERT_EQ(t.t_s, static_cast<double>(s.t_ns - options.t0_ns) / 1e9);
      previous = s.t_ns;
      ++k;
    }
    // The samples cover the whole trajectory: the last is within one period of its end.
    const double last_s = static_cast<double>(previous - options.t0_ns) / 1e9;
    EXPECT_LE(last_s, traj.duration_s());
    EXPECT_GT(last_s, traj.duration_s() - 1.0 / rate);
    EXPECT_EQ(k, sim.sample_count());
  }
  EXPECT_EQ(ImuSimulator(traj, IdealModel(), 1).sample_count(), 13001u);  // 0 .. 13 s at 1 kHz
}

TEST(ImuSimulator, SampleOffsetsAreExactForIntegralRatesAtAnyIndex) {
  EXPECT_EQ(SampleOffsetNs(1000.0, 0), 0);
  EXPECT_EQ(SampleOffsetNs(1000.0, 123456789012ULL), 123456789012000000LL);
  EXPECT_EQ(SampleOffsetNs(3.0, 1), 333333333);
  EXPECT_EQ(SampleOffsetNs(3.0, 2), 666666667);
  EXPECT_EQ(SampleOffsetNs(3.0, 3'000'000'000ULL), 1'000'000'000'000'000'000LL);
  EXPECT_EQ(SampleOffsetNs(3.0, 3'000'000'001ULL), 1'000'000'000'333'333'333LL);
  EXPECT_EQ(SampleOffsetNs(400.0, 1), 2500000);
}

TEST(SensorModels, OutputsAreWholeMultiplesOfTheQuantisationStep) {
  const SensorModel model = BmiModel();
  const SimulatedRun run = Simulate(MakeScenario("angular_vertical"), model, 8);
  std::vector<double> distinct_gyro_x;
  for (const auto& s : run.samples) {
    for (int i = 0; i < 3; ++i) {
      const double a = s.accel_m_s2[i] / model.accel_lsb_m_s2;
      const double g = s.gyro_rad_s[i] / model.gyro_lsb_rad_s;
      ASSERT_NEAR(a, std::round(a), 1e-9);
      ASSERT_NEAR(g, std::round(g), 1e-9);
    }
    distinct_gyro_x.push_back(s.gyro_rad_s.x());
  }
  std::sort(distinct_gyro_x.begin(), distinct_gyro_x.end());
  distinct_gyro_x.erase(std::unique(distinct_gyro_x.begin(), distinct_gyro_x.end()),
                        distinct_gyro_x.end());
  for (std::size_t i = 1; i < distinct_gyro_x.size(); ++i) {
    ASSERT_GE(distinct_gyro_x[i] - distinct_gyro_x[i - 1], 0.999 * model.gyro_lsb_rad_s);
  }
}

TEST(SensorModels, OutputSaturatesAtTheRange) {
  Trajectory fast;
  fast.Rest(0.1).Spin(Eigen::Vector3d::UnitZ(), AxisFrame::kBody, 50.0, 0.5, 0.2).Rest(0.1);
  const SensorModel model = BmiModel();  // +-2000 deg/s = 34.9 rad/s
  const SimulatedRun run = Simulate(fast, model, 4);
  double largest = 0.0;
  for (const auto& s : run.samples) largest = std::max(largest, std::fabs(s.gyro_rad_s.z()));
  EXPECT_NEAR(largest, model.gyro_range_rad_s, model.gyro_lsb_rad_s);
}

TEST(SensorModels, TheThreeModelsAreFoundByName) {
  EXPECT_EQ(SensorNames(), (std::vector<std::string>{"stim300", "bmi", "ideal"}));
  for (const auto& name : SensorNames()) {
    const auto model = SensorByName(name);
    ASSERT_TRUE(model.has_value()) << name;
    EXPECT_EQ(model->name, name);
    EXPECT_FALSE(model->source.empty());
    EXPECT_EQ(ValidateSensorModel(*model), "") << name;
    EXPECT_EQ(model->rate_hz, 1000.0);
  }
  EXPECT_FALSE(SensorByName("mpu6050").has_value());
}

TEST(SensorModels, InvalidModelsAreRejectedNamingEveryProblem) {
  SensorModel model = BmiModel();
  model.gyro_noise_density_rad_s_rthz = -1.0;
  model.accel_bias_corr_time_s = 0.0;
  const std::string problems = ValidateSensorModel(model);
  EXPECT_NE(problems.find("gyro_noise_density_rad_s_rthz = -1"), std::string::npos);
  EXPECT_NE(problems.find("accel_bias_corr_time_s = 0"), std::string::npos);
  EXPECT_THROW(ImuSimulator(MakeScenario("still"), model, 1), std::invalid_argument);
  SimulatorOptions bad_rate;
  bad_rate.rate_hz = -5.0;
  EXPECT_THROW(ImuSimulator(MakeScenario("still"), IdealModel(), 1, bad_rate),
               std::invalid_argument);
}

TEST(ImuSimulator, NextReportsTheEndWithoutTouchingItsArguments) {
  Trajectory t;
  t.Rest(0.002);
  ImuSimulator sim(t, IdealModel(), 1);
  core::ImuSample s;
  int n = 0;
  while (sim.Next(&s, nullptr)) ++n;
  EXPECT_EQ(n, 3);
  s.t_ns = -7;
  EXPECT_FALSE(sim.Next(&s, nullptr));
  EXPECT_EQ(s.t_ns, -7);
}

}  // namespace
}  // namespace imupos::sim
