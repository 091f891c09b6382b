// A checksum of one fixed replay: any change of the estimator's output (even in the last bit)
// changes it. The recording is simulated in-process from a fixed seed (bmi, forward_back_1m,
// seed 42, default configuration), so no file is needed.
//
// When the change is intended (the estimator was tuned), update kExpectedChecksum with the value
// the failing test prints:
//   cmake --build build && build/tests/scenario/imupos_scenario_tests
//   --gtest_filter=ReplayChecksum.*
// and say in the commit message why the output changed. The hash is FNV-1a (64 bit) over the bit
// patterns of every accepted sample's t_ns, valid, still, state, position, velocity and attitude,
// so it also depends on the compiler's floating-point code generation (e.g. fused multiply-add):
// it is pinned for the project's reference build (GCC, x86-64, RelWithDebInfo).
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>

#include "imupos/core/estimator.hpp"
#include "imupos/sim/sim.hpp"

namespace imupos::scenario_test {
namespace {

constexpr std::uint64_t kExpectedChecksum =
    0x50fc1d2360fd62b7ULL;  // the de-drift's ramp over the detection lag, the 4 s tilt low-pass

class Fnv1a {
 public:
  void Bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= p[i];
      h_ *= 0x100000001b3ULL;
    }
  }
  void Double(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    Bytes(&bits, sizeof bits);
  }
  void Int(std::int64_t v) { Bytes(&v, sizeof v); }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::uint64_t ReplayChecksum(std::size_t* rows) {
  const sim::SimulatedRun run =
      sim::Simulate(sim::MakeScenario("forward_back_1m"), sim::BmiModel(), 42);
  core::DeviceEstimator estimator;
  Fnv1a h;
  *rows = 0;
  for (const auto& s : run.samples) {
    if (!estimator.Step(s).accepted()) continue;
    const core::PoseEstimate& p = estimator.pose();
    h.Int(p.t_ns);
    h.Int(p.valid ? 1 : 0);
    h.Int(p.still ? 1 : 0);
    h.Int(static_cast<int>(estimator.stillness().state));
    for (int i = 0; i < 3; ++i) h.Double(p.p_nav_m[i]);
    for (int i = 0; i < 3; ++i) h.Double(p.v_nav_m_s[i]);
    for (double c : {p.q_nav_body.w(), p.q_nav_body.x(), p.q_nav_body.y(), p.q_nav_body.z()}) {
      h.Double(c);
    }
    ++*rows;
  }
  return h.value();
}

TEST(ReplayChecksum, FixedRecordingGivesTheCommittedOutput) {
  std::size_t rows = 0;
  const std::uint64_t got = ReplayChecksum(&rows);
  EXPECT_EQ(rows, 17001u);
  char hex[32];
  std::snprintf(hex, sizeof hex, "0x%016" PRIx64 "ULL", got);
  EXPECT_EQ(got, kExpectedChecksum)
      << "the estimator's output changed. If intended, set kExpectedChecksum = " << hex << " in "
      << __FILE__ << " and say why in the commit.";
}

TEST(ReplayChecksum, IsDeterministicWithinOneProcess) {
  std::size_t a = 0, b = 0;
  EXPECT_EQ(ReplayChecksum(&a), ReplayChecksum(&b));
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace imupos::scenario_test
