// imupos-sim: writes a simulated IMU recording (the replay input, IMU.csv layout) and its exact
// truth (TRAJ.csv layout) for a named scenario and sensor model.
//
// Exit codes: 0 done, 1 an output file could not be written, 2 usage error.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "imupos/cli/parse.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/sim/sim.hpp"

namespace {

using imupos::cli::ParseDouble;
using imupos::cli::ParseInt64;
using imupos::cli::ParseUint64;

constexpr int kExitOk = 0;
constexpr int kExitIo = 1;
constexpr int kExitUsage = 2;

void PrintUsage(std::ostream& os) {
  os << "usage: imupos-sim --scenario NAME --sensor stim300|bmi|ideal --seed N\n"
        "                  --imu OUT_IMU.csv --truth OUT_TRUTH.csv\n"
        "                  [--rate HZ] [--t0-ns NS] [--roll-deg DEG] [--pitch-deg DEG]\n"
        "                  [--gravity M_S2] [--errors all|white-noise]\n"
        "       imupos-sim --list | --help\n"
        "\n"
        "Simulates an IMU moved along a named scenario and writes two CSV files at the same\n"
        "sample times:\n"
        "  --imu    t_s,ax,ay,az,gx,gy,gz (s, specific force m/s^2, rad/s; body frame), the\n"
        "           replay input\n"
        "  --truth  t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still: exact truth in\n"
        "           the nav frame (x forward, y left, z up; origin at the start position),\n"
        "           still = 1 in rest segments\n"
        "Options:\n"
        "  --scenario NAME   see --list\n"
        "  --sensor NAME     stim300 (tactical), bmi (consumer MEMS), ideal (no errors)\n"
        "  --seed N          unsigned 64-bit seed; the same seed gives bit-identical files\n"
        "  --rate HZ         output rate (default: the sensor's, 1000 Hz)\n"
        "  --t0-ns NS        timestamp of the first sample in ns (default 0)\n"
        "  --roll-deg DEG    start roll (default 0), within +-85\n"
        "  --pitch-deg DEG   start pitch (default 0), within +-85\n"
        "  --gravity M_S2    magnitude of gravity (default 9.80665)\n"
        "  --errors WHICH    all (default): every error of the sensor model; white-noise: its\n"
        "                    white noise, quantisation and range only (the noise floor)\n"
        "  --list            print the scenarios and exit\n"
        "  --help            print this text and exit\n"
        "Exit codes: 0 done, 1 cannot write an output file, 2 usage error.\n";
}

int UsageError(const std::string& message) {
  std::cerr << "imupos-sim: " << message << "\n(imupos-sim --help for usage)\n";
  return kExitUsage;
}

void PrintScenarios(std::ostream& os) {
  const imupos::sim::ScenarioOptions options;
  for (const auto& name : imupos::sim::ScenarioNames()) {
    const double duration_s = imupos::sim::MakeScenario(name, options).duration_s();
    os << std::left << std::setw(20) << name << " " << std::right << std::setw(4) << duration_s
       << " s  " << imupos::sim::ScenarioDescription(name, options) << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace sim = imupos::sim;
  // Options taking a value; --list and --help take none.
  static const char* const kValued[] = {"--scenario",  "--sensor",  "--seed",  "--imu",
                                        "--truth",     "--rate",    "--t0-ns", "--roll-deg",
                                        "--pitch-deg", "--gravity", "--errors"};
  std::map<std::string, std::string> args;
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      PrintUsage(std::cout);
      return kExitOk;
    }
    if (arg == "--list") {
      list = true;
      continue;
    }
    std::optional<std::string> value;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
    }
    bool known = false;
    for (const char* k : kValued) known = known || arg == k;
    if (!known) return UsageError("unknown argument '" + arg + "'");
    if (!value) {
      if (i + 1 >= argc) return UsageError(arg + " needs a value");
      value = argv[++i];
    }
    if (args.count(arg)) return UsageError(arg + " given twice");
    args[arg] = *value;
  }
  if (list) {
    PrintScenarios(std::cout);
    return kExitOk;
  }

  std::string missing;
  for (const char* required : {"--scenario", "--sensor", "--seed", "--imu", "--truth"}) {
    if (!args.count(required)) missing += (missing.empty() ? "" : ", ") + std::string(required);
  }
  if (!missing.empty()) return UsageError("missing " + missing);

  const std::string scenario = args["--scenario"];
  if (!sim::IsScenario(scenario)) {
    std::string known;
    for (const auto& n : sim::ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    return UsageError("--scenario " + scenario + ": unknown (known: " + known + ")");
  }
  std::optional<sim::SensorModel> model = sim::SensorByName(args["--sensor"]);
  if (!model) return UsageError("--sensor " + args["--sensor"] + ": use stim300, bmi or ideal");
  if (args.count("--errors")) {
    if (args["--errors"] == "white-noise") {
      model = sim::WhiteNoiseOnly(*model);
    } else if (args["--errors"] != "all") {
      return UsageError("--errors " + args["--errors"] + ": use all or white-noise");
    }
  }
  std::uint64_t seed = 0;
  if (!ParseUint64(args["--seed"], &seed)) {
    return UsageError("--seed " + args["--seed"] + ": must be an unsigned 64-bit integer");
  }
  sim::SimulatorOptions sim_options;
  sim::ScenarioOptions scenario_options;
  if (args.count("--rate") && (!ParseDouble(args["--rate"], &sim_options.rate_hz) ||
                               !(sim_options.rate_hz > 0.0) || sim_options.rate_hz > 1e6)) {
    return UsageError("--rate " + args["--rate"] + ": must be a number in (0, 1e6] (Hz)");
  }
  if (args.count("--t0-ns") && !ParseInt64(args["--t0-ns"], &sim_options.t0_ns)) {
    return UsageError("--t0-ns " + args["--t0-ns"] + ": must be an integer (ns)");
  }
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"--roll-deg", &scenario_options.roll_rad},
        std::pair<const char*, double*>{"--pitch-deg", &scenario_options.pitch_rad}}) {
    if (!args.count(key)) continue;
    double deg = 0.0;
    if (!ParseDouble(args[key], &deg) || std::fabs(deg) > 85.0) {
      return UsageError(std::string(key) + " " + args[key] + ": must be within +-85 (deg)");
    }
    *target = deg * sim::kRadPerDeg;
  }
  if (args.count("--gravity") && (!ParseDouble(args["--gravity"], &scenario_options.gravity_m_s2) ||
                                  !(scenario_options.gravity_m_s2 > 0.0))) {
    return UsageError("--gravity " + args["--gravity"] + ": must be a positive number (m/s^2)");
  }

  std::optional<sim::ImuSimulator> simulator;
  try {
    simulator.emplace(sim::MakeScenario(scenario, scenario_options), *model, seed, sim_options);
  } catch (const std::exception& e) {
    return UsageError(e.what());
  }

  const std::string imu_path = args["--imu"];
  const std::string truth_path = args["--truth"];
  std::ofstream imu(imu_path);
  if (!imu) {
    std::cerr << "imupos-sim: " << imu_path << ": cannot open for writing\n";
    return kExitIo;
  }
  imupos::csv::TrajWriter truth(imupos::csv::TrajColumns::kPose);
  if (!truth.Open(truth_path)) {
    std::cerr << "imupos-sim: " << truth_path << ": cannot open for writing\n";
    return kExitIo;
  }

  // The effective configuration, first.
  const sim::SensorErrors& err = simulator->errors();
  std::cout << std::setprecision(6) << "imupos-sim: scenario " << scenario << " ("
            << simulator->trajectory().duration_s()
            << " s: " << sim::ScenarioDescription(scenario, scenario_options) << ")\n"
            << "  sensor " << model->name << " (" << model->source << ")\n"
            << "  rate " << simulator->rate_hz() << " Hz, " << simulator->sample_count()
            << " samples, t0 " << simulator->t0_ns() << " ns, seed " << seed << "\n"
            << "  start roll " << scenario_options.roll_rad / sim::kRadPerDeg << " deg, pitch "
            << scenario_options.pitch_rad / sim::kRadPerDeg << " deg, g "
            << scenario_options.gravity_m_s2 << " m/s^2\n"
            << "  drawn turn-on bias: gyro [" << err.gyro_turn_on_bias_rad_s.transpose()
            << "] rad/s, accel [" << err.accel_turn_on_bias_m_s2.transpose() << "] m/s^2\n";

  imupos::csv::WriteImuCsvHeader(imu);
  imupos::core::ImuSample sample;
  sim::TruthState state;
  while (simulator->Next(&sample, &state)) {
    imupos::csv::WriteImuCsvRow(imu, sample);
    truth.Write(sim::TruthRow(sample.t_ns, state));
  }
  imu.close();
  const bool truth_written = truth.Close();
  if (!imu) {
    std::cerr << "imupos-sim: " << imu_path << ": write failed\n";
    return kExitIo;
  }
  if (!truth_written) {
    std::cerr << "imupos-sim: " << truth_path << ": write failed\n";
    return kExitIo;
  }
  std::cout << "  wrote " << simulator->sample_count() << " rows to " << imu_path << " and "
            << truth_path << "\n";
  return kExitOk;
}
