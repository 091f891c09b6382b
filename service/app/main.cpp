// imupos-service: subscribes to IMU samples over DDS and publishes pose, bias, stillness and
// status per device (docs/topics.md).
//
// Exit codes:
//   0  stopped by SIGINT or SIGTERM after a clean shutdown (or --help, --print-config)
//   1  an unexpected internal error
//   2  bad command line or configuration: nothing was started (the message names key, value and
//      rule), including a QoS profile file that cannot be loaded or cannot honour the config
//   3  DDS set-up failed (participant, topic, writer or reader could not be created)
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <optional>
#include <string>

#include "imupos/cli/command_line.hpp"
#include "imupos/cli/parse.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/config/config.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/dds/shm_clean.hpp"
#include "imupos/runtime/log.hpp"
#include "imupos/runtime/service.hpp"

namespace {

namespace cfg = imupos::config;
namespace cli = imupos::cli;
namespace idds = imupos::dds;
namespace irt = imupos::runtime;

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitConfig = 2;
constexpr int kExitDds = 3;

constexpr const char* kUsage =
    "usage: imupos-service [--config FILE] [--domain ID] [--dds-profile NAME] [--service-id NAME]\n"
    "                      [--dds-interfaces ADDRESSES] [--log-format text|json] [--print-config]\n"
    "\n"
    "Subscribes to IMU samples over DDS and publishes pose, bias, stillness and status per\n"
    "device (docs/topics.md). Runs until SIGINT or SIGTERM.\n";

// Runs until SIGINT or SIGTERM: the stop flag is set from the start.
const cli::Program kProgram{"imupos-service", kUsage, true};

struct Args {
  std::string config_file;
  long domain_id = -1;         // -1: service.domain_id
  std::string dds_profile;     // empty: service.dds_profile
  std::string dds_interfaces;  // when given: replaces service.dds_interfaces
  bool dds_interfaces_given = false;
  std::string service_id = "imupos";
  std::string log_format = "text";
  bool print_config = false;
};

void DefineOptions(CLI::App& app, Args* args) {
  app.add_option("--config", args->config_file,
                 "YAML configuration (default: the built-in defaults)")
      ->type_name("FILE");
  cli::AddDomainId(app, &args->domain_id, "DDS domain id, overrides service.domain_id")
      ->default_str("");
  app.add_option("--dds-profile", args->dds_profile,
                 "network | network_udp | loopback | loopback_udp (or a profile of the QoS "
                 "file's own), overrides service.dds_profile")
      ->type_name("NAME");
  app.add_option("--dds-interfaces", args->dds_interfaces,
                 "IPv4 addresses of this host, comma-separated: the only interfaces DDS's UDP "
                 "may use (\"\": the profile's own choice), overrides service.dds_interfaces")
      ->type_name("ADDRESSES")
      ->check(CLI::Validator(
          [](std::string& value) { return cli::InterfaceAddressesProblem(value); }, ""))
      ->each([args](const std::string&) { args->dds_interfaces_given = true; });
  app.add_option("--service-id", args->service_id, "key of the imupos/status topic")
      ->type_name("NAME")
      ->capture_default_str();
  cli::AddChoice(app, "--log-format", &args->log_format, {"text", "json"},
                 "the log on stderr: text lines, or one JSON object per line (time, level, "
                 "program, message; category for Fast DDS's own lines)")
      ->capture_default_str();
  app.add_flag("--print-config", args->print_config, "print the effective configuration and exit");
  app.footer(
      "Exit codes: 0 clean stop on SIGINT/SIGTERM (or --help, --version, --print-config),\n"
      "1 internal error, 2 bad command line or configuration, 3 DDS set-up failed.");
}

// Each line of text as a log line of its own, after prefix.
void LogLines(irt::LogLevel level, const char* prefix, const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) {
      irt::Log(level, "%s%s", prefix, text.substr(start, end - start).c_str());
    }
    start = end + 1;
  }
}

// The configuration file (or the defaults) with the command line's overrides, and the log level
// it sets; false after saying why when it is not valid.
bool LoadConfiguration(const Args& args, cfg::Config* config) {
  cfg::LoadResult loaded;
  if (args.config_file.empty()) {
    loaded = cfg::LoadString("");
  } else {
    loaded = cfg::LoadFile(args.config_file);
  }
  for (const std::string& notice : loaded.notices) {
    irt::Log(irt::LogLevel::kWarn, "%s", notice.c_str());
  }
  if (!loaded.ok) {
    irt::Log(irt::LogLevel::kError, "configuration %s is not valid:",
             args.config_file.empty() ? "(defaults)" : args.config_file.c_str());
    LogLines(irt::LogLevel::kError, "  ", cfg::DescribeErrors(loaded));
    return false;
  }
  *config = loaded.config;
  if (args.domain_id >= 0) config->service.domain_id = static_cast<std::int32_t>(args.domain_id);
  if (!args.dds_profile.empty()) config->service.dds_profile = args.dds_profile;
  if (args.dds_interfaces_given) config->service.dds_interfaces = args.dds_interfaces;
  if (config->service.qos_profile_file.empty()) {
    config->service.qos_profile_file = idds::DefaultQosFile();
  }
  const auto level = irt::ParseLogLevel(config->service.log_level);
  if (!level) {
    irt::Log(irt::LogLevel::kError, "service.log_level = %s: must be error | warn | info | debug",
             config->service.log_level.c_str());
    return false;
  }
  irt::SetLogLevel(*level);
  irt::RouteFastDdsLog(*level);
  return true;
}

// The effective configuration in the log: one line at info (the keys that differ from the
// defaults), every line of it at debug.
void LogConfiguration(const Args& args, const cfg::Config& config, const std::string& effective) {
  std::string changed;
  int n = 0;
  const cfg::Config defaults;
  for (const cfg::KeySpec& spec : cfg::Spec()) {
    const std::optional<std::string> value = cfg::FormatValue(config, spec.key);
    if (!value || value == cfg::FormatValue(defaults, spec.key)) continue;
    changed += (n++ == 0 ? "" : ", ") + spec.key + "=" + *value;
  }
  irt::Log(irt::LogLevel::kInfo,
           "configuration %s: %d of %zu keys differ from the defaults%s%s (--print-config shows "
           "every key; log_level debug logs them)",
           args.config_file.empty() ? "(defaults)" : args.config_file.c_str(), n,
           cfg::Spec().size(), n > 0 ? ": " : "", changed.c_str());
  LogLines(irt::LogLevel::kDebug, "configuration: ", effective);
}

// Starts the service and runs it until the stop flag is set; errors go to the service log.
int Serve(const cfg::Config& config, const std::string& service_id) {
  // Shared-memory files of Fast DDS processes that were killed (a service before this one):
  // removed, not left to fill /dev/shm.
  const idds::ShmCleanResult shm = idds::CleanZombieSharedMemory();
  if (shm.ports + shm.segments > 0) {
    irt::Log(irt::LogLevel::kInfo,
             "removed %d shared-memory ports and %d segments left by killed processes", shm.ports,
             shm.segments);
  }
  try {
    irt::ServiceOptions options;
    options.service_id = service_id;
    irt::Service service(config, options);
    service.Start();
    while (!cli::StopRequested()) {
      const timespec period{0, 20'000'000};  // 20 ms: how soon a signal is acted on
      nanosleep(&period, nullptr);
    }
    irt::Log(irt::LogLevel::kInfo, "signal received: shutting down");
    service.Stop();
  } catch (const irt::ConfigConflict& e) {
    irt::Log(irt::LogLevel::kError, "%s", e.what());
    return kExitConfig;
  } catch (const idds::DdsError& e) {
    irt::Log(irt::LogLevel::kError, "DDS set-up failed: %s", e.what());
    return kExitDds;
  } catch (const std::exception& e) {
    irt::Log(irt::LogLevel::kError, "internal error: %s", e.what());
    return kExitInternal;
  }
  irt::Log(irt::LogLevel::kInfo, "stopped cleanly");
  return kExitOk;
}

int Run(const Args& args) {
  irt::SetLogFormat(*irt::ParseLogFormat(args.log_format));  // AddChoice allowed only these
  cfg::Config config;
  if (!LoadConfiguration(args, &config)) return kExitConfig;
  const std::string effective = cfg::ToYaml(config);
  if (args.print_config) {
    std::fputs(effective.c_str(), stdout);
    return kExitOk;
  }
  LogConfiguration(args, config, effective);
  try {
    idds::LoadQosProfiles(config.service.qos_profile_file);
  } catch (const idds::DdsError& e) {
    irt::FlushFastDdsLog();  // Fast DDS's own reasons first
    irt::Log(irt::LogLevel::kError, "service.qos_profile_file = %s: %s",
             config.service.qos_profile_file.c_str(), e.what());
    return kExitConfig;
  }
  return Serve(config, args.service_id);
}

}  // namespace

int main(int argc, char** argv) {
  const int code = cli::RunProgram(kProgram, argc, argv, DefineOptions, Run);
  irt::FlushFastDdsLog();
  return code;
}
