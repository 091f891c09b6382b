// imupos-naive: the naive strapdown baseline of the accuracy report (see imupos/eval/naive.hpp).
// Reads IMU.csv, writes TRAJ.csv (the pose columns plus valid = 1).
//
// Exit codes: 0 done; 1 a file could not be read or written; 2 usage error.
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "imupos/cli/program.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/eval/naive.hpp"

namespace {

namespace cli = imupos::cli;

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

constexpr int kExitFile = cli::kExitFailure;

const cli::Program kProgram{"imupos-naive", kUsage};

struct Args {
  std::string input, output, onsets_path;
  imupos::eval::NaiveOptions options;
};

cli::Parsed ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool has_value = i + 1 < argc;
    if (cli::IsHelp(k)) {
      return cli::Parsed::kHelp;
    } else if (k == "--input" && has_value) {
      a->input = argv[++i];
    } else if (k == "--output" && has_value) {
      a->output = argv[++i];
    } else if (k == "--restart-at-onsets" && has_value) {
      a->onsets_path = argv[++i];
    } else if (k == "--reset-velocity-only") {
      a->options.realign_at_restarts = false;
    } else if (k == "--align-s" && has_value) {
      char* end = nullptr;
      errno = 0;
      a->options.align_s = std::strtod(argv[++i], &end);
      if (*end != '\0' || errno != 0 || !(a->options.align_s > 0.0 && a->options.align_s <= 60.0)) {
        throw cli::UsageError("--align-s must be a number in (0, 60] s");
      }
    } else {
      throw cli::UsageError("unknown argument or missing value: '" + k + "'");
    }
  }
  if (a->input.empty() || a->output.empty()) {
    throw cli::UsageError("--input and --output are required");
  }
  return cli::Parsed::kRun;
}

int Run(const Args& args) {
  imupos::eval::NaiveOptions options = args.options;
  std::string err;
  if (!args.onsets_path.empty()) {
    std::vector<imupos::eval::GroundTruthRow> gt;
    if (!imupos::eval::ReadBroadGroundTruth(args.onsets_path, &gt, &err)) {
      std::cerr << "imupos-naive: " << err << "\n";
      return kExitFile;
    }
    for (std::size_t k = 1; k < gt.size(); ++k) {
      if (gt[k].moving && !gt[k - 1].moving) options.restart_times_s.push_back(gt[k].t_s);
    }
  }
  std::vector<imupos::core::ImuSample> samples;
  if (!imupos::csv::ReadImuCsv(args.input, &samples, &err)) {
    std::cerr << "imupos-naive: " << err << "\n";
    return kExitFile;
  }
  const std::vector<imupos::csv::TrajRow> rows = imupos::eval::NaiveStrapdown(samples, options);
  // Every row valid: the baseline is aligned from its first sample on.
  imupos::csv::TrajWriter out(imupos::csv::TrajColumns::kPoseValid);
  const bool opened = out.Open(args.output);
  for (const auto& r : rows) out.Write(r);
  if (!opened || !out.Close()) {
    std::cerr << "imupos-naive: " << args.output << ": cannot write\n";
    return kExitFile;
  }
  std::cerr << "imupos-naive: " << rows.size() << " of " << samples.size() << " samples used, "
            << options.restart_times_s.size() << " restarts\n";
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return cli::RunProgram(kProgram, argc, argv, ParseArgs, Run); }
