// Accuracy of the estimator (default configuration) on every paper scenario and sensor class,
// for one fixed seed: these tests hold the figures docs/accuracy.md reports (50 seeds there), so
// a change that makes any of them worse is seen. Each bound is this seed's measured value with a
// 50 % margin. Where that is looser than the paper's figure (Bondarenko & Chornomorets: angle
// < 1 deg MEMS / < 0.1 deg STIM 300; position < 0.25 m / < 0.1 m on a 1 m straight move;
// off-axis up to 0.3 m on the diagonal and 2.5 m on the vertical circle and angular move), the
// row says so: those are the places the estimator does not yet beat the paper, and the report
// marks the target as missed.
//
// Two angles are held. "rotation" is the error of the rotation since alignment (what the paper's
// angle plots show); "angle" is the absolute attitude error, which for the phone-grade sensor is
// dominated by the tilt a horizontal accelerometer turn-on bias (tens of mg) causes at alignment:
// at one attitude the two cannot be told apart (docs/estimator.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <string>

#include "scenario_support.hpp"

namespace imupos::scenario_test {
namespace {

constexpr std::uint64_t kSeed = 7;

struct Bounds {
  const char* scenario;
  const char* sensor;
  double moved_max_m;       // max |error| during the run over the axes that moved (unused if none)
  double other_max_m;       // the same over the axes that did not move
  double final_norm_m;      // |error| at the final rest
  double angle_max_deg;     // largest attitude error during the run
  double rotation_max_deg;  // largest error of the rotation since alignment
};

void PrintTo(const Bounds& b, std::ostream* os) { *os << b.sensor << " " << b.scenario; }

std::string Name(const ::testing::TestParamInfo<Bounds>& info) {
  return std::string(info.param.sensor) + "_" + info.param.scenario;
}

class ScenarioAccuracy : public ::testing::TestWithParam<Bounds> {};

TEST_P(ScenarioAccuracy, WithinBounds) {
  const Bounds& b = GetParam();
  const Replay r = RunScenario(b.scenario, b.sensor, kSeed);
  const eval::SimMetrics m = eval::EvaluateSim(r.estimate, r.truth);
  ASSERT_GT(m.valid_rows, r.truth.size() / 2)
      << "the estimator was not aligned for most of the run";
  double moved = 0.0, other = 0.0;
  bool any_moved = false;
  for (int a = 0; a < 3; ++a) {
    if (m.moved[a]) {
      moved = std::max(moved, m.max_abs_error_m[a]);
      any_moved = true;
    } else {
      other = std::max(other, m.max_abs_error_m[a]);
    }
  }
  std::printf(
      "MEASURED %s %s moved_max %.4f other_max %.4f final_norm %.4f angle_max %.4f "
      "angle_final %.4f rotation_max %.4f still %.3f moving %.3f\n",
      b.sensor, b.scenario, moved, other, m.final_error_norm_m, m.max_angle_deg, m.final_angle_deg,
      m.max_rotation_error_deg, m.still_agreement, m.moving_agreement);
  if (any_moved) {
    EXPECT_LE(moved, b.moved_max_m) << "moved axes";
  }
  EXPECT_LE(other, b.other_max_m) << "axes that did not move";
  EXPECT_LE(m.final_error_norm_m, b.final_norm_m) << "final position";
  EXPECT_LE(m.max_angle_deg, b.angle_max_deg) << "attitude";
  EXPECT_LE(m.max_rotation_error_deg, b.rotation_max_deg) << "rotation since alignment";
}

// clang-format off
// Measured on seed 7; bound = measured x 1.5. "> paper" marks a bound looser than the paper.
const Bounds kBounds[] = {
  // scenario              sensor     moved  other  final  angle  rotation
  {"forward_1m",         "stim300", 0.015, 0.0074, 0.0057, 0.13,  0.059},   // angle > paper
  {"forward_back_1m",    "stim300", 0.015, 0.0087, 0.006, 0.13,  0.059},   // angle > paper
  {"diagonal_return_1m", "stim300", 0.015, 0.0051, 0.0062, 0.13,  0.057},   // angle > paper
  {"vertical_circle",    "stim300", 0.021, 0.062, 0.025, 0.13,  0.06},   // angle > paper
  {"angular_vertical",   "stim300", 0.0,   0.072, 0.059, 0.14,  0.2},   // angle, rotation > paper
  {"forward_1m",         "bmi",     0.025, 0.022, 0.028, 2.7,   0.14},   // angle > paper
  {"forward_back_1m",    "bmi",     0.032, 0.033, 0.022, 2.7,   0.14},   // angle > paper
  {"diagonal_return_1m", "bmi",     0.032, 0.033, 0.022, 2.7,   0.14},   // angle > paper
  {"vertical_circle",    "bmi",     0.028, 0.14,  0.035, 2.7,   0.14},   // angle > paper
  {"angular_vertical",   "bmi",     0.0,   8.9,   6,     2.9,   1.1},   // other, final, angle, rotation > paper
};
// clang-format on
INSTANTIATE_TEST_SUITE_P(Paper, ScenarioAccuracy, ::testing::ValuesIn(kBounds), Name);

}  // namespace
}  // namespace imupos::scenario_test
