// imupos-replay: runs the per-device estimator over a recorded IMU.csv and writes the causal
// trajectory, one row per accepted sample: exactly what the service would publish live.
//
// Exit codes: 0 done; 1 input/output file problem; 2 usage or configuration error.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "imupos/config/config.hpp"
#include "imupos/core/estimator.hpp"
#include "imupos/csv/csv.hpp"

namespace {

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

struct Args {
  std::string config, input, output;
  bool print_config = false;
};

bool ParseArgs(int argc, char** argv, Args* a, std::string* err) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) {
        *err = k + " needs a value";
        return false;
      }
      *out = argv[++i];
      return true;
    };
    if (k == "--config") {
      if (!value(&a->config)) return false;
    } else if (k == "--input") {
      if (!value(&a->input)) return false;
    } else if (k == "--output") {
      if (!value(&a->output)) return false;
    } else if (k == "--print-config") {
      a->print_config = true;
    } else if (k == "--help" || k == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      *err = "unknown argument '" + k + "'";
      return false;
    }
  }
  if (!a->print_config && (a->input.empty() || a->output.empty())) {
    *err = "--input and --output are required";
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imupos;
  Args args;
  std::string err;
  if (!ParseArgs(argc, argv, &args, &err)) {
    std::cerr << "imupos-replay: " << err << "\n\n" << kUsage;
    return 2;
  }
  config::Config cfg;
  if (!args.config.empty()) {
    const config::LoadResult loaded = config::LoadFile(args.config);
    for (const auto& notice : loaded.notices) std::cerr << "imupos-replay: " << notice << "\n";
    if (!loaded.ok) {
      std::cerr << "imupos-replay: configuration " << args.config << " rejected:\n";
      for (const auto& e : loaded.errors) std::cerr << "  " << e << "\n";
      return 2;
    }
    cfg = loaded.config;
  }
  if (args.print_config) {
    std::cout << config::ToYaml(cfg);
    if (args.input.empty()) return 0;
  }

  std::vector<core::ImuSample> samples;
  if (!csv::ReadImuCsv(args.input, &samples, &err)) {
    std::cerr << "imupos-replay: " << err << "\n";
    return 1;
  }
  std::ofstream out(args.output);
  if (!out) {
    std::cerr << "imupos-replay: " << args.output << ": cannot open for writing\n";
    return 1;
  }
  out << csv::kTrajColumns << ",valid,state,drift_age_s,still_stat,still_threshold\n";

  core::DeviceEstimator estimator(cfg.estimator);
  // Estimate first (timed on its own), then write: the speed figure is the estimator's.
  struct Out {
    core::PoseEstimate pose;
    core::StillnessInfo still;
  };
  std::vector<Out> results;
  results.reserve(samples.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : samples) {
    if (estimator.Step(s).accepted()) results.push_back({estimator.pose(), estimator.stillness()});
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  struct Period {
    double start_s, end_s;
  };
  std::vector<Period> rests;
  bool in_rest = false;
  for (const Out& r : results) {
    const core::PoseEstimate& pose = r.pose;
    const core::StillnessInfo& st = r.still;
    csv::TrajRow row;
    row.t_s = core::NsToS(pose.t_ns);
    row.p_nav_m = pose.p_nav_m;
    row.v_nav_m_s = pose.v_nav_m_s;
    row.q_nav_body = pose.q_nav_body;
    row.still = pose.still;
    csv::WriteTrajFields(out, row);
    char extra[128];
    std::snprintf(extra, sizeof extra, ",%d,%d,%.9g,%.6g,%.6g\n", pose.valid ? 1 : 0,
                  static_cast<int>(st.state), pose.time_since_zupt_s, st.statistic, st.threshold);
    out << extra;
    const bool rest_now = st.state == core::MotionState::kStill;
    if (rest_now && !in_rest) rests.push_back({row.t_s, row.t_s});
    if (rest_now) rests.back().end_s = row.t_s;
    in_rest = rest_now;
  }
  out.flush();
  if (!out) {
    std::cerr << "imupos-replay: " << args.output << ": write failed\n";
    return 1;
  }

  const core::SampleCounters& c = estimator.counters();
  std::fprintf(stderr, "imupos-replay: %s\n", args.input.c_str());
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
  return 0;
}
