// imupos-service: subscribes to IMU samples over DDS and publishes pose, bias, stillness and
// status per device (docs/topics.md).
//
// Exit codes:
//   0  stopped by SIGINT or SIGTERM after a clean shutdown (or --help, --print-config)
//   1  an unexpected internal error
//   2  bad command line or configuration: nothing was started (the message names key, value and
//      rule), including a QoS profile file that cannot be loaded or cannot honour the config
//   3  DDS set-up failed (participant, topic, writer or reader could not be created)
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>

#include "imupos/cli/parse.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/config/config.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/runtime/log.hpp"
#include "imupos/runtime/service.hpp"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitConfig = 2;
constexpr int kExitDds = 3;

constexpr const char* kUsage =
    "usage: imupos-service [--config FILE] [--domain ID] [--dds-profile NAME] [--service-id NAME]\n"
    "                      [--print-config]\n"
    "  --config FILE      YAML configuration (default: the built-in defaults)\n"
    "  --domain ID        DDS domain id, overrides service.domain_id\n"
    "  --dds-profile NAME network | network_udp | loopback | loopback_udp (or a profile of the\n"
    "                     QoS file's own), overrides service.dds_profile\n"
    "  --service-id NAME  key of the imupos/status topic (default imupos)\n"
    "  --print-config     print the effective configuration and exit\n"
    "exit codes: 0 clean stop on SIGINT/SIGTERM, 1 internal error, 2 bad command line or\n"
    "configuration, 3 DDS set-up failed\n";

struct Args {
  std::string config_file;
  bool domain_given = false;
  int domain_id = 0;
  std::string dds_profile;  // empty: service.dds_profile
  std::string service_id = "imupos";
  bool print_config = false;
};

// Returns false (after printing why) on a bad command line.
bool ParseArgs(int argc, char** argv, Args* args, bool* help) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "imupos-service: %s needs a value\n%s", name, kUsage);
        return nullptr;
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      *help = true;
      return true;
    } else if (arg == "--config") {
      const char* v = value("--config");
      if (v == nullptr) return false;
      args->config_file = v;
    } else if (arg == "--domain") {
      const char* v = value("--domain");
      if (v == nullptr) return false;
      long id = 0;
      if (!imupos::cli::ParseDomainId(v, &id)) {
        std::fprintf(stderr, "imupos-service: --domain = %s: must be %s\n", v,
                     imupos::cli::DomainIdRule().c_str());
        return false;
      }
      args->domain_given = true;
      args->domain_id = static_cast<int>(id);
    } else if (arg == "--dds-profile") {
      const char* v = value("--dds-profile");
      if (v == nullptr) return false;
      args->dds_profile = v;
    } else if (arg == "--service-id") {
      const char* v = value("--service-id");
      if (v == nullptr) return false;
      args->service_id = v;
    } else if (arg == "--print-config") {
      args->print_config = true;
    } else {
      std::fprintf(stderr, "imupos-service: unknown argument %s\n%s", arg.c_str(), kUsage);
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  namespace idds = imupos::dds;
  namespace irt = imupos::runtime;
  namespace cfg = imupos::config;
  Args args;
  bool help = false;
  if (!ParseArgs(argc, argv, &args, &help)) return kExitConfig;
  if (help) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }

  cfg::LoadResult loaded;
  if (args.config_file.empty()) {
    loaded = cfg::LoadString("");
  } else {
    loaded = cfg::LoadFile(args.config_file);
  }
  if (!loaded.ok) {
    std::fprintf(stderr, "imupos-service: configuration %s is not valid:\n%s",
                 args.config_file.empty() ? "(defaults)" : args.config_file.c_str(),
                 cfg::DescribeErrors(loaded).c_str());
    return kExitConfig;
  }
  cfg::Config config = loaded.config;
  if (args.domain_given) config.service.domain_id = args.domain_id;
  if (!args.dds_profile.empty()) config.service.dds_profile = args.dds_profile;
  if (config.service.qos_profile_file.empty()) {
    config.service.qos_profile_file = idds::DefaultQosFile();
  }
  const auto level = irt::ParseLogLevel(config.service.log_level);
  if (!level) {
    std::fprintf(stderr,
                 "imupos-service: service.log_level = %s: must be error | warn | info | "
                 "debug\n",
                 config.service.log_level.c_str());
    return kExitConfig;
  }
  irt::SetLogLevel(*level);
  irt::RouteFastDdsLogToStderr(*level);

  const std::string effective = cfg::ToYaml(config);
  if (args.print_config) {
    std::fputs(effective.c_str(), stdout);
    return kExitOk;
  }
  std::fprintf(stderr, "imupos-service: effective configuration (%s):\n%s",
               args.config_file.empty() ? "defaults" : args.config_file.c_str(), effective.c_str());

  try {
    idds::LoadQosProfiles(config.service.qos_profile_file);
  } catch (const idds::DdsError& e) {
    std::fprintf(stderr, "imupos-service: service.qos_profile_file = %s: %s\n",
                 config.service.qos_profile_file.c_str(), e.what());
    return kExitConfig;
  }

  imupos::cli::InstallStopHandlers();

  try {
    irt::ServiceOptions options;
    options.service_id = args.service_id;
    irt::Service service(config, options);
    service.Start();
    while (!imupos::cli::StopRequested()) {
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
