// The in-process pipeline of the scenario tests: simulate (imupos::sim), estimate
// (imupos::core, default configuration unless given), evaluate (imupos::eval).
#pragma once

#include <string>
#include <vector>

#include "imupos/core/estimator.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/sim/sim.hpp"

namespace imupos::scenario_test {

struct Replay {
  eval::Estimate estimate;
  std::vector<csv::TrajRow> truth;
};

inline Replay RunScenario(const std::string& scenario, const std::string& sensor,
                          std::uint64_t seed, const core::EstimatorConfig& config = {}) {
  const sim::SimulatedRun run =
      sim::Simulate(sim::MakeScenario(scenario), *sim::SensorByName(sensor), seed);
  Replay r;
  core::DeviceEstimator estimator(config);
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const sim::TruthState& t = run.truth[i];
    csv::TrajRow tr;
    tr.t_s = core::NsToS(run.samples[i].t_ns);
    tr.p_nav_m = t.p_nav_m;
    tr.v_nav_m_s = t.v_nav_m_s;
    tr.q_nav_body = t.q_nav_body;
    tr.still = t.still;
    r.truth.push_back(tr);
    if (!estimator.Step(run.samples[i]).accepted()) continue;
    const core::PoseEstimate& pose = estimator.pose();
    eval::EstimateRow e;
    e.traj.t_s = core::NsToS(pose.t_ns);
    e.traj.p_nav_m = pose.p_nav_m;
    e.traj.v_nav_m_s = pose.v_nav_m_s;
    e.traj.q_nav_body = pose.q_nav_body;
    e.traj.still = pose.still;
    e.valid = pose.valid;
    e.state = static_cast<int>(estimator.stillness().state);
    e.still_stat = estimator.stillness().statistic;
    e.still_threshold = estimator.stillness().threshold;
    r.estimate.push_back(e);
  }
  return r;
}

}  // namespace imupos::scenario_test
