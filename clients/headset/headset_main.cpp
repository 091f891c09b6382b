// imupos-headset: publishes IMU readings for one or many devices on imupos/imu (or, batched, on
// imupos/imu_batch), from the simulator or from a recorded IMU.csv, paced against the samples'
// own time stamps. It plays the part of a headset (or any IMU) talking to imupos-service.
//
// Exit codes: 0 everything sent and acknowledged; 1 no reader matched in time, a write failed,
// the readers did not acknowledge, or a file could not be read or written; 2 usage error;
// 3 DDS set-up failed; 4 stopped by SIGINT/SIGTERM before the end.
#include <string>

#include "headset/options.hpp"
#include "imupos/cli/parse.hpp"
#include "imupos/cli/program.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/sim/sim.hpp"

namespace {

namespace cli = imupos::cli;
namespace sim = imupos::sim;
using imupos::cli::UsageError;
using imupos::headset::Options;

constexpr const char* kUsage =
    "usage: imupos-headset [--scenario NAME --sensor bmi|stim300|ideal --seed N [--rate HZ]\n"
    "                       [--truth OUT.csv] | --csv IMU.csv]\n"
    "                      [--devices N | --device-id ID] [--speed X] [--batch K]\n"
    "                      [--domain ID] [--qos FILE] [--dds-profile NAME] [--wait S]\n"
    "\n"
    "Publishes IMU readings to imupos-service, as a headset would.\n"
    "Source (default: the simulator, forward_back_1m with bmi, seed 1):\n"
    "  --scenario NAME  a simulator scenario (imupos-sim --list); device i uses seed N + i\n"
    "  --sensor NAME    bmi (phone-grade MEMS), stim300 (tactical), ideal (no errors)\n"
    "  --seed N         the simulator seed (default 1): the same as imupos-sim --seed N\n"
    "  --rate HZ        sample rate (default: the sensor's, 1000 Hz)\n"
    "  --truth FILE     write the simulator truth (TRAJ.csv layout, the same for every device)\n"
    "  --csv FILE       replay a recording instead (t_s,ax,ay,az,gx,gy,gz); every device sends it\n"
    "Devices:\n"
    "  --devices N      N devices headset-0 .. headset-(N-1) (default 1)\n"
    "  --device-id ID   one device with this id (at most 15 characters)\n"
    "Sending:\n"
    "  --speed X        X times real time (default 1); 0 as fast as possible\n"
    "  --batch K        K readings per message on imupos/imu_batch (1..64; default: single\n"
    "                   readings on imupos/imu)\n"
    "  --domain ID      DDS domain (default 0)\n"
    "  --qos FILE       QoS profile file (default: the shipped config/imupos_qos.xml)\n"
    "  --dds-profile NAME network (default) | network_udp | loopback | loopback_udp:\n"
    "                   where the DDS traffic may go (docs/topics.md)\n"
    "  --wait S         wait at most S s for imupos-service's reader (default 15)\n"
    "Progress goes to stderr (a bar on a terminal, plain lines otherwise), the summary to stdout.\n"
    "Exit codes: 0 all sent and acknowledged, 1 not matched / write failures / not\n"
    "acknowledged / file error, 2 usage error, 3 DDS set-up failed, 4 stopped by a signal.\n";

// Stops on SIGINT/SIGTERM (exit 4 after the summary).
const cli::Program kProgram{"imupos-headset", kUsage, true};

// The source's options (--scenario, --sensor, --seed, --rate, --truth, --csv); false for others.
bool ParseSourceOption(const std::string& k, const std::string& v, Options* a, bool* sim_given) {
  if (k == "--scenario") {
    if (!sim::IsScenario(v)) {
      std::string known;
      for (const auto& n : sim::ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
      throw UsageError("--scenario " + v + ": unknown (known: " + known + ")");
    }
    a->scenario = v;
  } else if (k == "--sensor") {
    if (!sim::SensorByName(v)) throw UsageError("--sensor " + v + ": use bmi, stim300 or ideal");
    a->sensor = v;
  } else if (k == "--seed") {
    if (!cli::ParseUint64(v, &a->seed)) {
      throw UsageError("--seed " + v + ": must be an unsigned 64-bit integer");
    }
  } else if (k == "--rate") {
    if (!cli::ParseDouble(v, &a->rate_hz) || !(a->rate_hz > 0.0) || a->rate_hz > 1e5) {
      throw UsageError("--rate " + v + ": must be in (0, 100000] Hz");
    }
  } else if (k == "--truth") {
    a->truth = v;
    return true;
  } else if (k == "--csv") {
    a->csv = v;
    return true;
  } else {
    return false;
  }
  *sim_given = true;
  return true;
}

// The devices' and the sending's options but the DDS ones; false for others.
bool ParseSendOption(const std::string& k, const std::string& v, Options* a, bool* devices_given) {
  if (k == "--devices") {
    if (!cli::ParseInt(v, 1, 1024, &a->devices)) {
      throw UsageError("--devices " + v + ": must be an integer in [1, 1024]");
    }
    *devices_given = true;
  } else if (k == "--device-id") {
    if (v.empty() || v.size() > imupos::dds::kMaxDeviceIdLength) {
      throw UsageError("--device-id " + v + ": must have 1 to 15 characters");
    }
    a->device_id = v;
  } else if (k == "--speed") {
    if (!cli::ParseDouble(v, &a->speed) || a->speed < 0.0) {
      throw UsageError("--speed " + v + ": must be a number >= 0 (0: as fast as possible)");
    }
  } else if (k == "--batch") {
    if (!cli::ParseInt(v, 1, imupos::headset::kMaxBatch, &a->batch)) {
      throw UsageError("--batch " + v + ": must be an integer in [1, 64]");
    }
  } else if (k == "--wait") {
    if (!cli::ParseDouble(v, &a->wait_s) || a->wait_s < 0.0) {
      throw UsageError("--wait " + v + ": must be a number of seconds >= 0");
    }
  } else {
    return false;
  }
  return true;
}

cli::Parsed ParseArgs(int argc, char** argv, Options* a) {
  bool sim_given = false;
  bool devices_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (cli::IsHelp(k)) return cli::Parsed::kHelp;
    if (i + 1 >= argc) throw UsageError(k + " needs a value (or is unknown)");
    const std::string v = argv[++i];
    if (!ParseSourceOption(k, v, a, &sim_given) && !ParseSendOption(k, v, a, &devices_given) &&
        !imupos::clients::ParseDdsOption(k, v, &a->dds)) {
      throw UsageError("unknown argument '" + k + "'");
    }
  }
  if (!a->csv.empty() && (sim_given || !a->truth.empty())) {
    throw UsageError(
        "--csv replays a recording: --scenario, --sensor, --seed, --rate and --truth "
        "are for the simulator");
  }
  if (!a->device_id.empty() && devices_given && a->devices != 1) {
    throw UsageError("--device-id names one device: leave out --devices");
  }
  return cli::Parsed::kRun;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::RunProgram(kProgram, argc, argv, ParseArgs, imupos::headset::Run);
}
