// imupos-command: gives one command to one device's estimator through imupos-service
// (imupos/command) and prints each service's answer (imupos/command_reply).
//
//   imupos-command --device ID recenter | reset | freeze-bias | unfreeze-bias
//   imupos-command --device ID seed-gyro-bias --gyro-bias X,Y,Z --sigma S
//
// Exit codes: 0 done by a service; 1 no service answered in --wait s; 2 usage error; 3 DDS set-up
// failed; 5 refused (the reason is printed).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "common/dds_options.hpp"
#include "imupos/cli/command_line.hpp"
#include "imupos/cli/parse.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace {

namespace cli = imupos::cli;
namespace dds = imupos::dds;
namespace msg = imupos::msg;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr int kExitRefused = 5;

constexpr const char* kUsage =
    "usage: imupos-command --device ID COMMAND [--gyro-bias X,Y,Z --sigma S] [--wait S]\n"
    "                      [--domain ID] [--qos FILE] [--dds-profile NAME]\n"
    "\n"
    "Gives one command to a device's estimator in imupos-service and prints the answer.\n"
    "COMMAND: recenter (position and heading zero from now on), reset (the device starts over),\n"
    "freeze-bias / unfreeze-bias (rests stop / go on changing the biases), seed-gyro-bias (the\n"
    "gyro bias --gyro-bias in rad/s, body axes, with its standard error --sigma, in use at "
    "once).\n";

const cli::Program kProgram{"imupos-command", kUsage};

struct Options {
  std::string device;
  std::string command;
  std::string gyro_bias;  // "X,Y,Z" rad/s
  double sigma_rad_s = 0.0;
  double wait_s = 10.0;
  imupos::clients::DdsOptions dds;
};

msg::CommandKind KindOf(const std::string& command) {
  if (command == "recenter") return msg::COMMAND_RECENTER;
  if (command == "reset") return msg::COMMAND_RESET;
  if (command == "freeze-bias") return msg::COMMAND_FREEZE_BIAS;
  if (command == "unfreeze-bias") return msg::COMMAND_UNFREEZE_BIAS;
  return msg::COMMAND_SEED_GYRO_BIAS;
}

void DefineOptions(CLI::App& app, Options* o) {
  imupos::clients::AddDeviceId(app, "--device", &o->device, "the device id (1 to 15 characters)")
      ->required();
  cli::AddChoice(app, "command", &o->command,
                 {"recenter", "reset", "freeze-bias", "unfreeze-bias", "seed-gyro-bias"},
                 "what to do")
      ->required();
  app.add_option("--gyro-bias", o->gyro_bias,
                 "seed-gyro-bias: the gyro bias, rad/s in body axes, as X,Y,Z")
      ->type_name("X,Y,Z");
  cli::AddDouble(
      app, "--sigma", &o->sigma_rad_s, "a number > 0", [](double v) { return v > 0.0; },
      "seed-gyro-bias: the bias's standard error (rad/s)")
      ->default_str("");
  cli::AddDouble(
      app, "--wait", &o->wait_s, "a number of seconds > 0", [](double v) { return v > 0.0; },
      "wait at most S s for a service to match and answer")
      ->type_name("S");
  imupos::clients::AddDdsOptions(app, &o->dds);
  app.footer(
      "Exit codes: 0 done, 1 no answer, 2 usage error, 3 DDS set-up failed, 5 refused.\n"
      "With hot standby every service answers; the first answer decides the exit code.");
  app.final_callback([o, &app] {
    if (o->command == "seed-gyro-bias") {
      cli::Require(app, {"--gyro-bias", "--sigma"});
    } else if (app.count("--gyro-bias") > 0 || app.count("--sigma") > 0) {
      throw cli::UsageError("--gyro-bias and --sigma are for seed-gyro-bias only");
    }
  });
}

// "X,Y,Z" as three finite numbers.
bool ParseVector(const std::string& text, msg::Vector3* out) {
  std::stringstream in(text);
  std::string part[3];
  double v[3];
  for (int i = 0; i < 3; ++i) {
    if (!std::getline(in, part[i], ',') || !cli::ParseDouble(part[i], &v[i])) return false;
  }
  std::string rest;
  if (std::getline(in, rest)) return false;
  out->x(v[0]);
  out->y(v[1]);
  out->z(v[2]);
  return true;
}

int Run(const Options& o) {
  msg::Command command;
  command.device_id(o.device);
  // Unique enough among the clients of one device: the reply is matched on it.
  command.command_id(
      static_cast<unsigned long long>(std::chrono::system_clock::now().time_since_epoch().count()));
  command.kind(KindOf(o.command));
  if (command.kind() == msg::COMMAND_SEED_GYRO_BIAS) {
    if (!ParseVector(o.gyro_bias, &command.gyro_bias_body_rad_s())) {
      throw cli::UsageError("--gyro-bias: '" + o.gyro_bias + "' is not three numbers X,Y,Z");
    }
    command.gyro_bias_sigma_rad_s(o.sigma_rad_s);
  }

  std::optional<dds::Participant> participant;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  try {
    dds::LoadQosProfiles(o.dds.qos.empty() ? dds::DefaultQosFile() : o.dds.qos);
    participant.emplace(static_cast<int>(o.dds.domain), o.dds.dds_profile, "imupos-command",
                        imupos::clients::SecurityFilesOf(o.dds.security),
                        imupos::clients::InterfacesOf(o.dds));
    dds::Participant& p = *participant;
    // The reply reader first: an answer to the command must find it there.
    reader = p.MakeReader(p.MakeTopic(dds::kCommandReplyTopic, new msg::CommandReplyPubSubType()),
                          dds::kProfileCommandReader);
    writer = p.MakeWriter(p.MakeTopic(dds::kCommandTopic, new msg::CommandPubSubType()),
                          dds::kProfileCommandWriter);
  } catch (const std::exception& e) {
    throw cli::Failure(imupos::clients::kExitDds, std::string("DDS set-up failed: ") + e.what());
  }

  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(o.wait_s));
  // Both sides matched: the service's command reader and its reply writer.
  fdds::PublicationMatchedStatus writer_matched;
  fdds::SubscriptionMatchedStatus reader_matched;
  while (std::chrono::steady_clock::now() < deadline) {
    writer->get_publication_matched_status(writer_matched);
    reader->get_subscription_matched_status(reader_matched);
    if (writer_matched.current_count > 0 && reader_matched.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (writer_matched.current_count == 0 || reader_matched.current_count == 0) {
    std::fprintf(stderr, "imupos-command: no imupos-service matched in %g s\n", o.wait_s);
    return cli::kExitFailure;
  }
  if (writer->write(&command, fdds::HANDLE_NIL) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "imupos-command: the command could not be written\n");
    return cli::kExitFailure;
  }
  msg::CommandReply reply;
  fdds::SampleInfo info;
  while (std::chrono::steady_clock::now() < deadline) {
    if (reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50'000'000))) {
      while (reader->take_next_sample(&reply, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || reply.command_id() != command.command_id() ||
            reply.device_id() != o.device) {
          continue;  // another client's
        }
        if (reply.accepted()) {
          std::printf("device %s: %s done by %s\n", o.device.c_str(), o.command.c_str(),
                      reply.service_id().c_str());
          return cli::kExitOk;
        }
        std::printf("device %s: %s refused by %s: %s\n", o.device.c_str(), o.command.c_str(),
                    reply.service_id().c_str(), reply.reason().c_str());
        return kExitRefused;
      }
    }
  }
  std::fprintf(stderr, "imupos-command: no answer in %g s\n", o.wait_s);
  return cli::kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::RunProgram(kProgram, argc, argv, DefineOptions, Run);
}
