// The DDS options both clients take: --domain, --qos, --dds-profile (docs/usage.md).
#pragma once

#include <string>

#include "imupos/dds/participant.hpp"

namespace imupos::clients {

// The exit code of both clients when the DDS set-up (QoS file, participant, topics, readers or
// writers) fails.
constexpr int kExitDds = 3;

struct DdsOptions {
  long domain = 0;
  std::string qos;  // empty: the shipped QoS file
  std::string dds_profile = dds::kDdsProfileNetwork;
};

// Takes the option k with its value v when it is one of them (false otherwise); throws
// cli::UsageError for a bad value.
bool ParseDdsOption(const std::string& k, const std::string& v, DdsOptions* options);

}  // namespace imupos::clients
