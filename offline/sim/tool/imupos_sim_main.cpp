// imupos-sim: writes a simulated IMU recording (the replay input, IMU.csv layout) and its exact
// truth (TRAJ.csv layout) for a named scenario and sensor model.
//
// Exit codes: 0 done, 1 an output file could not be written, 2 usage error.
#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "imupos/cli/parse.hpp"
#include "imupos/cli/program.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/sim/sim.hpp"

namespace {

namespace cli = imupos::cli;
namespace sim = imupos::sim;

constexpr const char* kUsage =
    "usage: imupos-sim --scenario NAME --sensor stim300|bmi|ideal --seed N\n"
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

const cli::Program kProgram{"imupos-sim", kUsage};

struct Options {
  bool list = false;
  std::string scenario;
  std::optional<sim::SensorModel> model;
  std::uint64_t seed = 0;
  sim::SimulatorOptions sim_options;
  sim::ScenarioOptions scenario_options;
  std::string imu_path, truth_path;
};

// The command line as option -> value (--name value or --name=value, each at most once), and
// whether --list was given.
cli::Parsed ReadArgs(int argc, char** argv, std::map<std::string, std::string>* args, bool* list) {
  // Options taking a value; --list and --help take none.
  static const char* const kValued[] = {"--scenario",  "--sensor",  "--seed",  "--imu",
                                        "--truth",     "--rate",    "--t0-ns", "--roll-deg",
                                        "--pitch-deg", "--gravity", "--errors"};
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (cli::IsHelp(arg)) return cli::Parsed::kHelp;
    if (arg == "--list") {
      *list = true;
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
    if (!known) throw cli::UsageError("unknown argument '" + arg + "'");
    if (!value) {
      if (i + 1 >= argc) throw cli::UsageError(arg + " needs a value");
      value = argv[++i];
    }
    if (args->count(arg)) throw cli::UsageError(arg + " given twice");
    (*args)[arg] = *value;
  }
  return cli::Parsed::kRun;
}

// Scenario, sensor model and seed, each checked; throws UsageError.
void ParseWhat(std::map<std::string, std::string>& args, Options* o) {
  o->scenario = args["--scenario"];
  if (!sim::IsScenario(o->scenario)) {
    std::string known;
    for (const auto& n : sim::ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
    throw cli::UsageError("--scenario " + o->scenario + ": unknown (known: " + known + ")");
  }
  o->model = sim::SensorByName(args["--sensor"]);
  if (!o->model)
    throw cli::UsageError("--sensor " + args["--sensor"] + ": use stim300, bmi or ideal");
  if (args.count("--errors")) {
    if (args["--errors"] == "white-noise") {
      o->model = sim::WhiteNoiseOnly(*o->model);
    } else if (args["--errors"] != "all") {
      throw cli::UsageError("--errors " + args["--errors"] + ": use all or white-noise");
    }
  }
  if (!cli::ParseUint64(args["--seed"], &o->seed)) {
    throw cli::UsageError("--seed " + args["--seed"] + ": must be an unsigned 64-bit integer");
  }
}

// Rate, start time, start attitude and gravity, where given; throws UsageError.
void ParseHow(std::map<std::string, std::string>& args, Options* o) {
  sim::SimulatorOptions& so = o->sim_options;
  if (args.count("--rate") &&
      (!cli::ParseDouble(args["--rate"], &so.rate_hz) || !(so.rate_hz > 0.0) || so.rate_hz > 1e6)) {
    throw cli::UsageError("--rate " + args["--rate"] + ": must be a number in (0, 1e6] (Hz)");
  }
  if (args.count("--t0-ns") && !cli::ParseInt64(args["--t0-ns"], &so.t0_ns)) {
    throw cli::UsageError("--t0-ns " + args["--t0-ns"] + ": must be an integer (ns)");
  }
  sim::ScenarioOptions& sc = o->scenario_options;
  for (const auto& [key, target] :
       {std::pair<const char*, double*>{"--roll-deg", &sc.roll_rad},
        std::pair<const char*, double*>{"--pitch-deg", &sc.pitch_rad}}) {
    if (!args.count(key)) continue;
    double deg = 0.0;
    if (!cli::ParseDouble(args[key], &deg) || std::fabs(deg) > 85.0) {
      throw cli::UsageError(std::string(key) + " " + args[key] + ": must be within +-85 (deg)");
    }
    *target = deg * sim::kRadPerDeg;
  }
  if (args.count("--gravity") &&
      (!cli::ParseDouble(args["--gravity"], &sc.gravity_m_s2) || !(sc.gravity_m_s2 > 0.0))) {
    throw cli::UsageError("--gravity " + args["--gravity"] + ": must be a positive number (m/s^2)");
  }
}

cli::Parsed ParseArgs(int argc, char** argv, Options* o) {
  std::map<std::string, std::string> args;
  if (ReadArgs(argc, argv, &args, &o->list) == cli::Parsed::kHelp) return cli::Parsed::kHelp;
  if (o->list) return cli::Parsed::kRun;
  std::string missing;
  for (const char* required : {"--scenario", "--sensor", "--seed", "--imu", "--truth"}) {
    if (!args.count(required)) missing += (missing.empty() ? "" : ", ") + std::string(required);
  }
  if (!missing.empty()) throw cli::UsageError("missing " + missing);
  ParseWhat(args, o);
  ParseHow(args, o);
  o->imu_path = args["--imu"];
  o->truth_path = args["--truth"];
  return cli::Parsed::kRun;
}

void PrintScenarios(std::ostream& os) {
  const sim::ScenarioOptions options;
  for (const auto& name : sim::ScenarioNames()) {
    const double duration_s = sim::MakeScenario(name, options).duration_s();
    os << std::left << std::setw(20) << name << " " << std::right << std::setw(4) << duration_s
       << " s  " << sim::ScenarioDescription(name, options) << "\n";
  }
}

// The effective configuration, printed before the files are written.
void PrintConfiguration(const Options& o, const sim::ImuSimulator& simulator) {
  const sim::SensorErrors& err = simulator.errors();
  const sim::ScenarioOptions& sc = o.scenario_options;
  std::cout << std::setprecision(6) << "imupos-sim: scenario " << o.scenario << " ("
            << simulator.trajectory().duration_s()
            << " s: " << sim::ScenarioDescription(o.scenario, sc) << ")\n"
            << "  sensor " << o.model->name << " (" << o.model->source << ")\n"
            << "  rate " << simulator.rate_hz() << " Hz, " << simulator.sample_count()
            << " samples, t0 " << simulator.t0_ns() << " ns, seed " << o.seed << "\n"
            << "  start roll " << sc.roll_rad / sim::kRadPerDeg << " deg, pitch "
            << sc.pitch_rad / sim::kRadPerDeg << " deg, g " << sc.gravity_m_s2 << " m/s^2\n"
            << "  drawn turn-on bias: gyro [" << err.gyro_turn_on_bias_rad_s.transpose()
            << "] rad/s, accel [" << err.accel_turn_on_bias_m_s2.transpose() << "] m/s^2\n";
}

int Run(const Options& o) {
  if (o.list) {
    PrintScenarios(std::cout);
    return cli::kExitOk;
  }
  std::optional<sim::ImuSimulator> simulator;
  try {
    simulator.emplace(sim::MakeScenario(o.scenario, o.scenario_options), *o.model, o.seed,
                      o.sim_options);
  } catch (const std::exception& e) {
    throw cli::UsageError(e.what());
  }
  std::ofstream imu(o.imu_path);
  if (!imu) throw cli::Failure(cli::kExitFailure, o.imu_path + ": cannot open for writing");
  imupos::csv::TrajWriter truth(imupos::csv::TrajColumns::kPose);
  if (!truth.Open(o.truth_path)) {
    throw cli::Failure(cli::kExitFailure, o.truth_path + ": cannot open for writing");
  }
  PrintConfiguration(o, *simulator);
  imupos::csv::WriteImuCsvHeader(imu);
  imupos::core::ImuSample sample;
  sim::TruthState state;
  while (simulator->Next(&sample, &state)) {
    imupos::csv::WriteImuCsvRow(imu, sample);
    truth.Write(sim::TruthRow(sample.t_ns, state));
  }
  imu.close();
  const bool truth_written = truth.Close();
  if (!imu) throw cli::Failure(cli::kExitFailure, o.imu_path + ": write failed");
  if (!truth_written) throw cli::Failure(cli::kExitFailure, o.truth_path + ": write failed");
  std::cout << "  wrote " << simulator->sample_count() << " rows to " << o.imu_path << " and "
            << o.truth_path << "\n";
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return cli::RunProgram(kProgram, argc, argv, ParseArgs, Run); }
