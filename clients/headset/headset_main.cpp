// imupos-headset: publishes IMU readings for one or many devices on imupos/imu (or, batched, on
// imupos/imu_batch), from the simulator or from a recorded IMU.csv, paced against the samples'
// own time stamps. It plays the part of a headset (or any IMU) talking to imupos-service.
//
// Exit codes: 0 everything sent and acknowledged; 1 no reader matched in time, a write failed,
// the readers did not acknowledge, or a file could not be read or written; 2 usage error;
// 3 DDS set-up failed; 4 stopped by SIGINT/SIGTERM before the end.
#include <string>

#include "headset/options.hpp"
#include "imupos/cli/command_line.hpp"
#include "imupos/sim/sim.hpp"

namespace {

namespace cli = imupos::cli;
namespace sim = imupos::sim;
using imupos::cli::UsageError;
using imupos::headset::Options;

constexpr const char* kUsage =
    "usage: imupos-headset [--scenario NAME --sensor bmi|stim300|ideal --seed N [--rate HZ]\n"
    "                       [--truth OUT.csv] | --csv IMU.csv]\n"
    "                      [--devices N | --device-id ID] [--partition NAME] [--speed X]\n"
    "                      [--batch K] [--wait-when-full]\n"
    "                      [--domain ID] [--qos FILE] [--dds-profile NAME] [--wait S]\n"
    "\n"
    "Publishes IMU readings to imupos-service, as a headset would: from the simulator (by\n"
    "default forward_back_1m with bmi, seed 1) or from a recording (--csv).\n";

// Stops on SIGINT/SIGTERM (exit 4 after the summary).
const cli::Program kProgram{"imupos-headset", kUsage, true};

// The source: the simulator (--scenario, --sensor, --seed, --rate, --truth) or a recording.
void AddSourceOptions(CLI::App& app, Options* a) {
  const std::string group = "Source";
  cli::AddChoice(app, "--scenario", &a->scenario, sim::ScenarioNames(),
                 "a simulator scenario (imupos-sim --list); device i uses seed N + i")
      ->group(group);
  cli::AddChoice(app, "--sensor", &a->sensor, {"bmi", "stim300", "ideal"},
                 "bmi (phone-grade MEMS), stim300 (tactical), ideal (no errors)")
      ->group(group);
  cli::AddUint64(app, "--seed", &a->seed, "the simulator seed: the same as imupos-sim --seed N")
      ->group(group);
  cli::AddDouble(
      app, "--rate", &a->rate_hz, "a number in (0, 100000] (Hz)",
      [](double v) { return v > 0.0 && v <= 1e5; },
      "sample rate in Hz (default: the sensor's, 1000 Hz)")
      ->type_name("HZ")
      ->default_str("")
      ->group(group);
  app.add_option("--truth", a->truth,
                 "write the simulator truth (TRAJ.csv layout, the same for every device)")
      ->type_name("FILE")
      ->group(group);
  app.add_option("--csv", a->csv,
                 "replay a recording instead (t_s,ax,ay,az,gx,gy,gz); every device sends it")
      ->type_name("FILE")
      ->group(group);
}

// The devices and the sending, the DDS options included.
void AddSendOptions(CLI::App& app, Options* a) {
  cli::AddInt(app, "--devices", &a->devices, 1, 1024, "N devices headset-0 .. headset-(N-1)")
      ->group("Devices");
  app.add_option("--id-prefix", a->id_prefix,
                 "ids of --devices: PREFIX0 .. PREFIX(N-1) (default headset-; several headsets "
                 "on one domain each need their own)")
      ->type_name("PREFIX")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.size() <= 10 ? std::string() : std::string("at most 10 characters");
          },
          "at most 10 characters"))
      ->group("Devices");
  imupos::clients::AddDeviceId(app, "--device-id", &a->device_id,
                               "one device with this id (at most 15 characters)")
      ->group("Devices");
  app.add_option("--partition", a->partition,
                 "write every device's readings in this DDS partition (\"\": none) instead of "
                 "device/<its id>: what access control and the service do with a partition not "
                 "the device's (docs/security.md)")
      ->type_name("NAME")
      ->group("Devices");
  const std::string group = "Sending";
  cli::AddDouble(
      app, "--speed", &a->speed, "a number >= 0 (0: as fast as possible)",
      [](double v) { return v >= 0.0; }, "X times real time; 0 as fast as possible")
      ->type_name("X")
      ->group(group);
  cli::AddInt(app, "--batch", &a->batch, 1, imupos::headset::kMaxBatch,
              "K readings per message on imupos/imu_batch (default: single readings on "
              "imupos/imu)")
      ->type_name("K")
      ->default_str("")
      ->group(group);
  app.add_flag("--wait-when-full", a->wait_when_full,
               "wait for the readers instead of overwriting the oldest readings they have not "
               "acknowledged: nothing sent is lost, a slow reader slows the sending")
      ->group(group);
  imupos::clients::AddDdsOptions(app, &a->dds);
  for (const char* dds : {"--domain", "--qos", "--dds-profile"}) app.get_option(dds)->group(group);
  cli::AddDouble(
      app, "--wait", &a->wait_s, "a number of seconds >= 0", [](double v) { return v >= 0.0; },
      "wait at most S s for imupos-service's reader")
      ->type_name("S")
      ->group(group);
  cli::AddDouble(
      app, "--ack-wait", &a->ack_wait_s, "a number of seconds > 0",
      [](double v) { return v > 0.0; },
      "at the end, wait at most S s for every reading to be acknowledged")
      ->type_name("S")
      ->group(group);
}

void DefineOptions(CLI::App& app, Options* a) {
  AddSourceOptions(app, a);
  AddSendOptions(app, a);
  app.final_callback([&app, a] {
    a->partition_given = app.count("--partition") > 0;
    bool sim_given = false;
    for (const char* k : {"--scenario", "--sensor", "--seed", "--rate"}) {
      sim_given = sim_given || app.count(k) > 0;
    }
    if (!a->csv.empty() && (sim_given || !a->truth.empty())) {
      throw UsageError(
          "--csv replays a recording: --scenario, --sensor, --seed, --rate and --truth "
          "are for the simulator");
    }
    if (!a->device_id.empty() && app.count("--devices") > 0 && a->devices != 1) {
      throw UsageError("--device-id names one device: leave out --devices");
    }
  });
  app.footer(
      "Progress goes to stderr (a bar on a terminal, plain lines otherwise), the summary to "
      "stdout.\n"
      "Exit codes: 0 all sent and acknowledged, 1 not matched / write failures / not\n"
      "acknowledged / file error, 2 usage error, 3 DDS set-up failed, 4 stopped by a signal.");
}

}  // namespace

int main(int argc, char** argv) {
  return cli::RunProgram(kProgram, argc, argv, DefineOptions, imupos::headset::Run);
}
