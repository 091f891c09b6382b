// imupos-status: reads imupos/status, the status every imupos-service publishes each
// service.status_period_s, and shows it: a live table (service-wide counters, refusals and
// losses by reason, one line per device), or JSON for scripts; --once prints one status and exits.
//
// Exit codes: 0 done (a status printed with --once; SIGINT/SIGTERM or --duration otherwise); 1 no
// status arrived within --timeout (--once); 2 usage error; 3 DDS set-up failed.
#include <chrono>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <map>
#include <optional>
#include <string>

#include "common/dds_options.hpp"
#include "imupos/cli/command_line.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/cli/terminal.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "status/status_format.hpp"

namespace {

namespace cli = imupos::cli;
namespace dds = imupos::dds;
namespace msg = imupos::msg;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: imupos-status [--once] [--json] [--timeout S] [--service-id NAME] [--duration S]\n"
    "                     [--domain ID] [--qos FILE] [--dds-profile NAME]\n"
    "\n"
    "Shows the status of imupos-service (imupos/status): devices active and their counters,\n"
    "readings received, accepted, rejected and refused by reason, queue and DDS losses. Live, a\n"
    "table redrawn in place on a terminal (each status as it arrives otherwise); --json prints\n"
    "one JSON object per status and line; --once prints the first status and exits.\n";

// Stops on SIGINT/SIGTERM.
const cli::Program kProgram{"imupos-status", kUsage, true};

// How long one wait for a status lasts before the stop flag and the time are looked at.
const eprosima::fastrtps::Duration_t kWait(0, 50'000'000);

struct Options {
  bool once = false;
  bool json = false;
  double timeout_s = 10.0;
  double duration_s = 0.0;  // 0: no limit
  std::string service_id;   // empty: every service
  imupos::clients::DdsOptions dds;
};

void DefineOptions(CLI::App& app, Options* o) {
  app.add_flag("--once", o->once, "print the first status received and exit");
  app.add_flag("--json", o->json,
               "one JSON object per status, on one line (every counter under its IDL name, "
               "docs/topics.md)");
  cli::AddDouble(
      app, "--timeout", &o->timeout_s, "a number of seconds > 0", [](double v) { return v > 0.0; },
      "--once: exit 1 when no status arrived within S s")
      ->type_name("S");
  cli::AddDouble(
      app, "--duration", &o->duration_s, "a number of seconds > 0",
      [](double v) { return v > 0.0; }, "exit after S s (default: no limit)")
      ->type_name("S")
      ->default_str("");
  app.add_option("--service-id", o->service_id,
                 "only the service of this id (its --service-id; default: every service)")
      ->type_name("NAME");
  imupos::clients::AddDdsOptions(app, &o->dds);
  app.footer(
      "Exit codes: 0 done, 1 no status within --timeout (--once), 2 usage error,\n"
      "3 DDS set-up failed.");
  app.final_callback([o, &app] {
    if (!o->once && app.count("--timeout") > 0) {
      throw cli::UsageError("--timeout is for --once");
    }
  });
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The live view: each status printed as it arrives; on a terminal the table of every service
// seen, redrawn in place.
class View {
 public:
  explicit View(bool json) : json_(json), tty_(!json && cli::IsTerminal(stdout)) {}

  void Show(const dds::ServiceStatus& status) {
    if (json_) {
      std::printf("%s\n", imupos::status::ToJson(status).c_str());
    } else if (tty_) {
      latest_[status.service_id] = imupos::status::ToTable(status);
      std::printf("\x1b[H\x1b[2J");  // home, and the screen cleared
      for (const auto& [id, table] : latest_) std::printf("%s\n", table.c_str());
    } else {
      std::printf("%s\n", imupos::status::ToTable(status).c_str());
    }
    std::fflush(stdout);
  }

 private:
  const bool json_;
  const bool tty_;
  std::map<std::string, std::string> latest_;  // by service id: the table of its last status
};

int Run(const Options& o) {
  std::optional<dds::Participant> participant;
  fdds::DataReader* reader = nullptr;
  try {
    dds::LoadQosProfiles(o.dds.qos.empty() ? dds::DefaultQosFile() : o.dds.qos);
    participant.emplace(static_cast<int>(o.dds.domain), o.dds.dds_profile, "imupos-status",
                        imupos::clients::SecurityFilesOf(o.dds.security),
                        imupos::clients::InterfacesOf(o.dds));
    dds::Participant& p = *participant;
    reader = p.MakeReader(p.MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType()),
                          dds::kProfileStatusReader);
  } catch (const std::exception& e) {
    throw cli::Failure(imupos::clients::kExitDds, std::string("DDS set-up failed: ") + e.what());
  }
  const Clock::time_point start = Clock::now();
  View view(o.json);
  msg::ServiceStatus sample;
  fdds::SampleInfo info;
  while (!cli::StopRequested()) {
    const double elapsed_s = Seconds(Clock::now() - start);
    if (o.once && elapsed_s >= o.timeout_s) {
      std::fprintf(stderr, "imupos-status: no status from %s on domain %ld in %g s\n",
                   o.service_id.empty() ? "any imupos-service" : o.service_id.c_str(), o.dds.domain,
                   o.timeout_s);
      return cli::kExitFailure;
    }
    if (!o.once && o.duration_s > 0.0 && elapsed_s >= o.duration_s) break;
    if (!reader->wait_for_unread_message(kWait)) continue;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (!o.service_id.empty() && sample.service_id() != o.service_id) continue;
      view.Show(dds::FromMsg(sample));
      if (o.once) return cli::kExitOk;
    }
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::RunProgram(kProgram, argc, argv, DefineOptions, Run);
}
