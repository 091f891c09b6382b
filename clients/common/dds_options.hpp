// The DDS options every client takes: --domain, --qos, --dds-profile, --dds-interfaces
// (docs/usage.md) and DDS Security's files (docs/security.md).
#pragma once

#include <string>
#include <vector>

#include "imupos/cli/command_line.hpp"
#include "imupos/dds/participant.hpp"

namespace imupos::clients {

// The exit code of both clients when the DDS set-up (QoS file, participant, topics, readers or
// writers) fails.
constexpr int kExitDds = 3;

// DDS Security as the command line gives it: --security-dir DIR --identity NAME (the layout of
// scripts/security.sh), each file of which an explicit option may replace, or the six files
// alone. Nothing given: an open participant.
struct SecurityOptions {
  std::string dir;           // --security-dir
  std::string identity;      // --identity
  dds::SecurityFiles files;  // the explicit file options (enabled unused)
};

struct DdsOptions {
  long domain = 0;
  std::string qos;  // empty: the shipped QoS file
  std::string dds_profile = dds::kDdsProfileNetwork;
  // --dds-interfaces: IPv4 addresses of this host, comma-separated, the only interfaces the
  // participant's UDP may use (docs/security.md, "Network exposure"); empty: the profile's own.
  std::string interfaces;
  SecurityOptions security;
};

// Declares --domain, --qos, --dds-profile, --dds-interfaces and the DDS Security options on a
// client's command line.
void AddDdsOptions(CLI::App& app, DdsOptions* options);

// The addresses of --dds-interfaces, for dds::Participant (checked when the command line is
// parsed, so never a bad one).
std::vector<std::string> InterfacesOf(const DdsOptions& options);

// The files the participant takes (dds::SecurityFilesInDir, then the explicit ones over them).
// Throws cli::UsageError naming what is missing when security is asked for but a file is not
// given (e.g. --identity-certificate without the other five).
dds::SecurityFiles SecurityFilesOf(const SecurityOptions& options);

// A device id option (name, e.g. "--device-id"): 1 to dds::kMaxDeviceIdLength characters.
CLI::Option* AddDeviceId(CLI::App& app, const std::string& name, std::string* value,
                         const std::string& help);

}  // namespace imupos::clients
