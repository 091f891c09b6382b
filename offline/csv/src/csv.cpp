#include "imupos/csv/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <sstream>

#include "imupos/core/conventions.hpp"

namespace imupos::csv {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool ParseDouble(const std::string& cell, double* value) {
  if (cell.empty()) return false;
  const char* begin = cell.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  // The whole cell: "9.8\0garbage" stops strtod at the NUL, and is no number.
  if (end != begin + cell.size()) return false;
  *value = v;  // strtod accepts nan/inf spellings; out-of-range values become +-inf
  return true;
}

std::string Where(const std::string& path, std::size_t line) {
  return path + ":" + std::to_string(line) + ": ";
}

// A cell as a message quotes it: at most 40 characters, control characters escaped.
std::string Quote(const std::string& cell) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < cell.size() && i < kMax; ++i) {
    const auto u = static_cast<unsigned char>(cell[i]);
    if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += cell[i];
    }
  }
  if (cell.size() > kMax) out += "... (" + std::to_string(cell.size()) + " characters)";
  return out;
}

// Lines ended by LF, CR LF or a lone CR (old Mac files), one at a time; ended() says whether
// the last line read had a line end (a file cut mid-line has none).
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool Next(std::string* line) {
    if (piece_ >= pieces_.size() && !Fill()) return false;
    *line = std::move(pieces_[piece_]);
    ++piece_;
    // Every piece but the last was ended by a lone CR.
    ended_ = piece_ < pieces_.size() || last_ended_;
    return true;
  }
  bool ended() const { return ended_; }

 private:
  bool Fill() {
    std::string text;
    if (!std::getline(in_, text)) return false;
    last_ended_ = !in_.eof();                    // getline stopped at an LF
    if (!text.empty() && text.back() == '\r') {  // CR LF, or a CR at the very end
      text.pop_back();
      last_ended_ = true;
    }
    pieces_.clear();
    piece_ = 0;
    std::size_t begin = 0;
    for (std::size_t cr; (cr = text.find('\r', begin)) != std::string::npos; begin = cr + 1) {
      pieces_.push_back(text.substr(begin, cr - begin));
    }
    pieces_.push_back(text.substr(begin));
    return true;
  }
  std::istream& in_;
  std::vector<std::string> pieces_;
  std::size_t piece_ = 0;
  bool last_ended_ = true;
  bool ended_ = true;
};

// The pose columns of TRAJ.csv, every file's first twelve.
const std::vector<std::string> kPoseColumnNames = {
    "t_s", "px_m", "py_m", "pz_m", "vx_m_s", "vy_m_s", "vz_m_s", "qw", "qx", "qy", "qz", "still"};
constexpr const char* kPoseColumns = "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still";

// Shortest text that reads back to the same double.
void PutDouble(std::ostream& os, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  os.write(buf, res.ptr - buf);
}

}  // namespace

std::optional<std::size_t> NumericCsv::Column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  return std::nullopt;
}

bool ReadNumericCsv(const std::string& path, const std::vector<std::string>& required_columns,
                    NumericCsv* out, std::string* error) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    *error = path + ": is a directory, not a CSV file";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open for reading";
    return false;
  }
  *out = NumericCsv{};
  LineReader lines(in);
  std::string line;
  std::size_t line_no = 0;
  while (lines.Next(&line)) {
    ++line_no;
    if (!Trim(line).empty()) break;
  }
  if (Trim(line).empty()) {
    *error = path + ": empty file (a header line is required)";
    return false;
  }
  // A UTF-8 byte order mark before the first column name is no part of it.
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  out->header = Split(line);
  std::string missing;
  for (const auto& col : required_columns) {
    if (!out->Column(col)) missing += (missing.empty() ? "" : ", ") + col;
  }
  if (!missing.empty()) {
    *error = Where(path, line_no) + "header lacks column(s) " + missing;
    return false;
  }
  const std::size_t width = out->header.size();
  std::vector<bool> required(width, false);
  for (const auto& col : required_columns) required[*out->Column(col)] = true;
  while (lines.Next(&line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    if (!lines.ended()) {
      *error = Where(path, line_no) +
               "the last line has no line end: the file ends mid-line (cut short?)";
      return false;
    }
    const auto cells = Split(line);
    if (cells.size() < width) {
      *error = Where(path, line_no) + "expected " + std::to_string(width) + " cells, found " +
               std::to_string(cells.size());
      return false;
    }
    std::vector<double> row(width);
    for (std::size_t i = 0; i < width; ++i) {
      if (ParseDouble(cells[i], &row[i])) continue;
      if (!required[i]) {
        // Extra columns are ignored: one that is not numeric reads as NaN.
        row[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      *error = Where(path, line_no) + "column " + out->header[i] + ": '" + Quote(cells[i]) +
               "' is not a number";
      return false;
    }
    out->rows.push_back(std::move(row));
    out->line_numbers.push_back(line_no);
  }
  if (in.bad()) {
    *error = path + ": read error";
    return false;
  }
  return true;
}

std::int64_t SecondsToNs(double t_s) {
  if (!std::isfinite(t_s) || std::fabs(t_s) > 9.2e9) return INT64_MIN;  // marks a bad time
  return static_cast<std::int64_t>(std::llround(t_s * 1e9));
}

bool ReadImuCsv(const std::string& path, std::vector<core::ImuSample>* samples,
                std::string* error) {
  static const std::vector<std::string> kCols = {"t_s", "ax", "ay", "az", "gx", "gy", "gz"};
  NumericCsv csv;
  if (!ReadNumericCsv(path, kCols, &csv, error)) return false;
  std::size_t idx[7];
  for (std::size_t i = 0; i < 7; ++i) idx[i] = *csv.Column(kCols[i]);
  samples->clear();
  samples->reserve(csv.rows.size());
  for (const auto& r : csv.rows) {
    core::ImuSample s;
    s.t_ns = SecondsToNs(r[idx[0]]);
    s.accel_m_s2 = {r[idx[1]], r[idx[2]], r[idx[3]]};
    s.gyro_rad_s = {r[idx[4]], r[idx[5]], r[idx[6]]};
    samples->push_back(s);
  }
  return true;
}

void WriteImuCsvHeader(std::ostream& os) { os << "t_s,ax,ay,az,gx,gy,gz\n"; }

void WriteImuCsvRow(std::ostream& os, const core::ImuSample& s) {
  char t[40];
  // Integer nanoseconds written exactly as seconds with 9 decimals.
  const std::int64_t sec = s.t_ns / 1000000000;
  std::int64_t ns = s.t_ns % 1000000000;
  if (ns < 0) ns = -ns;
  std::snprintf(t, sizeof t, "%s%lld.%09lld", (s.t_ns < 0 && sec == 0) ? "-" : "",
                static_cast<long long>(sec), static_cast<long long>(ns));
  os << t;
  for (int i = 0; i < 3; ++i) {
    os << ',';
    PutDouble(os, s.accel_m_s2[i]);
  }
  for (int i = 0; i < 3; ++i) {
    os << ',';
    PutDouble(os, s.gyro_rad_s[i]);
  }
  os << '\n';
}

TrajRow ToTrajRow(const core::PoseEstimate& pose, const core::StillnessInfo& stillness) {
  TrajRow row;
  row.t_s = core::NsToS(pose.t_ns);
  row.p_nav_m = pose.p_nav_m;
  row.v_nav_m_s = pose.v_nav_m_s;
  row.q_nav_body = pose.q_nav_body;
  row.still = pose.still;
  row.valid = pose.valid;
  row.state = static_cast<int>(stillness.state);
  row.drift_age_s = pose.time_since_zupt_s;
  row.still_stat = stillness.statistic;
  row.still_threshold = stillness.threshold;
  return row;
}

std::string TrajHeader(TrajColumns columns) {
  std::string header = kPoseColumns;
  if (columns != TrajColumns::kPose) header += ",valid";
  if (columns == TrajColumns::kAll) header += ",state,drift_age_s,still_stat,still_threshold";
  return header;
}

void WriteTrajRow(std::ostream& os, TrajColumns columns, const TrajRow& row) {
  PutDouble(os, row.t_s);
  const double v[10] = {row.p_nav_m.x(),    row.p_nav_m.y(),    row.p_nav_m.z(),
                        row.v_nav_m_s.x(),  row.v_nav_m_s.y(),  row.v_nav_m_s.z(),
                        row.q_nav_body.w(), row.q_nav_body.x(), row.q_nav_body.y(),
                        row.q_nav_body.z()};
  for (double x : v) {
    os << ',';
    PutDouble(os, x);
  }
  os << ',' << (row.still ? 1 : 0);
  if (columns != TrajColumns::kPose) os << ',' << (row.valid ? 1 : 0);
  if (columns == TrajColumns::kAll) {
    char extra[128];
    std::snprintf(extra, sizeof extra, ",%d,%.9g,%.6g,%.6g", row.state, row.drift_age_s,
                  row.still_stat, row.still_threshold);
    os << extra;
  }
  os << '\n';
}

bool TrajWriter::Open(const std::string& path) {
  out_.open(path);
  if (!out_) return false;
  out_ << TrajHeader(columns_) << '\n';
  return true;
}

void TrajWriter::Write(const TrajRow& row) {
  WriteTrajRow(out_, columns_, row);
  ++rows_;
}

bool TrajWriter::Close() {
  if (!out_.is_open()) return true;
  out_.close();
  return static_cast<bool>(out_);
}

bool ReadTrajCsv(const std::string& path, std::vector<TrajRow>* rows, std::string* error,
                 std::vector<std::size_t>* line_numbers) {
  NumericCsv csv;
  if (!ReadNumericCsv(path, kPoseColumnNames, &csv, error)) return false;
  std::size_t idx[12];
  for (std::size_t i = 0; i < 12; ++i) idx[i] = *csv.Column(kPoseColumnNames[i]);
  const auto valid = csv.Column("valid");
  const auto state = csv.Column("state");
  const auto drift = csv.Column("drift_age_s");
  const auto stat = csv.Column("still_stat");
  const auto thr = csv.Column("still_threshold");
  rows->clear();
  rows->reserve(csv.rows.size());
  for (const auto& r : csv.rows) {
    TrajRow t;
    t.t_s = r[idx[0]];
    t.p_nav_m = {r[idx[1]], r[idx[2]], r[idx[3]]};
    t.v_nav_m_s = {r[idx[4]], r[idx[5]], r[idx[6]]};
    t.q_nav_body = Eigen::Quaterniond(r[idx[7]], r[idx[8]], r[idx[9]], r[idx[10]]);
    t.still = r[idx[11]] != 0.0;
    if (valid) t.valid = r[*valid] != 0.0;
    if (state) t.state = static_cast<int>(r[*state]);
    if (drift) t.drift_age_s = r[*drift];
    if (stat) t.still_stat = r[*stat];
    if (thr) t.still_threshold = r[*thr];
    rows->push_back(t);
  }
  if (line_numbers != nullptr) *line_numbers = csv.line_numbers;
  return true;
}

}  // namespace imupos::csv
