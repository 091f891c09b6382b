// The named scenarios: the seed paper's moves (a 1 m straight move, forward and back, a diagonal
// and return, a circle and an angular move in the vertical plane) plus stillness and a slow turn.
// Every scenario starts and ends with a rest of at least 3 s, so an estimator can align and learn
// its biases first and its final error can be read at rest.
#pragma once

#include <string>
#include <vector>

#include "imupos/sim/trajectory.hpp"

namespace imupos::sim {

// Degrees to radians, for option defaults (nothing in the library takes degrees).
constexpr double kRadPerDeg = 0x1.921fb54442d18p+1 / 180.0;

struct ScenarioOptions {
  double gravity_m_s2 = kStandardGravity_m_s2;
  // Start tilt (R = Ry(pitch) Rx(roll)). There is no yaw: the nav frame's x axis is by definition
  // the horizontal projection of body x at the start, so "forward" is body x.
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double rest_before_s = 5.0;   // >= 3 s: alignment and a bias estimate before the first move
  double rest_after_s = 5.0;    // >= 3 s: the final error is read at rest
  double leg_duration_s = 3.0;  // one 1 m straight leg (a hand move: 2-4 s per metre)
  double pause_s = 1.0;         // hold at a turning point; 0 turns back without stopping
  double circle_diameter_m = 1.0;
  double circle_duration_s = 6.0;  // pi m of path: about 2 s per metre, like the legs
  double tilt_angle_rad = 45.0 * kRadPerDeg;
  double tilt_duration_s = 2.0;  // each tilt out or back
  double spin_rate_rad_s = 2.0 * kRadPerDeg;
  double spin_steady_s = 20.0;
  double spin_ramp_s = 1.0;
  double still_duration_s = 20.0;  // the whole of `still`
};

// Every problem with the options in one message ("" when valid), e.g.
// "rest_before_s = 1: must be >= 3 (s)".
std::string ValidateScenarioOptions(const ScenarioOptions& options);

// Scenario names, in a fixed order:
//   still               rest only (still_duration_s)
//   forward_1m          1 m forward (+x)
//   forward_back_1m     1 m forward, pause, 1 m back to the start
//   diagonal_return_1m  1 m along the forward-right diagonal (+x, -y), pause, back to the start
//   vertical_circle     one full circle in the right-up plane (y-z), starting to the right with
//                       the centre above the start; attitude constant
//   angular_vertical    roll about the forward (nav x) axis: to +tilt, pause, swing to -tilt,
//                       pause, back to level; the device's y-z axes move in the right-up plane,
//                       the position stays at 0
//   slow_rotation       a steady yaw turn (spin_rate_rad_s for spin_steady_s, smooth ramps):
//                       not a rest, though the accelerometer reads exactly g throughout
std::vector<std::string> ScenarioNames();
bool IsScenario(const std::string& name);
// One line describing the scenario with the given options ("" for an unknown name).
std::string ScenarioDescription(const std::string& name, const ScenarioOptions& options = {});

// Builds a scenario. Throws std::invalid_argument for an unknown name (the message lists the
// known ones) or invalid options (the message of ValidateScenarioOptions).
Trajectory MakeScenario(const std::string& name, const ScenarioOptions& options = {});

}  // namespace imupos::sim
