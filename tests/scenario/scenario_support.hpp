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
    r.truth.push_back(sim::TruthRow(run.samples[i].t_ns, run.truth[i]));
    if (!estimator.Step(run.samples[i]).accepted()) continue;
    r.estimate.push_back(csv::ToTrajRow(estimator.pose(), estimator.stillness()));
  }
  return r;
}

}  // namespace imupos::scenario_test
