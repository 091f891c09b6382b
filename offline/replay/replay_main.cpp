// imupos-replay: runs the per-device estimator over a recorded IMU.csv and writes the causal
// trajectory, one row per accepted sample: exactly what the service would publish live.
//
// Exit codes: 0 done; 1 input/output file problem; 2 usage or configuration error.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "imupos/cli/program.hpp"
#include "imupos/config/config.hpp"
#include "imupos/core/estimator.hpp"
#include "imupos/csv/csv.hpp"

namespace {

namespace cli = imupos::cli;
namespace config = imupos::config;
namespace core = imupos::core;
namespace csv = imupos::csv;

constexpr int kExitFile = cli::kExitFailure;
constexpr int kExitConfig = cli::kExitUsage;

constexpr const char* kUsage =
    "usage: imupos-replay [--config FILE] --input IMU.csv --output TRAJ.csv\n"
    "       imupos-replay [--config FILE] --print-config\n"
    "\n"
    "Runs the imupos estimator offline over IMU.csv (header with t_s,ax,ay,az,gx,gy,gz in any\n"
    "order; s, m/s^2 specific force, rad/s; sensor frame) and writes TRAJ.csv with\n"
    "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still followed by\n"
    "valid,state,drift_age_s,still_stat,still_threshold (nav frame z up, origin at the start,\n"
    "q Hamilton w first rotating body to nav). Without --config the shipped defaults are used.\n"
    "A summary goes to stderr. Exit codes: 0 ok, 1 file error, 2 usage/configuration error.\n";

const cli::Program kProgram{"imupos-replay", kUsage};

struct Args {
  std::string config, input, output;
  bool print_config = false;
};

cli::Parsed ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) throw cli::UsageError(k + " needs a value");
      *out = argv[++i];
    };
    if (k == "--config") {
      value(&a->config);
    } else if (k == "--input") {
      value(&a->input);
    } else if (k == "--output") {
      value(&a->output);
    } else if (k == "--print-config") {
      a->print_config = true;
    } else if (cli::IsHelp(k)) {
      return cli::Parsed::kHelp;
    } else {
      throw cli::UsageError("unknown argument '" + k + "'");
    }
  }
  if (!a->print_config && (a->input.empty() || a->output.empty())) {
    throw cli::UsageError("--input and --output are required");
  }
  return cli::Parsed::kRun;
}

// The configuration of --config, or the shipped defaults; false (after saying why) when rejected.
bool LoadConfig(const std::string& path, config::Config* cfg) {
  if (path.empty()) return true;
  const config::LoadResult loaded = config::LoadFile(path);
  for (const auto& notice : loaded.notices) std::cerr << "imupos-replay: " << notice << "\n";
  if (!loaded.ok) {
    std::cerr << "imupos-replay: configuration " << path << " rejected:\n";
    for (const auto& e : loaded.errors) std::cerr << "  " << e << "\n";
    return false;
  }
  *cfg = loaded.config;
  return true;
}

// The estimator's outputs for every accepted sample, and how long the estimator took.
struct Estimated {
  struct Output {
    core::PoseEstimate pose;
    core::StillnessInfo still;
  };
  std::vector<Output> outputs;
  double elapsed_s = 0.0;
};

// Estimates first (timed on its own), writing comes after: the speed figure is the estimator's.
Estimated Estimate(const std::vector<core::ImuSample>& samples, core::DeviceEstimator* estimator) {
  Estimated e;
  e.outputs.reserve(samples.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : samples) {
    if (estimator->Step(s).accepted())
      e.outputs.push_back({estimator->pose(), estimator->stillness()});
  }
  e.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

struct Period {
  double start_s, end_s;
};

// Writes TRAJ.csv and finds the rests on the way; false (after saying why) on a file error.
bool WriteTrajectory(const std::string& path, const Estimated& estimated,
                     std::vector<Period>* rests) {
  csv::TrajWriter out(csv::TrajColumns::kAll);
  if (!out.Open(path)) {
    std::cerr << "imupos-replay: " << path << ": cannot open for writing\n";
    return false;
  }
  bool in_rest = false;
  for (const auto& o : estimated.outputs) {
    const csv::TrajRow row = csv::ToTrajRow(o.pose, o.still);
    out.Write(row);
    const bool rest_now = o.still.state == core::MotionState::kStill;
    if (rest_now && !in_rest) rests->push_back({row.t_s, row.t_s});
    if (rest_now) rests->back().end_s = row.t_s;
    in_rest = rest_now;
  }
  if (!out.Close()) {
    std::cerr << "imupos-replay: " << path << ": write failed\n";
    return false;
  }
  return true;
}

// The summary on stderr: samples accepted and rejected by reason, gaps, rests, speed.
void PrintSummary(const std::string& input, const std::vector<core::ImuSample>& samples,
                  const core::SampleCounters& c, const std::vector<Period>& rests,
                  double elapsed_s) {
  std::fprintf(stderr, "imupos-replay: %s\n", input.c_str());
  std::fprintf(stderr, "  samples read      %zu\n", samples.size());
  std::fprintf(stderr, "  accepted          %llu\n", static_cast<unsigned long long>(c.accepted));
  std::fprintf(stderr, "  rejected          %llu\n",
               static_cast<unsigned long long>(c.rejected_total()));
  for (std::size_t r = 1; r < core::kSampleVerdictCount; ++r) {
    std::fprintf(stderr, "    %-15s %llu\n", core::ToString(static_cast<core::SampleVerdict>(r)),
                 static_cast<unsigned long long>(c.rejected[r]));
  }
  std::fprintf(stderr, "  gaps              %llu (re-alignments %llu)\n",
               static_cast<unsigned long long>(c.gaps),
               static_cast<unsigned long long>(c.realignments));
  std::fprintf(stderr, "  rests found       %zu:", rests.size());
  for (const auto& r : rests) std::fprintf(stderr, " %.2f-%.2f", r.start_s, r.end_s);
  std::fprintf(stderr, "\n");
  const double span_s =
      samples.size() > 1 ? core::NsToS(samples.back().t_ns - samples.front().t_ns) : 0.0;
  std::fprintf(stderr,
               "  estimator time    %.3f s for %.1f s of data (%.0fx real time, %.2f us/sample)\n",
               elapsed_s, span_s, elapsed_s > 0 ? span_s / elapsed_s : 0.0,
               samples.empty() ? 0.0 : 1e6 * elapsed_s / static_cast<double>(samples.size()));
}

int Run(const Args& args) {
  config::Config cfg;
  if (!LoadConfig(args.config, &cfg)) return kExitConfig;
  if (args.print_config) {
    std::cout << config::ToYaml(cfg);
    if (args.input.empty()) return cli::kExitOk;
  }
  std::vector<core::ImuSample> samples;
  std::string err;
  if (!csv::ReadImuCsv(args.input, &samples, &err)) {
    std::cerr << "imupos-replay: " << err << "\n";
    return kExitFile;
  }
  core::DeviceEstimator estimator(cfg.estimator);
  const Estimated estimated = Estimate(samples, &estimator);
  std::vector<Period> rests;
  if (!WriteTrajectory(args.output, estimated, &rests)) return kExitFile;
  PrintSummary(args.input, samples, estimator.counters(), rests, estimated.elapsed_s);
  const core::StillnessInfo& still = estimator.stillness();
  if (still.threshold_raised) {
    std::fprintf(stderr,
                 "  warning: stillness.a_dot_max_m_s2 = %g m/s^2 is below the noise of this "
                 "sensor's step difference at stillness.step_s %g s; the paper detector used "
                 "%.3g m/s^2 (stillness.raise_a_dot_max_to_noise)\n",
                 cfg.estimator.stillness.a_dot_max_m_s2, cfg.estimator.stillness.step_s,
                 still.threshold);
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return cli::RunProgram(kProgram, argc, argv, ParseArgs, Run); }
