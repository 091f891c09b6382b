#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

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
    out << kTrajColumns << ",extra\n";
    WriteTrajFields(out, row);
    out << ",5\n";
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
