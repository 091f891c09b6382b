#include <gtest/gtest.h>

#include <cmath>

#include "imupos/eval/metrics.hpp"
#include "imupos/eval/naive.hpp"
#include "imupos/sim/sim.hpp"

namespace imupos::eval {
namespace {

// With an ideal sensor the naive strapdown is only integration error: the 1 m move must come out
// within a millimetre, and a tilted start must be levelled.
TEST(NaiveStrapdown, IdealSensorFollowsTheTruth) {
  sim::ScenarioOptions o;
  o.roll_rad = 0.2;
  o.pitch_rad = -0.1;
  const auto run = sim::Simulate(sim::MakeScenario("diagonal_return_1m", o), sim::IdealModel(), 1);
  const auto est = NaiveStrapdown(run.samples);
  ASSERT_EQ(est.size(), run.samples.size());
  const SimMetrics m = EvaluateSim(est, sim::TruthRows(run));
  EXPECT_LT(m.max_abs_error_m.maxCoeff(), 1e-3);
  EXPECT_LT(m.max_angle_deg, 1e-3);
}

// A constant accelerometer bias after the alignment window is integrated twice (no ZUPT):
// 0.5 b t^2. A restart at t0 sets the velocity to zero and re-levels, which removes it.
TEST(NaiveStrapdown, IntegratesABiasTwiceAndRestartsFromRest) {
  std::vector<core::ImuSample> s;
  for (int k = 0; k <= 400; ++k) {  // 100 Hz, 4 s at rest
    core::ImuSample x;
    x.t_ns = k * 10'000'000LL;
    x.accel_m_s2 = {k * 0.01 > 1.0 ? 0.01 : 0.0, 0.0, 9.8};
    s.push_back(x);
  }
  const auto plain = NaiveStrapdown(s);
  EXPECT_NEAR(plain.back().p_nav_m.x(), 0.5 * 0.01 * 3.0 * 3.0, 2e-4);
  NaiveOptions restart;
  restart.restart_times_s = {3.0};
  const auto re = NaiveStrapdown(s, restart);
  const double x3 = re[300].p_nav_m.x();
  EXPECT_NEAR(re.back().p_nav_m.x() - x3, 0.0, 1e-9);  // levelled on the biased rest
  NaiveOptions vel_only = restart;
  vel_only.realign_at_restarts = false;
  const auto v = NaiveStrapdown(s, vel_only);
  EXPECT_NEAR(v.back().p_nav_m.x() - v[300].p_nav_m.x(), 0.5 * 0.01 * 1.0, 2e-4);
}

TEST(NaiveStrapdown, SkipsUnusableSamples) {
  std::vector<core::ImuSample> s(5);
  for (int k = 0; k < 5; ++k) {
    s[k].t_ns = k * 1'000'000LL;
    s[k].accel_m_s2 = {0, 0, 9.8};
  }
  s[2].accel_m_s2.x() = std::nan("");
  s[3].t_ns = s[1].t_ns;  // backwards
  EXPECT_EQ(NaiveStrapdown(s).size(), 3u);
  EXPECT_TRUE(NaiveStrapdown({}).empty());
}

}  // namespace
}  // namespace imupos::eval
