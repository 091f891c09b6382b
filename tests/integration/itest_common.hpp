// Shared pieces of the topic-level integration tests: the deterministic input streams (the
// simulator plus injected faults), the expected outputs (the same DeviceEstimator and output
// policy the service runs), child processes that cannot outlive the test, and a DDS collector.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "dds_test_env.hpp"
#include "imupos/config/config.hpp"
#include "imupos/core/types.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imupos.h"

namespace imupos::itest {

// --- Input streams ---

struct Reading {
  std::uint64_t seq = 0;
  core::ImuSample sample;
};

// One device's stream: a simulator scenario sampled at rate_hz with a seeded sensor model.
struct StreamSpec {
  std::string device_id = "dev";
  std::string scenario = "forward_1m";
  std::uint64_t seed = 1;
  double rate_hz = 200.0;
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double rest_s = 3.0;  // rest before and after the move
  double leg_s = 2.0;   // the 1 m leg
  std::int64_t t0_ns = 1'000'000'000;
  std::uint64_t seq0 = 0;
  // Inject one of each bad sample: a NaN (index 100), time going back (200), a duplicate
  // message (an exact repeat of reading 299) and an out-of-range value (400).
  bool faults = false;
  // Leave out every drop_every-th reading (0: none), seq numbers kept: a loss on the way that the
  // service must report as missing.
  std::uint32_t drop_every = 0;
  // Leave out the readings of the first skip_s (the device was on before the stream begins): the
  // first reading kept has seq0. The simulator's scenarios rest at least 3 s; skipping most of
  // that rest gives a stream that starts with a short one.
  double skip_s = 0.0;
};

// "key=value,..." for the publisher's command line, and back (throws std::invalid_argument).
std::string Encode(const StreamSpec& spec);
StreamSpec Decode(const std::string& text);

std::vector<Reading> BuildStream(const StreamSpec& spec);
// The true position at the end of the stream (nav frame of the estimator: start at the origin).
Eigen::Vector3d FinalTruePosition(const StreamSpec& spec);

// --- Expected outputs: what the service must publish for a device ---

struct Expected {
  std::vector<msg::Pose> poses;
  std::vector<msg::Bias> biases;
  std::vector<msg::Stillness> stillness;
  core::SampleCounters counters;
};

// Runs a DeviceEstimator and the service's OutputPolicy over readings; reset_before lists reading
// indices before which the service resets the device (a new writer whose clock went back).
Expected ComputeExpected(const std::string& device_id, const std::vector<Reading>& readings,
                         const config::Config& config,
                         const std::vector<std::size_t>& reset_before = {});

// Exact comparison (every double bit for bit). Empty string when equal, else the first
// difference.
std::string Diff(const msg::Pose& a, const msg::Pose& b);
std::string Diff(const msg::Bias& a, const msg::Bias& b);
std::string Diff(const msg::Stillness& a, const msg::Stillness& b);

// --- Processes ---

// Child processes and waits (tests/support).
using testing::ChildProcess;
using testing::WaitUntil;

// The /dev/shm files a process has mapped (Fast DDS shared-memory segments and ports).
std::vector<std::string> MappedShmFiles(pid_t pid);
bool FileExists(const std::string& path);
// The test's DDS profile and domains (tests/support): every participant a test makes or starts
// uses TestDdsProfile().
using testing::DomainInUse;
using testing::PickFreeDomain;
using testing::ShmOfDomainCleanAfterStop;
using testing::ShmPortFilesOfDomain;
using testing::TestDdsProfile;

// --- The test's own subscriber ---

// How a pose arrived: from which writer (the GUID prefix of its participant, which the service
// logs at start) and when (this process's steady clock).
struct PoseArrival {
  eprosima::fastrtps::rtps::GuidPrefix_t writer;
  std::chrono::steady_clock::time_point at;
};
// "01.0f.…", as the service logs its writers' prefix.
std::string ToString(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);

// Subscribes to pose, bias, stillness and status in its own participant and keeps everything.
class Collector {
 public:
  // service_id: only the status of that service is kept ("" keeps every one). security: its
  // participant's DDS Security (docs/security.md), none by default.
  Collector(int domain_id, bool poses = true, const std::string& service_id = "",
            const dds::SecurityFiles& security = {});
  ~Collector();

  std::vector<msg::Pose> Poses(const std::string& device) const;
  // One per pose of Poses(device), in the same order.
  std::vector<PoseArrival> PoseArrivals(const std::string& device) const;
  std::vector<msg::Bias> Biases(const std::string& device) const;
  std::vector<msg::Stillness> Stillness(const std::string& device) const;
  std::size_t PoseCount(const std::string& device) const;
  std::size_t BiasDevices() const;
  std::size_t StillnessDevices() const;
  bool HasStatus() const;
  msg::ServiceStatus LastStatus() const;
  // The status entry of one device in the last status; nullptr-like (device_id empty) if absent.
  msg::DeviceStatus DeviceStatus(const std::string& device) const;
  std::uint64_t StatusCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// --- Files ---

// The whole file; empty when it cannot be read.
std::string ReadFile(const std::string& path);
// The value of `name<TAB>value` in a TSV such as imupos-listen's --status file; "" when absent.
std::string StatusValue(const std::string& tsv, const std::string& name);

}  // namespace imupos::itest
