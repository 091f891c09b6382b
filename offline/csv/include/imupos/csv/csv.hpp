// CSV files of the tools: the replay input (IMU.csv), the trajectory (TRAJ.csv, also used for
// simulator truth: its layout is here and nowhere else) and a generic numeric reader. Columns are
// found by name; extra ones ignored.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <fstream>
#include <iosfwd>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::csv {

// A numeric table read from a CSV file with a header line. "nan" cells parse as NaN.
struct NumericCsv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // each row has header.size() cells
  std::vector<std::size_t> line_numbers;  // 1-based file line of each row
  // Index of a column by name, or nullopt.
  std::optional<std::size_t> Column(const std::string& name) const;
};

// Reads a numeric CSV. Fails (returns false, error says "FILE:LINE: problem") when the file
// cannot be opened, a required column is missing, a row has too few cells or a cell is not a
// number. Blank lines are skipped. out is left as it was when false is returned.
bool ReadNumericCsv(const std::string& path, const std::vector<std::string>& required_columns,
                    NumericCsv* out, std::string* error);

// A line longer than this is no row of any of these files (a file without line ends, or not a
// CSV file): the readers refuse it, naming its line, rather than hold it in memory.
constexpr std::size_t kMaxLineLength = std::size_t{4} << 20;

// The replay input layout: t_s,ax,ay,az,gx,gy,gz (s, m/s^2 specific force, rad/s), read one row
// at a time: the memory it needs is the same whatever the file's length. The rules are those of
// ReadNumericCsv (columns by name in any order, extra ones ignored even when not numbers, a UTF-8
// byte order mark, LF, CR LF or lone CR line ends, blank lines skipped; a required cell that is
// not a number, a NUL in it, a row with too few cells or a last line cut mid-line refused, the
// cell quoted cut to 40 characters). Values are passed on as read (non-finite values included):
// judging them is the estimator's job.
class ImuCsvReader {
 public:
  ImuCsvReader();
  ~ImuCsvReader();
  ImuCsvReader(ImuCsvReader&&) noexcept;
  ImuCsvReader& operator=(ImuCsvReader&&) noexcept;

  // Opens the file and reads its header. False (error says why, also in error()) when the file
  // is a directory, cannot be opened, is empty or its header lacks a column. Opening again
  // starts afresh.
  bool Open(const std::string& path, std::string* error);
  // The next row: true with *sample set. False at the end of the file (ok() stays true,
  // at_end() becomes true) or at the first bad row (ok() false, error() says "FILE:LINE:
  // problem", also written to *error when given); after false, every call returns false.
  bool Next(core::ImuSample* sample, std::string* error = nullptr);

  bool ok() const;      // opened, and no bad row so far
  bool at_end() const;  // every row was delivered
  const std::string& error() const;
  std::size_t line() const;    // the file line of the last row delivered, or of the error
  std::uint64_t rows() const;  // rows delivered so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole file at once (on ImuCsvReader): samples is left as it was when false is returned.
bool ReadImuCsv(const std::string& path, std::vector<core::ImuSample>* samples, std::string* error);
void WriteImuCsvHeader(std::ostream& os);
void WriteImuCsvRow(std::ostream& os, const core::ImuSample& sample);

// Seconds (as in the files) to the core's integer nanoseconds, rounded to the nearest ns.
std::int64_t SecondsToNs(double t_s);

// A cell a row does not have (a TRAJ.csv column absent from the file); written as "nan".
constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// TRAJ.csv, the trajectory file of every imupos tool: one row per sample, in the nav frame
// (conventions.hpp). Its columns, in this order:
//   t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still   the pose (TrajColumns::kPose)
//   valid                                                       an estimate's (kPoseValid)
//   state,drift_age_s,still_stat,still_threshold                the estimator's (kAll)
// A file holds the pose and, after it, none, the first or all of the others: the simulator's
// truth the pose only (imupos-sim, imupos-headset --truth), the naive baseline the pose and
// valid (imupos-naive), the estimator's outputs all (imupos-replay, imupos-listen).
enum class TrajColumns { kPose, kPoseValid, kAll };

// One row of TRAJ.csv, the whole layout. Columns a file does not have keep these defaults.
struct TrajRow {
  double t_s = 0.0;
  Eigen::Vector3d p_nav_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_nav_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nav_body = Eigen::Quaterniond::Identity();
  bool still = false;
  bool valid = true;  // aligned (core::PoseEstimate::valid); a file without it: every row
  int state = -1;     // core::MotionState as an integer, -1 when absent
  double drift_age_s = kNoValue;      // time since the last zero-velocity update
  double still_stat = kNoValue;       // the stillness detector's statistic ...
  double still_threshold = kNoValue;  // ... and the threshold it is compared with
};

// The row of one estimator output: the pose and the detector state of the same sample.
TrajRow ToTrajRow(const core::PoseEstimate& pose, const core::StillnessInfo& stillness);

// The header line (no newline) of a file with these columns.
std::string TrajHeader(TrajColumns columns);
// Writes one row (with its newline). The pose with enough digits to round-trip doubles, valid
// and state as integers, drift_age_s with 9 and the detector's values with 6 significant digits.
void WriteTrajRow(std::ostream& os, TrajColumns columns, const TrajRow& row);

// A TRAJ.csv being written: the header on Open, then one Write per row.
class TrajWriter {
 public:
  explicit TrajWriter(TrajColumns columns) : columns_(columns) {}
  // False when the file cannot be opened for writing.
  bool Open(const std::string& path);
  bool is_open() const { return out_.is_open(); }
  void Write(const TrajRow& row);
  // Flushes and closes; false when a write failed. True when the file was not open.
  bool Close();
  std::uint64_t rows() const { return rows_; }

 private:
  TrajColumns columns_;
  std::ofstream out_;
  std::uint64_t rows_ = 0;
};

// Reads a TRAJ.csv: the pose columns are required, the others read by name where present (any
// order, extra columns ignored). line_numbers, when given, gets each row's 1-based file line.
bool ReadTrajCsv(const std::string& path, std::vector<TrajRow>* rows, std::string* error,
                 std::vector<std::size_t>* line_numbers = nullptr);

}  // namespace imupos::csv
