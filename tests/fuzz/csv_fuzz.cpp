// libFuzzer target: the CSV readers of imupos::csv (offline/csv) on any file content.
//
// The input is the whole file. It is written to a temporary file and read as IMU.csv
// (ReadImuCsv) and as TRAJ.csv (ReadTrajCsv). Besides not crashing and not tripping a sanitizer:
//   - a failed read says why, prefixed with the file's path;
//   - what was read writes back (WriteImuCsvRow, WriteTrajRow) and reads again to the same values:
//     every double bit for bit (NaN as NaN), the time to within what a double of seconds holds.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "imupos/csv/csv.hpp"

namespace imupos::fuzz {
namespace {

// Two files of this process (libFuzzer's fork and jobs modes run several processes), removed at
// exit.
struct TempFiles {
  std::string input;
  std::string rewritten;
  TempFiles() {
    const std::string base =
        (std::filesystem::temp_directory_path() / ("imupos_fuzz_csv_" + std::to_string(::getpid())))
            .string();
    input = base + ".csv";
    rewritten = base + "_rewritten.csv";
  }
  ~TempFiles() {
    std::remove(input.c_str());
    std::remove(rewritten.c_str());
  }
};

const TempFiles& Files() {
  static const TempFiles files;
  return files;
}

// A new file every time: rewriting one in place (truncated to 0) makes ext4 flush it to the disk
// on close (auto_da_alloc), which makes a run wait on the disk.
void WriteFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::remove(path.c_str());
  std::FILE* file = std::fopen(path.c_str(), "wb");
  IMUPOS_FUZZ_CHECK(file != nullptr, "cannot write %s", path.c_str());
  if (size > 0) IMUPOS_FUZZ_CHECK(std::fwrite(data, 1, size, file) == size, "short write");
  IMUPOS_FUZZ_CHECK(std::fclose(file) == 0, "cannot close %s", path.c_str());
}

bool SameDouble(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool SameVector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return SameDouble(a.x(), b.x()) && SameDouble(a.y(), b.y()) && SameDouble(a.z(), b.z());
}

// A failed read names the file first ("PATH: problem" or "PATH:LINE: problem").
void CheckError(const std::string& path, const std::string& error) {
  IMUPOS_FUZZ_CHECK(error.rfind(path + ":", 0) == 0, "error without the path: '%s'", error.c_str());
}

// IMU.csv writes t_ns exactly as seconds with 9 decimals and reads it through a double: the time
// comes back within the double's resolution of those seconds (and rounding to the ns).
bool SameTime(std::int64_t written, std::int64_t read) {
  if (written == std::numeric_limits<std::int64_t>::min()) return read == written;
  const double t_s = std::fabs(static_cast<double>(written) / 1e9);
  const double ulp_s = std::nextafter(t_s, std::numeric_limits<double>::infinity()) - t_s;
  const double t_ns = std::fabs(static_cast<double>(written));
  const double ulp_ns = std::nextafter(t_ns, std::numeric_limits<double>::infinity()) - t_ns;
  const double tolerance_ns = ulp_s * 1e9 + ulp_ns + 1.0;
  return std::fabs(static_cast<double>(read) - static_cast<double>(written)) <= tolerance_ns;
}

void FuzzImu(const std::string& path) {
  std::vector<core::ImuSample> samples;
  std::string error;
  if (!csv::ReadImuCsv(path, &samples, &error)) {
    CheckError(path, error);
    return;
  }
  {
    std::remove(Files().rewritten.c_str());
    std::ofstream out(Files().rewritten, std::ios::binary);
    csv::WriteImuCsvHeader(out);
    for (const core::ImuSample& s : samples) csv::WriteImuCsvRow(out, s);
    IMUPOS_FUZZ_CHECK(static_cast<bool>(out), "cannot write %s", Files().rewritten.c_str());
  }
  std::vector<core::ImuSample> again;
  IMUPOS_FUZZ_CHECK(csv::ReadImuCsv(Files().rewritten, &again, &error),
                    "what ReadImuCsv read does not read back: %s", error.c_str());
  IMUPOS_FUZZ_CHECK(again.size() == samples.size(), "%zu samples read back as %zu", samples.size(),
                    again.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const core::ImuSample& a = samples[i];
    const core::ImuSample& b = again[i];
    IMUPOS_FUZZ_CHECK(SameTime(a.t_ns, b.t_ns), "sample %zu: t_ns %lld read back as %lld", i,
                      static_cast<long long>(a.t_ns), static_cast<long long>(b.t_ns));
    IMUPOS_FUZZ_CHECK(
        SameVector(a.accel_m_s2, b.accel_m_s2) && SameVector(a.gyro_rad_s, b.gyro_rad_s),
        "sample %zu: a value did not read back bit for bit", i);
  }
}

void FuzzTraj(const std::string& path) {
  std::vector<csv::TrajRow> rows;
  std::vector<std::size_t> lines;
  std::string error;
  if (!csv::ReadTrajCsv(path, &rows, &error, &lines)) {
    CheckError(path, error);
    return;
  }
  IMUPOS_FUZZ_CHECK(lines.size() == rows.size(), "%zu rows, %zu line numbers", rows.size(),
                    lines.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    IMUPOS_FUZZ_CHECK(lines[i] > lines[i - 1], "line numbers not increasing at row %zu", i);
  }
  {
    std::remove(Files().rewritten.c_str());
    std::ofstream out(Files().rewritten, std::ios::binary);
    out << csv::TrajHeader(csv::TrajColumns::kAll) << '\n';
    for (const csv::TrajRow& row : rows) csv::WriteTrajRow(out, csv::TrajColumns::kAll, row);
    IMUPOS_FUZZ_CHECK(static_cast<bool>(out), "cannot write %s", Files().rewritten.c_str());
  }
  std::vector<csv::TrajRow> again;
  IMUPOS_FUZZ_CHECK(csv::ReadTrajCsv(Files().rewritten, &again, &error),
                    "what ReadTrajCsv read does not read back: %s", error.c_str());
  IMUPOS_FUZZ_CHECK(again.size() == rows.size(), "%zu rows read back as %zu", rows.size(),
                    again.size());
  // The pose is written to round-trip; drift_age_s and the detector's values are written with 9
  // and 6 significant digits on purpose, so only the pose, the flags and the state are compared.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const csv::TrajRow& a = rows[i];
    const csv::TrajRow& b = again[i];
    const bool same_pose = SameDouble(a.t_s, b.t_s) && SameVector(a.p_nav_m, b.p_nav_m) &&
                           SameVector(a.v_nav_m_s, b.v_nav_m_s) &&
                           SameDouble(a.q_nav_body.w(), b.q_nav_body.w()) &&
                           SameVector(a.q_nav_body.vec(), b.q_nav_body.vec());
    IMUPOS_FUZZ_CHECK(same_pose, "row %zu (line %zu): the pose did not read back bit for bit", i,
                      lines[i]);
    IMUPOS_FUZZ_CHECK(a.still == b.still && a.valid == b.valid && a.state == b.state,
                      "row %zu (line %zu): still/valid/state did not read back", i, lines[i]);
  }
}

}  // namespace
}  // namespace imupos::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imupos::fuzz;
  WriteFile(Files().input, data, size);
  FuzzImu(Files().input);
  FuzzTraj(Files().input);
  return 0;
}
