// CSV files of the tools: the replay input (IMU.csv), the trajectory (TRAJ.csv, also used for
// simulator truth) and a generic numeric reader. Columns are found by name; extra ones ignored.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <iosfwd>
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
// number. Blank lines are skipped.
bool ReadNumericCsv(const std::string& path, const std::vector<std::string>& required_columns,
                    NumericCsv* out, std::string* error);

// The replay input layout: t_s,ax,ay,az,gx,gy,gz (s, m/s^2 specific force, rad/s).
// Values are passed on as read (non-finite values included): judging them is the estimator's job.
bool ReadImuCsv(const std::string& path, std::vector<core::ImuSample>* samples, std::string* error);
void WriteImuCsvHeader(std::ostream& os);
void WriteImuCsvRow(std::ostream& os, const core::ImuSample& sample);

// Seconds (as in the files) to the core's integer nanoseconds, rounded to the nearest ns.
std::int64_t SecondsToNs(double t_s);

// One row of TRAJ.csv: t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still
struct TrajRow {
  double t_s = 0.0;
  Eigen::Vector3d p_nav_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_nav_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nav_body = Eigen::Quaterniond::Identity();
  bool still = false;
};

// The header of TRAJ.csv; the tools append their extra columns after these.
extern const char* const kTrajColumns;  // "t_s,px_m,...,still"
bool ReadTrajCsv(const std::string& path, std::vector<TrajRow>* rows, std::string* error);
// Writes the fixed columns of a row (no newline), with enough digits to round-trip doubles.
void WriteTrajFields(std::ostream& os, const TrajRow& row);

}  // namespace imupos::csv
