#include "imupos/csv/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>

#include "imupos/core/conventions.hpp"

namespace imupos::csv {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool IsBlank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

// The cells between commas, each trimmed: a line with n commas has n + 1 cells.
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t begin = 0;
  for (std::size_t comma; (comma = line.find(',', begin)) != std::string::npos; begin = comma + 1) {
    cells.push_back(Trim(line.substr(begin, comma - begin)));
  }
  cells.push_back(Trim(line.substr(begin)));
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

// Lines ended by LF, CR LF or a lone CR (old Mac files), one at a time, read through a buffer
// of its own: a line is held once, and one longer than kMaxLineLength is not held at all
// (too_long()). ended() says whether the last line read had a line end (a file cut mid-line has
// none).
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in), buf_(std::size_t{1} << 16) {}
  bool Next(std::string* line) {
    line->clear();
    too_long_ = false;
    bool any = false;  // a character of this line was read
    for (;;) {
      if (pos_ == len_ && !Fill()) {
        ended_ = false;
        return any;
      }
      if (skip_lf_) {  // the LF of a CR LF
        skip_lf_ = false;
        if (buf_[pos_] == '\n') {
          ++pos_;
          continue;
        }
      }
      const char* begin = buf_.data() + pos_;
      const char* end = buf_.data() + len_;
      const char* stop = std::find_if(begin, end, [](char c) { return c == '\n' || c == '\r'; });
      const auto n = static_cast<std::size_t>(stop - begin);
      if (line->size() + n > kMaxLineLength) {
        too_long_ = true;
        ended_ = false;
        return true;
      }
      line->append(begin, n);
      pos_ += n;
      any = any || n > 0;
      if (stop != end) {
        skip_lf_ = *stop == '\r';
        ++pos_;
        ended_ = true;
        return true;
      }
    }
  }
  bool ended() const { return ended_; }
  bool too_long() const { return too_long_; }

 private:
  bool Fill() {
    in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    len_ = static_cast<std::size_t>(in_.gcount());
    pos_ = 0;
    return len_ > 0;
  }
  std::istream& in_;
  std::vector<char> buf_;
  std::size_t pos_ = 0, len_ = 0;
  bool skip_lf_ = false;
  bool ended_ = true;
  bool too_long_ = false;
};

// The rows of a numeric CSV one at a time, with every rule of ReadNumericCsv: the one reader
// under ReadNumericCsv, ReadTrajCsv, ImuCsvReader and ReadImuCsv. Neither copied nor moved (the
// line reader holds the stream).
class NumericRows {
 public:
  NumericRows() = default;
  NumericRows(const NumericRows&) = delete;
  NumericRows& operator=(const NumericRows&) = delete;

  // Opens the file and reads the header; false (error() says why) on failure.
  bool Open(const std::string& path, const std::vector<std::string>& required_columns) {
    path_ = path;
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      return Fail(path + ": is a directory, not a CSV file");
    in_.open(path, std::ios::binary);
    if (!in_) return Fail(path + ": cannot open for reading");
    std::string line;
    bool found = false;
    while (lines_.Next(&line)) {
      ++line_no_;
      if (lines_.too_long()) return TooLong();
      if (!IsBlank(line)) {
        found = true;
        break;
      }
    }
    if (!found) return Fail(path + ": empty file (a header line is required)");
    // A UTF-8 byte order mark before the first column name is no part of it.
    if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    header_ = Split(line);
    std::string missing;
    for (const auto& col : required_columns) {
      if (!Column(col)) missing += (missing.empty() ? "" : ", ") + col;
    }
    if (!missing.empty()) return Fail(Where(path, line_no_) + "header lacks column(s) " + missing);
    required_.assign(header_.size(), false);
    for (const auto& col : required_columns) required_[*Column(col)] = true;
    open_ = true;
    return true;
  }

  // The next row (header().size() cells) into *row: true. False at the end of the file (ok()
  // stays true) or at the first bad row (ok() false, error() "FILE:LINE: problem"); after false,
  // false again.
  bool Next(std::vector<double>* row) {
    if (!open_ || done_) return false;
    while (lines_.Next(&line_)) {
      ++line_no_;
      if (lines_.too_long()) return TooLong();
      if (IsBlank(line_)) continue;
      if (!lines_.ended()) {
        return Fail(Where(path_, line_no_) +
                    "the last line has no line end: the file ends mid-line (cut short?)");
      }
      const auto cells = Split(line_);
      const std::size_t width = header_.size();
      if (cells.size() < width) {
        return Fail(Where(path_, line_no_) + "expected " + std::to_string(width) +
                    " cells, found " + std::to_string(cells.size()));
      }
      row->resize(width);
      for (std::size_t i = 0; i < width; ++i) {
        if (ParseDouble(cells[i], &(*row)[i])) continue;
        if (!required_[i]) {
          // Extra columns are ignored: one that is not numeric reads as NaN.
          (*row)[i] = std::numeric_limits<double>::quiet_NaN();
          continue;
        }
        return Fail(Where(path_, line_no_) + "column " + header_[i] + ": '" + Quote(cells[i]) +
                    "' is not a number");
      }
      return true;
    }
    if (in_.bad()) return Fail(Where(path_, line_no_ + 1) + "read error");
    done_ = true;
    return false;
  }

  bool ok() const { return open_ && error_.empty(); }
  bool at_end() const { return ok() && done_; }
  const std::string& error() const { return error_; }
  std::size_t line() const { return line_no_; }
  const std::vector<std::string>& header() const { return header_; }
  std::optional<std::size_t> Column(const std::string& name) const {
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] == name) return i;
    }
    return std::nullopt;
  }

 private:
  bool Fail(std::string error) {
    error_ = std::move(error);
    done_ = true;
    return false;
  }
  bool TooLong() {
    return Fail(Where(path_, line_no_) + "a line longer than " + std::to_string(kMaxLineLength) +
                " characters: no CSV row (a file without line ends?)");
  }
  std::string path_;
  std::ifstream in_;
  LineReader lines_{in_};
  std::string line_;  // the current line, its buffer kept from row to row
  std::vector<std::string> header_;
  std::vector<bool> required_;
  std::size_t line_no_ = 0;
  bool open_ = false;
  bool done_ = false;
  std::string error_;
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
  NumericRows rows;
  if (!rows.Open(path, required_columns)) {
    *error = rows.error();
    return false;
  }
  NumericCsv csv;
  csv.header = rows.header();
  std::vector<double> row;
  while (rows.Next(&row)) {
    csv.rows.push_back(row);
    csv.line_numbers.push_back(rows.line());
  }
  if (!rows.ok()) {
    *error = rows.error();
    return false;
  }
  *out = std::move(csv);
  return true;
}

std::int64_t SecondsToNs(double t_s) {
  if (!std::isfinite(t_s) || std::fabs(t_s) > 9.2e9) return INT64_MIN;  // marks a bad time
  return static_cast<std::int64_t>(std::llround(t_s * 1e9));
}

struct ImuCsvReader::Impl {
  NumericRows rows;
  std::size_t column[7] = {};  // of t_s, ax, ay, az, gx, gy, gz
  std::vector<double> row;
  std::uint64_t delivered = 0;
};

ImuCsvReader::ImuCsvReader() : impl_(std::make_unique<Impl>()) {}
ImuCsvReader::~ImuCsvReader() = default;
ImuCsvReader::ImuCsvReader(ImuCsvReader&&) noexcept = default;
ImuCsvReader& ImuCsvReader::operator=(ImuCsvReader&&) noexcept = default;

bool ImuCsvReader::Open(const std::string& path, std::string* error) {
  static const std::vector<std::string> kCols = {"t_s", "ax", "ay", "az", "gx", "gy", "gz"};
  impl_ = std::make_unique<Impl>();
  if (!impl_->rows.Open(path, kCols)) {
    if (error != nullptr) *error = impl_->rows.error();
    return false;
  }
  for (std::size_t i = 0; i < 7; ++i) impl_->column[i] = *impl_->rows.Column(kCols[i]);
  return true;
}

bool ImuCsvReader::Next(core::ImuSample* sample, std::string* error) {
  if (!impl_) return false;  // moved from
  Impl& m = *impl_;
  if (!m.rows.Next(&m.row)) {
    if (error != nullptr && !m.rows.error().empty()) *error = m.rows.error();
    return false;
  }
  const std::vector<double>& r = m.row;
  const std::size_t* c = m.column;
  *sample = core::ImuSample{};
  sample->t_ns = SecondsToNs(r[c[0]]);
  sample->accel_m_s2 = {r[c[1]], r[c[2]], r[c[3]]};
  sample->gyro_rad_s = {r[c[4]], r[c[5]], r[c[6]]};
  ++m.delivered;
  return true;
}

bool ImuCsvReader::ok() const { return impl_ && impl_->rows.ok(); }
bool ImuCsvReader::at_end() const { return impl_ && impl_->rows.at_end(); }
const std::string& ImuCsvReader::error() const {
  static const std::string kNotOpen = "no file open";
  if (!impl_ || (impl_->rows.error().empty() && !impl_->rows.ok())) return kNotOpen;
  return impl_->rows.error();
}
std::size_t ImuCsvReader::line() const { return impl_ ? impl_->rows.line() : 0; }
std::uint64_t ImuCsvReader::rows() const { return impl_ ? impl_->delivered : 0; }

bool ReadImuCsv(const std::string& path, std::vector<core::ImuSample>* samples,
                std::string* error) {
  ImuCsvReader reader;
  if (!reader.Open(path, error)) return false;
  std::vector<core::ImuSample> read;
  core::ImuSample s;
  while (reader.Next(&s)) read.push_back(s);
  if (!reader.ok()) {
    *error = reader.error();
    return false;
  }
  *samples = std::move(read);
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
  std::vector<TrajRow> out;
  out.reserve(csv.rows.size());
  for (std::size_t k = 0; k < csv.rows.size(); ++k) {
    const auto& r = csv.rows[k];
    TrajRow t;
    t.t_s = r[idx[0]];
    t.p_nav_m = {r[idx[1]], r[idx[2]], r[idx[3]]};
    t.v_nav_m_s = {r[idx[4]], r[idx[5]], r[idx[6]]};
    t.q_nav_body = Eigen::Quaterniond(r[idx[7]], r[idx[8]], r[idx[9]], r[idx[10]]);
    t.still = r[idx[11]] != 0.0;
    if (valid) t.valid = r[*valid] != 0.0;
    if (state) {
      // A motion state 0, 1 or 2, or -1 (none: what a row without one is written with); a cast
      // of NaN or 3e9 to int was undefined (found by fuzzing).
      const double s = r[*state];
      if (!(s == -1.0 || s == 0.0 || s == 1.0 || s == 2.0)) {
        if (error != nullptr) {
          *error = path + ":" + std::to_string(csv.line_numbers[k]) +
                   ": column state must be 0, 1 or 2 (or -1: none)";
        }
        return false;
      }
      t.state = static_cast<int>(s);
    }
    if (drift) t.drift_age_s = r[*drift];
    if (stat) t.still_stat = r[*stat];
    if (thr) t.still_threshold = r[*thr];
    out.push_back(t);
  }
  *rows = std::move(out);
  if (line_numbers != nullptr) *line_numbers = csv.line_numbers;
  return true;
}

}  // namespace imupos::csv
