// What imupos-headset is asked to do: its command line (headset_main.cpp) as values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/dds_options.hpp"

namespace imupos::headset {

struct Options {
  std::string scenario = "forward_back_1m";
  std::string sensor = "bmi";
  std::uint64_t seed = 1;
  double rate_hz = 0.0;  // 0: the sensor's
  std::string truth;
  std::string csv;
  long devices = 1;
  std::string device_id;
  std::string id_prefix = "headset-";  // --devices: ids id_prefix + 0 .. N-1
  // Each device writes in DDS partition device/<its id> (dds/partitions.hpp); --partition: every
  // device in this one instead ("": none).
  std::string partition;
  bool partition_given = false;
  double speed = 1.0;
  long batch = 0;  // 0: single readings
  // false: the writer profile's KEEP_LAST, a reader too slow loses the oldest readings (a live
  // sensor cannot wait). true: a write waits for the readers' acknowledgements instead, nothing
  // sent is lost (a replay that must arrive whole; ImuSenderOptions::wait_when_full).
  bool wait_when_full = false;
  clients::DdsOptions dds;  // --domain, --qos, --dds-profile
  double wait_s = 15.0;
  double ack_wait_s = 10.0;  // at the end, how long the readers may take to acknowledge
};

// Exit codes: 0 everything sent and acknowledged; 1 no reader matched in time, a write failed,
// the readers did not acknowledge, or a file could not be read or written; 2 usage error;
// 3 DDS set-up failed; 4 stopped by SIGINT/SIGTERM before the end.
constexpr int kExitFailed = 1;
using clients::kExitDds;
constexpr int kExitStopped = 4;

// The IDL bound of ImuBatch::readings.
constexpr long kMaxBatch = 64;

// The device ids: --device-id, or headset-0 .. headset-(N-1).
std::vector<std::string> DeviceIds(const Options& options);

// Sends every reading of every device, paced, and prints the summary (headset.cpp).
int Run(const Options& options);

}  // namespace imupos::headset
