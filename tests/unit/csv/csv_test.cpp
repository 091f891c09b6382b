#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"

namespace imupos::csv {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ImuCsv, FindsColumnsByNameInAnyOrderAndIgnoresExtras) {
  const std::string p = TempFile("order.csv",
                                 "gz,extra,t_s,ax,ay,az,gx,gy\n"
                                 "0.3,99,0.0025,1,2,3,0.1,0.2\n");
  std::vector<core::ImuSample> s;
  std::string err;
  ASSERT_TRUE(ReadImuCsv(p, &s, &err)) << err;
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].t_ns, 2'500'000);
  EXPECT_EQ(s[0].accel_m_s2, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s[0].gyro_rad_s, Eigen::Vector3d(0.1, 0.2, 0.3));
}

TEST(ImuCsv, NamesTheLineAndProblemOfAMalformedFile) {
  std::vector<core::ImuSample> s;
  std::string err;
  const std::string p =
      TempFile("bad.csv", "t_s,ax,ay,az,gx,gy,gz\n0,1,2,3,4,5,6\n0.1,1,x,3,4,5,6\n");
  EXPECT_FALSE(ReadImuCsv(p, &s, &err));
  EXPECT_NE(err.find("bad.csv:3:"), std::string::npos) << err;
  EXPECT_NE(err.find("ay"), std::string::npos) << err;
  const std::string q = TempFile("short.csv", "t_s,ax,ay,az,gx,gy,gz\n0,1,2\n");
  EXPECT_FALSE(ReadImuCsv(q, &s, &err));
  EXPECT_NE(err.find("short.csv:2:"), std::string::npos) << err;
  const std::string h = TempFile("header.csv", "t,ax,ay,az\n");
  EXPECT_FALSE(ReadImuCsv(h, &s, &err));
  EXPECT_NE(err.find("t_s"), std::string::npos) << err;
  EXPECT_FALSE(ReadImuCsv(::testing::TempDir() + "/does-not-exist.csv", &s, &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

// Each of these was accepted silently or failed wrongly before (issue 16's replay probes).
TEST(ImuCsv, ANulInACellIsNoNumberAndTheMessageNamesItsLine) {
  const std::string text = std::string("t_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8\0garbage,0,0,0\n", 46);
  const std::string p = TempFile("nul.csv", text);
  std::vector<core::ImuSample> s;
  std::string err;
  EXPECT_FALSE(ReadImuCsv(p, &s, &err));
  EXPECT_NE(err.find("nul.csv:2: column az"), std::string::npos) << err;
  EXPECT_NE(err.find("\\x00"), std::string::npos) << err;  // shown escaped
}

TEST(ImuCsv, ALastLineWithoutALineEndIsRefusedAsCut) {
  const std::string p = TempFile("cut.csv", "t_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.01,0,0,9.");
  std::vector<core::ImuSample> s;
  std::string err;
  EXPECT_FALSE(ReadImuCsv(p, &s, &err));
  EXPECT_NE(err.find("cut.csv:3:"), std::string::npos) << err;
  EXPECT_NE(err.find("no line end"), std::string::npos) << err;
}

TEST(ImuCsv, ANonNumericExtraColumnIsIgnoredAsTheReadmeSays) {
  const std::string p =
      TempFile("text_extra.csv", "t_s,ax,ay,az,gx,gy,gz,note\n0,0,0,9.8,0,0,0,standing\n");
  std::vector<core::ImuSample> s;
  std::string err;
  ASSERT_TRUE(ReadImuCsv(p, &s, &err)) << err;
  EXPECT_EQ(s.size(), 1u);
}

TEST(ImuCsv, AByteOrderMarkAndCrOrCrLfLineEndsAreRead) {
  std::vector<core::ImuSample> s;
  std::string err;
  const std::string bom =
      TempFile("bom.csv", "\xEF\xBB\xBFt_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n");
  ASSERT_TRUE(ReadImuCsv(bom, &s, &err)) << err;
  EXPECT_EQ(s.size(), 1u);
  const std::string cr =
      TempFile("cr.csv", "t_s,ax,ay,az,gx,gy,gz\r0,0,0,9.8,0,0,0\r0.01,0,0,9.8,0,0,0\r");
  ASSERT_TRUE(ReadImuCsv(cr, &s, &err)) << err;
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].t_ns, 10'000'000);
  const std::string crlf =
      TempFile("crlf.csv", "t_s,ax,ay,az,gx,gy,gz\r\n0,0,0,9.8,0,0,0\r\n0.01,1,0,9.8,0,0,0\r\n");
  ASSERT_TRUE(ReadImuCsv(crlf, &s, &err)) << err;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].accel_m_s2.x(), 1.0);
}

TEST(ImuCsv, AHugeCellIsCutInTheMessageAndADirectoryIsNamedAsOne) {
  std::vector<core::ImuSample> s;
  std::string err;
  const std::string p = TempFile(
      "huge.csv", "t_s,ax,ay,az,gx,gy,gz\n0,0,0," + std::string(1 << 20, 'x') + ",0,0,0\n");
  EXPECT_FALSE(ReadImuCsv(p, &s, &err));
  EXPECT_LT(err.size(), 400u);
  EXPECT_NE(err.find("(1048576 characters)"), std::string::npos) << err.substr(0, 200);
  EXPECT_FALSE(ReadImuCsv(::testing::TempDir(), &s, &err));
  EXPECT_NE(err.find("is a directory"), std::string::npos) << err;
}

TEST(ImuCsv, NonFiniteCellsArePassedOnForTheEstimatorToReject) {
  const std::string p = TempFile("nan.csv", "t_s,ax,ay,az,gx,gy,gz\n0,nan,0,9.8,0,0,inf\n");
  std::vector<core::ImuSample> s;
  std::string err;
  ASSERT_TRUE(ReadImuCsv(p, &s, &err)) << err;
  EXPECT_FALSE(s[0].accel_m_s2.allFinite());
}

TEST(TrajCsv, WrittenFieldsReadBackExactly) {
  TrajRow row;
  row.t_s = 12.345678901;
  row.p_nav_m = {0.1, -2.0 / 3.0, 1e-17};
  row.v_nav_m_s = {1.0 / 7.0, 0, -0.5};
  row.q_nav_body = Eigen::Quaterniond(0.9, 0.1, -0.3, std::sqrt(1 - 0.81 - 0.01 - 0.09));
  row.still = true;
  const std::string path = ::testing::TempDir() + "/traj.csv";
  {
    std::ofstream out(path);
    out << TrajHeader(TrajColumns::kPose) << ",extra\n";
    std::ostringstream line;
    WriteTrajRow(line, TrajColumns::kPose, row);
    std::string text = line.str();
    text.insert(text.size() - 1, ",5");
    out << text;
  }
  std::vector<TrajRow> rows;
  std::string err;
  ASSERT_TRUE(ReadTrajCsv(path, &rows, &err)) << err;
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].t_s, row.t_s);
  EXPECT_EQ(rows[0].p_nav_m, row.p_nav_m);
  EXPECT_EQ(rows[0].v_nav_m_s, row.v_nav_m_s);
  EXPECT_EQ(rows[0].q_nav_body.coeffs(), row.q_nav_body.coeffs());
  EXPECT_TRUE(rows[0].still);
  // Columns the file does not have keep their defaults.
  EXPECT_TRUE(rows[0].valid);
  EXPECT_EQ(rows[0].state, -1);
  EXPECT_TRUE(std::isnan(rows[0].drift_age_s));
  EXPECT_TRUE(std::isnan(rows[0].still_stat));
}

// The three layouts a file can have, each a leading part of the whole one.
TEST(TrajCsv, HeadersArePrefixesOfTheWholeLayout) {
  const std::string pose = "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still";
  EXPECT_EQ(TrajHeader(TrajColumns::kPose), pose);
  EXPECT_EQ(TrajHeader(TrajColumns::kPoseValid), pose + ",valid");
  EXPECT_EQ(TrajHeader(TrajColumns::kAll),
            pose + ",valid,state,drift_age_s,still_stat,still_threshold");
}

// An estimator output through the one conversion, the writer and the reader: every column
// back, the detector's values as written (6 significant digits, nan where there are none).
TEST(TrajCsv, EstimatorRowsRoundTripThroughTheWholeLayout) {
  core::PoseEstimate pose;
  pose.t_ns = 2'500'000'001;
  pose.valid = true;
  pose.p_nav_m = {1.0 / 3.0, 2, -3};
  pose.v_nav_m_s = {0.25, 0, 0};
  pose.q_nav_body = Eigen::Quaterniond(0.6, 0.8, 0, 0);
  pose.still = false;
  pose.time_since_zupt_s = 1.25;
  core::StillnessInfo stillness;
  stillness.state = core::MotionState::kMoving;
  stillness.statistic = 41.5;
  stillness.threshold = 3.0;
  std::vector<TrajRow> written = {ToTrajRow(pose, stillness), ToTrajRow(pose, stillness)};
  written[1].still_stat = kNoValue;
  written[1].still_threshold = kNoValue;
  const std::string path = ::testing::TempDir() + "/traj_all.csv";
  TrajWriter out(TrajColumns::kAll);
  ASSERT_TRUE(out.Open(path));
  for (const auto& r : written) out.Write(r);
  ASSERT_TRUE(out.Close());
  EXPECT_EQ(out.rows(), 2u);
  std::vector<TrajRow> rows;
  std::vector<std::size_t> lines;
  std::string err;
  ASSERT_TRUE(ReadTrajCsv(path, &rows, &err, &lines)) << err;
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(lines, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(rows[0].t_s, core::NsToS(pose.t_ns));
  EXPECT_EQ(rows[0].p_nav_m, pose.p_nav_m);
  EXPECT_TRUE(rows[0].valid);
  EXPECT_FALSE(rows[0].still);
  EXPECT_EQ(rows[0].state, static_cast<int>(core::MotionState::kMoving));
  EXPECT_EQ(rows[0].drift_age_s, 1.25);
  EXPECT_EQ(rows[0].still_stat, 41.5);
  EXPECT_EQ(rows[0].still_threshold, 3.0);
  EXPECT_TRUE(std::isnan(rows[1].still_stat));
  EXPECT_TRUE(std::isnan(rows[1].still_threshold));
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  std::getline(in, line);
  const std::string tail = ",0,1,2,1.25,nan,nan";  // still, valid, state, drift age, detector
  ASSERT_GT(line.size(), tail.size());
  EXPECT_EQ(line.substr(line.size() - tail.size()), tail) << line;
}

TEST(ImuCsv, WrittenSamplesReadBackExactly) {
  core::ImuSample s;
  s.t_ns = 1'234'567'891;
  s.accel_m_s2 = {0.1, 9.80665, -1.0 / 3.0};
  s.gyro_rad_s = {1e-5, -0.25, 2.0 / 7.0};
  const std::string path = ::testing::TempDir() + "/imu_rt.csv";
  {
    std::ofstream out(path);
    WriteImuCsvHeader(out);
    WriteImuCsvRow(out, s);
  }
  std::vector<core::ImuSample> back;
  std::string err;
  ASSERT_TRUE(ReadImuCsv(path, &back, &err)) << err;
  EXPECT_EQ(back[0].t_ns, s.t_ns);
  EXPECT_EQ(back[0].accel_m_s2, s.accel_m_s2);
  EXPECT_EQ(back[0].gyro_rad_s, s.gyro_rad_s);
}

}  // namespace
}  // namespace imupos::csv
