// Runs the real imupos-sim executable and reads its files back with imupos::csv.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "imupos/csv/csv.hpp"
#include "imupos/sim/imu_simulator.hpp"
#include "imupos/sim/scenarios.hpp"

namespace imupos::sim {
namespace {

const std::string kTool = IMUPOS_SIM_TOOL;

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return ::testing::TempDir() + "imupos_sim_" + info->name() + "_" + name;
}

// Runs the tool with arguments, stdout and stderr to files; returns its exit code.
int RunTool(const std::string& args, std::string* out = nullptr) {
  const std::string out_path = TempPath("stdout.txt");
  const std::string cmd = "'" + kTool + "' " + args + " >'" + out_path + "' 2>&1";
  const int status = std::system(cmd.c_str());
  if (out) {
    std::ifstream in(out_path);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ImuposSimTool, WritesReplayInputAndTruthThatReadBackExactly) {
  const std::string imu_path = TempPath("imu.csv");
  const std::string truth_path = TempPath("truth.csv");
  ASSERT_EQ(RunTool("--scenario forward_1m --sensor bmi --seed 17 --t0-ns 5000000000 --imu '" +
                    imu_path + "' --truth '" + truth_path + "'"),
            0);
  std::vector<core::ImuSample> samples;
  std::vector<csv::TrajRow> truth;
  std::string error;
  ASSERT_TRUE(csv::ReadImuCsv(imu_path, &samples, &error)) << error;
  ASSERT_TRUE(csv::ReadTrajCsv(truth_path, &truth, &error)) << error;

  SimulatorOptions options;
  options.t0_ns = 5000000000;
  const SimulatedRun run = Simulate(MakeScenario("forward_1m"), BmiModel(), 17, options);
  ASSERT_EQ(samples.size(), run.samples.size());
  ASSERT_EQ(truth.size(), run.samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ASSERT_EQ(samples[i].t_ns, run.samples[i].t_ns) << i;
    ASSERT_EQ(samples[i].accel_m_s2, run.samples[i].accel_m_s2) << i;  // doubles round-trip
    ASSERT_EQ(samples[i].gyro_rad_s, run.samples[i].gyro_rad_s) << i;
    ASSERT_EQ(csv::SecondsToNs(truth[i].t_s), run.samples[i].t_ns) << i;
    ASSERT_EQ(truth[i].p_nav_m, run.truth[i].p_nav_m) << i;
    ASSERT_EQ(truth[i].still, run.truth[i].still) << i;
  }
  EXPECT_TRUE(truth.front().still);
  EXPECT_TRUE(truth.back().still);
  EXPECT_EQ(truth.back().p_nav_m, Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(truth.front().p_nav_m, Eigen::Vector3d::Zero());
}

TEST(ImuposSimTool, RateAndTiltOptionsAreApplied) {
  const std::string imu_path = TempPath("imu.csv");
  const std::string truth_path = TempPath("truth.csv");
  std::string out;
  ASSERT_EQ(RunTool("--scenario=still --sensor=ideal --seed=1 --rate=400 --roll-deg=10 "
                    "--imu=" +
                        imu_path + " --truth=" + truth_path,
                    &out),
            0)
      << out;
  std::vector<core::ImuSample> samples;
  std::string error;
  ASSERT_TRUE(csv::ReadImuCsv(imu_path, &samples, &error)) << error;
  ASSERT_EQ(samples.size(), 20u * 400u + 1u);
  EXPECT_EQ(samples[1].t_ns, 2500000);
  EXPECT_NEAR(samples[0].accel_m_s2.y(), kStandardGravity_m_s2 * std::sin(10 * kRadPerDeg), 1e-12);
  EXPECT_NE(out.find("rate 400 Hz"), std::string::npos) << out;
}

TEST(ImuposSimTool, HelpAndListExitZero) {
  std::string out;
  EXPECT_EQ(RunTool("--help", &out), 0);
  EXPECT_NE(out.find("usage: imupos-sim"), std::string::npos);
  EXPECT_EQ(RunTool("--list", &out), 0);
  for (const auto& name : ScenarioNames()) EXPECT_NE(out.find(name), std::string::npos) << name;
}

TEST(ImuposSimTool, UsageErrorsExitTwoWithAMessage) {
  std::string out;
  EXPECT_EQ(RunTool("--bogus", &out), 2);
  EXPECT_NE(out.find("unknown argument '--bogus'"), std::string::npos) << out;
  EXPECT_EQ(RunTool("--scenario forward_1m", &out), 2);
  EXPECT_NE(out.find("missing --sensor, --seed, --imu, --truth"), std::string::npos) << out;
  const std::string files = " --imu " + TempPath("i.csv") + " --truth " + TempPath("t.csv");
  EXPECT_EQ(RunTool("--scenario nowhere --sensor bmi --seed 1" + files, &out), 2);
  EXPECT_NE(out.find("unknown"), std::string::npos) << out;
  EXPECT_EQ(RunTool("--scenario still --sensor mpu --seed 1" + files, &out), 2);
  EXPECT_EQ(RunTool("--scenario still --sensor bmi --seed -3" + files, &out), 2);
  EXPECT_EQ(RunTool("--scenario still --sensor bmi --seed 1 --rate 0" + files, &out), 2);
  EXPECT_EQ(RunTool("--scenario still --sensor bmi --seed 1 --pitch-deg 95" + files, &out), 2);
  EXPECT_EQ(RunTool("--scenario still --sensor bmi --seed 1 --seed 2" + files, &out), 2);
  EXPECT_EQ(RunTool("--scenario still --sensor bmi --seed", &out), 2);
}

TEST(ImuposSimTool, UnwritableOutputExitsOne) {
  std::string out;
  EXPECT_EQ(RunTool("--scenario still --sensor ideal --seed 1 --imu /nonexistent/dir/i.csv "
                    "--truth " +
                        TempPath("t.csv"),
                    &out),
            1);
  EXPECT_NE(out.find("cannot open for writing"), std::string::npos) << out;
}

}  // namespace
}  // namespace imupos::sim
