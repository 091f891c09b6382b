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

// The streaming reader under ReadImuCsv: one row at a time, the end told from an error.
TEST(ImuCsvReader, DeliversTheRowsOneByOneInFileOrderThenSaysTheEnd) {
  const std::string p = TempFile("stream.csv",
                                 "t_s,ax,ay,az,gx,gy,gz\n"
                                 "0,1,2,3,4,5,6\n"
                                 "\n"
                                 "0.001,7,8,9,10,11,12\n"
                                 "0.002,13,14,15,16,17,18\n");
  ImuCsvReader reader;
  std::string err;
  ASSERT_TRUE(reader.Open(p, &err)) << err;
  EXPECT_TRUE(reader.ok());
  EXPECT_FALSE(reader.at_end());
  EXPECT_EQ(reader.rows(), 0u);
  const std::size_t lines[] = {2, 4, 5};
  core::ImuSample s;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(reader.Next(&s, &err)) << i << ": " << err;
    const double v = 6.0 * i;
    EXPECT_EQ(s.t_ns, 1'000'000 * i);
    EXPECT_EQ(s.accel_m_s2, Eigen::Vector3d(v + 1, v + 2, v + 3));
    EXPECT_EQ(s.gyro_rad_s, Eigen::Vector3d(v + 4, v + 5, v + 6));
    EXPECT_EQ(reader.line(), lines[i]);
    EXPECT_EQ(reader.rows(), static_cast<std::uint64_t>(i + 1));
  }
  err = "untouched";
  EXPECT_FALSE(reader.Next(&s, &err));
  EXPECT_TRUE(reader.ok());
  EXPECT_TRUE(reader.at_end());
  EXPECT_EQ(reader.error(), "");
  EXPECT_EQ(err, "untouched");  // the end is no error
  EXPECT_FALSE(reader.Next(&s));
  EXPECT_EQ(reader.rows(), 3u);
}

TEST(ImuCsvReader, StopsAtTheFirstBadRowAndNamesItsLine) {
  const std::string p = TempFile("stream_bad.csv",
                                 "t_s,ax,ay,az,gx,gy,gz\n"
                                 "0,0,0,9.8,0,0,0\n"
                                 "0.001,0,0,9.8,0,0,0\n"
                                 "0.002,0,0,9.8,0,0,oops\n"
                                 "0.003,0,0,9.8,0,0,0\n");
  ImuCsvReader reader;
  std::string err;
  ASSERT_TRUE(reader.Open(p, &err)) << err;
  core::ImuSample s;
  ASSERT_TRUE(reader.Next(&s, &err)) << err;
  ASSERT_TRUE(reader.Next(&s, &err)) << err;
  EXPECT_EQ(s.t_ns, 1'000'000);
  EXPECT_FALSE(reader.Next(&s, &err));
  EXPECT_FALSE(reader.ok());
  EXPECT_FALSE(reader.at_end());
  EXPECT_EQ(err, reader.error());
  EXPECT_EQ(err.rfind(p + ":4: column gz: 'oops'", 0), 0u) << err;
  EXPECT_EQ(reader.line(), 4u);
  EXPECT_EQ(s.t_ns, 1'000'000);  // the sample is not touched by a bad row
  // The good row after the bad one is not read: the reader stops at the first error.
  EXPECT_FALSE(reader.Next(&s, &err));
  EXPECT_FALSE(reader.ok());
  EXPECT_EQ(reader.rows(), 2u);
}

// The same rows, once ended properly and once cut in the middle of the last number: the first
// ends, the second is an error naming the cut line, after the rows before it.
TEST(ImuCsvReader, TellsTheEndOfTheFileFromACutLastLine) {
  const std::string rows = "t_s,ax,ay,az,gx,gy,gz\r\n0,0,0,9.8,0,0,0\r\n0.01,0,0,9.8,0,0,0";
  for (const bool cut : {false, true}) {
    const std::string p =
        TempFile(cut ? "stream_cut.csv" : "stream_whole.csv", cut ? rows + ",0.0" : rows + "\r\n");
    ImuCsvReader reader;
    std::string err;
    ASSERT_TRUE(reader.Open(p, &err)) << err;
    core::ImuSample s;
    int n = 0;
    while (reader.Next(&s, &err)) ++n;
    if (cut) {
      EXPECT_EQ(n, 1);
      EXPECT_FALSE(reader.ok());
      EXPECT_FALSE(reader.at_end());
      EXPECT_NE(err.find("stream_cut.csv:3: the last line has no line end"), std::string::npos)
          << err;
    } else {
      EXPECT_EQ(n, 2);
      EXPECT_TRUE(reader.ok());
      EXPECT_TRUE(reader.at_end());
    }
  }
}

TEST(ImuCsvReader, AFileThatCannotBeReadFailsAtOpenAndDeliversNothing) {
  const std::string header = TempFile("stream_header.csv", "t_s,ax,ay,az,gx,gy\n0,0,0,0,0,0\n");
  for (const std::string& p :
       {::testing::TempDir() + "/stream-does-not-exist.csv", ::testing::TempDir(), header}) {
    ImuCsvReader reader;
    std::string err;
    EXPECT_FALSE(reader.Open(p, &err)) << p;
    EXPECT_EQ(err.rfind(p + ":", 0), 0u) << err;
    EXPECT_EQ(reader.error(), err);
    EXPECT_FALSE(reader.ok());
    EXPECT_FALSE(reader.at_end());
    core::ImuSample s;
    EXPECT_FALSE(reader.Next(&s));
    EXPECT_EQ(reader.rows(), 0u);
  }
  const std::string no_gz = TempFile("stream_header.csv", "t_s,ax,ay,az,gx,gy\n");
  ImuCsvReader reader;
  std::string err;
  EXPECT_FALSE(reader.Open(no_gz, &err));
  EXPECT_NE(err.find("stream_header.csv:1: header lacks column(s) gz"), std::string::npos) << err;
  ImuCsvReader unopened;
  core::ImuSample s;
  EXPECT_FALSE(unopened.Next(&s));
  EXPECT_FALSE(unopened.ok());
  EXPECT_FALSE(unopened.error().empty());
}

// The reader reads the file through a buffer of 64 KiB: a CR LF whose CR ends one fill and whose
// LF starts the next is one line end, and lines go on being counted right across fills, for LF,
// CR LF and lone CR files alike.
TEST(ImuCsvReader, CountsLinesRightAcrossItsReadBuffer) {
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    std::string text = "t_s,ax,ay,az,gx,gy,gz,pad" + eol;
    std::size_t rows = 0;
    auto add = [&](const std::string& pad) {
      text += std::to_string(rows) + ".5,0,0,9.8,0,0,0," + pad + eol;
      ++rows;
    };
    const std::size_t boundary = std::size_t{1} << 16;
    while (text.size() + 200 < boundary) add(std::string(rows % 17, 'p'));
    // This row's line end starts at the last byte of the first fill.
    const std::string prefix = std::to_string(rows) + ".5,0,0,9.8,0,0,0,";
    add(std::string(boundary - 1 - text.size() - prefix.size(), 'q'));
    ASSERT_EQ(text[boundary - 1], eol[0]);
    while (text.size() < 3 * boundary) add(std::string(rows % 13, 'p'));
    const std::string p = TempFile("stream_fills.csv", text);
    ImuCsvReader reader;
    std::string err;
    ASSERT_TRUE(reader.Open(p, &err)) << err;
    core::ImuSample s;
    std::size_t n = 0;
    while (reader.Next(&s, &err)) {
      ASSERT_EQ(s.t_ns, static_cast<std::int64_t>(n) * 1'000'000'000 + 500'000'000) << n;
      ASSERT_EQ(reader.line(), n + 2);
      ++n;
    }
    EXPECT_TRUE(reader.at_end()) << err;
    EXPECT_EQ(n, rows);
  }
}

// A line longer than any row can be is refused, naming it, rather than held in memory (a file of
// one line: no line ends, or not a CSV file at all).
TEST(ImuCsvReader, RefusesALineLongerThanAnyRowNamingIt) {
  const std::string p = TempFile("stream_long.csv", "t_s,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n" +
                                                        std::string(kMaxLineLength + 1, '7') +
                                                        "\n0.01,0,0,9.8,0,0,0\n");
  ImuCsvReader reader;
  std::string err;
  ASSERT_TRUE(reader.Open(p, &err)) << err;
  core::ImuSample s;
  EXPECT_TRUE(reader.Next(&s, &err)) << err;
  EXPECT_FALSE(reader.Next(&s, &err));
  EXPECT_FALSE(reader.ok());
  EXPECT_LT(err.size(), 200u);
  EXPECT_NE(err.find("stream_long.csv:3: a line longer than"), std::string::npos) << err;
  // A line of exactly that length is read like any other (its long cell an extra column).
  const std::string row = "0,0,0,9.8,0,0,0,";
  const std::string q =
      TempFile("stream_long_ok.csv", "t_s,ax,ay,az,gx,gy,gz,note\n" + row +
                                         std::string(kMaxLineLength - row.size(), 'x') + "\n");
  std::vector<core::ImuSample> samples;
  ASSERT_TRUE(ReadImuCsv(q, &samples, &err)) << err.substr(0, 200);
  EXPECT_EQ(samples.size(), 1u);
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

TEST(TrajCsv, AStateThatIsNotAMotionStateIsRefusedNamingTheLine) {
  // A state cell of NaN or 3e9 was cast to int: undefined behaviour (found by fuzzing).
  const std::string header = TrajHeader(TrajColumns::kAll);
  for (const char* state : {"nan", "3e9", "1.5", "-2"}) {
    const std::string p = ::testing::TempDir() + "/traj_state.csv";
    std::ofstream(p) << header << "\n0,0,0,0,0,0,0,1,0,0,0,1,1,1,0,1,3\n0,0,0,0,0,0,0,1,0,0,0,1,1,"
                     << state << ",0,1,3\n";
    std::vector<TrajRow> rows;
    std::string err;
    EXPECT_FALSE(ReadTrajCsv(p, &rows, &err)) << state;
    EXPECT_NE(err.find(":3: column state must be 0, 1 or 2 (or -1: none)"), std::string::npos)
        << err;
  }
}

}  // namespace
}  // namespace imupos::csv
