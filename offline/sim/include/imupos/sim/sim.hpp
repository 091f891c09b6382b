// imupos::sim — an IMU simulator with exact truth, for tests and the imupos-sim tool. Not part
// of the service. Start with scenarios.hpp (named moves), sensor_model.hpp (datasheet error
// models), imu_simulator.hpp (samples plus truth) and truth_rows.hpp (the truth as TRAJ.csv).
#pragma once

#include "imupos/sim/det_math.hpp"
#include "imupos/sim/imu_simulator.hpp"
#include "imupos/sim/rng.hpp"
#include "imupos/sim/scenarios.hpp"
#include "imupos/sim/sensor_model.hpp"
#include "imupos/sim/trajectory.hpp"
#include "imupos/sim/truth_rows.hpp"
