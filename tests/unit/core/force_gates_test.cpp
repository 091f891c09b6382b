#include "imupos/core/force_gates.hpp"

#include <gtest/gtest.h>

#include "analytic.hpp"

namespace imupos::core {
namespace {

using test::kG;

// A detector whose verdict and mean force the test sets.
class FixedDetector final : public RestDetector {
 public:
  void Say(bool still, const Eigen::Vector3d& mean_accel_m_s2) {
    still_ = still;
    mean_ = mean_accel_m_s2;
  }
  void Update(const ImuSample& /*sample*/) noexcept override {}
  void Reset() noexcept override {}
  void SetGyroBias(const Eigen::Vector3d& /*gyro_bias_rad_s*/) noexcept override {}
  double lag_s() const noexcept override { return 0.1; }
  Eigen::Vector3d mean_accel() const noexcept override { return mean_; }
  bool force_gates_apply() const noexcept override { return true; }

 private:
  void UseNoise(double, double, double, double) noexcept override {}
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
};

constexpr std::int64_t kNsPerSecond = 1'000'000'000;
const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();

TEST(ForceGates, NoClaimOfRestIsNeverConfirmed) {
  ForceGates gates(StillnessConfig{}, true);
  FixedDetector d;
  d.Say(false, Eigen::Vector3d(0, 0, kG));
  for (MotionState state : {MotionState::kUnaligned, MotionState::kStill, MotionState::kMoving}) {
    EXPECT_FALSE(gates.Confirm(d, state, 0, 0, kLevel, kG));
  }
}

TEST(ForceGates, WhenTheyDoNotApplyEveryClaimStands) {
  ForceGates gates(StillnessConfig{}, false);
  FixedDetector d;
  d.Say(true, Eigen::Vector3d(3.0, 0, kG));  // a hard horizontal push
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, kNsPerSecond, 0, kLevel, kG));
}

TEST(ForceGates, BeforeAlignmentEveryClaimStands) {
  ForceGates gates(StillnessConfig{}, true);
  FixedDetector d;
  d.Say(true, Eigen::Vector3d(3.0, 0, kG));
  EXPECT_TRUE(gates.Confirm(d, MotionState::kUnaligned, 0, 0, kLevel, kG));
}

TEST(ForceGates, DuringMotionTheForceMustBeNearVerticalWithinTheTiltBudget) {
  StillnessConfig c;  // 0.1 m/s^2, widened by g sin(the tilt budget)
  ForceGates gates(c, true);
  FixedDetector d;
  d.Say(true, Eigen::Vector3d(0.15, 0, kG));
  // Just after levelling the limit is 0.1 m/s^2; with a budget of 6 mrad 0.1 + 9.8 * 0.006.
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 0, 0.0, kLevel, kG));
  gates.Reset();
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, 0, 0.006, kLevel, kG));
  // After a long fast motion (a budget of 0.3 rad) a real stop seen through a 0.25 rad tilt
  // error still passes.
  const Eigen::Quaterniond off(Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()));
  d.Say(true, Eigen::Vector3d(0, 0, kG));
  gates.Reset();
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 0, 0.006, off, kG));
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, 0, 0.3, off, kG));
  d.Say(true, Eigen::Vector3d(0.15, 0, kG));
  // The gyro attitude turns the force: a body tilted by 0.1 rad about y is level in nav.
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  d.Say(true, tilted.conjugate() * Eigen::Vector3d(0, 0, kG));
  gates.Reset();
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, 0, 0, tilted, kG));
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 0, 0, kLevel, kG));
}

TEST(ForceGates, AtRestAPushShowsWhileALeftOverTiltCancels) {
  ForceGates gates(StillnessConfig{}, true);
  FixedDetector d;
  // The gyro attitude is 0.05 rad off: the rest's force looks 0.49 m/s^2 horizontal in nav.
  const Eigen::Vector3d rest_force(0.05 * kG, 0, kG);
  gates.BeginRest();
  d.Say(true, rest_force);
  EXPECT_TRUE(gates.Confirm(d, MotionState::kStill, 0, 0, kLevel, kG));  // no rest samples yet
  for (int i = 0; i < 100; ++i) gates.AddRestForce(rest_force);
  EXPECT_TRUE(gates.Confirm(d, MotionState::kStill, 0, 0, kLevel, kG));
  d.Say(true, rest_force + Eigen::Vector3d(0, 0.2, 0));  // a push
  EXPECT_FALSE(gates.Confirm(d, MotionState::kStill, 0, 0, kLevel, kG));
  gates.BeginRest();  // a new rest: its mean starts over
  EXPECT_TRUE(gates.Confirm(d, MotionState::kStill, 0, 0, kLevel, kG));
}

TEST(ForceGates, ASteadyHorizontalForceDuringMotionIsBelievedAfterItsDwell) {
  StillnessConfig c;
  c.steady_force_still_s = 1.0;
  ForceGates gates(c, true);
  FixedDetector d;
  const Eigen::Vector3d seen_through_a_tilt(0.5, 0, kG);  // far beyond the 0.1 m/s^2 limit
  d.Say(true, seen_through_a_tilt);
  const std::int64_t step = kNsPerSecond / 4;
  for (int k = 0; k < 4; ++k) {
    EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, k * step, 0, kLevel, kG)) << k;
  }
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, 4 * step, 0, kLevel, kG));
  // The force moves by more than the limit: the dwell starts over.
  d.Say(true, seen_through_a_tilt + Eigen::Vector3d(0.2, 0, 0));
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 5 * step, 0, kLevel, kG));
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 8 * step, 0, kLevel, kG));
  EXPECT_TRUE(gates.Confirm(d, MotionState::kMoving, 9 * step, 0, kLevel, kG));
  // At rest (on a level rest's mean force) the steady force is no argument: the timer stops.
  gates.AddRestForce(Eigen::Vector3d(0, 0, kG));
  EXPECT_FALSE(gates.Confirm(d, MotionState::kStill, 10 * step, 0, kLevel, kG));
  EXPECT_FALSE(gates.Confirm(d, MotionState::kMoving, 11 * step, 0, kLevel, kG));
}

}  // namespace
}  // namespace imupos::core
