// The simulator's truth as TRAJ.csv rows (imupos/csv/csv.hpp, the pose columns): what imupos-sim
// and imupos-headset --truth write and what the evaluation compares an estimate with.
#pragma once

#include <cstdint>
#include <vector>

#include "imupos/csv/csv.hpp"
#include "imupos/sim/imu_simulator.hpp"
#include "imupos/sim/trajectory.hpp"

namespace imupos::sim {

// The truth at the sample taken at t_ns. The row's time is the sample's (as the estimate's rows
// have it), not the trajectory's own TruthState::t_s, which starts at 0 whatever t0_ns is.
csv::TrajRow TruthRow(std::int64_t t_ns, const TruthState& truth);
// One row per sample of a run.
std::vector<csv::TrajRow> TruthRows(const SimulatedRun& run);

}  // namespace imupos::sim
