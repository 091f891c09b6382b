// imupos-naive: the naive strapdown baseline of the accuracy report (see imupos/eval/naive.hpp).
// Reads IMU.csv, writes TRAJ.csv (the fixed columns plus valid = 1).
//
// Exit codes: 0 done; 1 a file could not be read or written; 2 usage error.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "imupos/csv/csv.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/eval/naive.hpp"

namespace {

constexpr const char* kUsage =
    "usage: imupos-naive --input IMU.csv --output TRAJ.csv [--align-s S]\n"
    "                    [--restart-at-onsets GT.csv [--reset-velocity-only]]\n"
    "\n"
    "Naive strapdown: roll, pitch, |g| and gyro bias from the mean of the first S s (default 1),\n"
    "quaternion propagation, gravity removed, double integration; no stillness test, no\n"
    "zero-velocity update, no bias re-estimation.\n"
    "  --restart-at-onsets GT.csv  at every motion onset of a BROAD ground truth (movement 0->1)\n"
    "                              start again from the rest: velocity zero, and roll, pitch, |g|\n"
    "                              and gyro bias from the S s before the onset (heading kept)\n"
    "  --reset-velocity-only       at those onsets only set the velocity to zero\n"
    "Exit codes: 0 ok, 1 file error, 2 usage error.\n";

int Usage(const std::string& m) {
  std::cerr << "imupos-naive: " << m << "\n\n" << kUsage;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imupos;
  std::string input, output, onsets_path;
  eval::NaiveOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--input" && has_value) {
      input = argv[++i];
    } else if (a == "--output" && has_value) {
      output = argv[++i];
    } else if (a == "--restart-at-onsets" && has_value) {
      onsets_path = argv[++i];
    } else if (a == "--reset-velocity-only") {
      options.realign_at_restarts = false;
    } else if (a == "--align-s" && has_value) {
      char* end = nullptr;
      errno = 0;
      options.align_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || errno != 0 || !(options.align_s > 0.0 && options.align_s <= 60.0)) {
        return Usage("--align-s must be a number in (0, 60] s");
      }
    } else {
      return Usage("unknown argument or missing value: '" + a + "'");
    }
  }
  if (input.empty() || output.empty()) return Usage("--input and --output are required");
  std::string err;
  if (!onsets_path.empty()) {
    std::vector<eval::GroundTruthRow> gt;
    if (!eval::ReadBroadGroundTruth(onsets_path, &gt, &err)) {
      std::cerr << "imupos-naive: " << err << "\n";
      return 1;
    }
    for (std::size_t k = 1; k < gt.size(); ++k) {
      if (gt[k].moving && !gt[k - 1].moving) options.restart_times_s.push_back(gt[k].t_s);
    }
  }
  std::vector<core::ImuSample> samples;
  if (!csv::ReadImuCsv(input, &samples, &err)) {
    std::cerr << "imupos-naive: " << err << "\n";
    return 1;
  }
  const std::vector<csv::TrajRow> rows = eval::NaiveStrapdown(samples, options);
  // Every row valid: the baseline is aligned from its first sample on.
  csv::TrajWriter out(csv::TrajColumns::kPoseValid);
  const bool opened = out.Open(output);
  for (const auto& r : rows) out.Write(r);
  if (!opened || !out.Close()) {
    std::cerr << "imupos-naive: " << output << ": cannot write\n";
    return 1;
  }
  std::cerr << "imupos-naive: " << rows.size() << " of " << samples.size() << " samples used, "
            << options.restart_times_s.size() << " restarts\n";
  return 0;
}
