// The IMU publisher side the clients share (imupos-headset, imupos-bridge): the participant and
// one writer, of imupos/imu (one reading per message) or of imupos/imu_batch (batch readings per
// message and device), the wait for the service's reader, the writes and what became of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/dds_options.hpp"
#include "imupos/core/types.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imupos.h"

namespace imupos::clients {

struct ImuSenderOptions {
  DdsOptions dds;
  std::size_t batch = 0;  // 0: single readings on imupos/imu
  // The participant's name in discovery ("imupos-headset").
  std::string participant_name;
  // false: the writer profile as the QoS file says (imupos_imu_writer: KEEP_LAST, a write never
  // waits, a reader too slow loses the oldest readings). true: back-pressure: the same profile
  // with KEEP_ALL history, bounded by its max_samples_per_instance, so that a write waits while
  // that many readings of the device are not yet acknowledged by every reader, and is retried
  // until it is written or a stop is requested; nothing written is ever overwritten.
  bool wait_when_full = false;
  // false: one writer, in no partition (imupos-bridge). true: one writer per device, each from a
  // publisher in partition device/<its id> (imupos-headset; dds/partitions.hpp): under DDS
  // Security a device identity may write in its own partition only.
  bool device_partitions = false;
  // With device_partitions: every writer in this partition instead ("": none), to show what
  // access control and the service do with a partition not the device's (tests).
  std::optional<std::string> partition;
};

class ImuSender {
 public:
  // Throws cli::Failure (kExitDds) when the DDS set-up fails.
  ImuSender(const ImuSenderOptions& options, const std::vector<std::string>& ids);

  const char* topic() const { return topic_; }

  enum class Match { kMatched, kTimedOut, kStopped };
  // Waits until every writer has a reader (readings written before it matched would go nowhere),
  // at most wait_s or until a stop is requested.
  Match WaitForReader(double wait_s);

  // Reading seq of device d: written at once, or when its device's batch is full. False when
  // the write failed (with wait_when_full: also when a stop was requested while it waited).
  bool Send(std::size_t d, const core::ImuSample& sample, std::uint64_t seq);
  // Writes the batches not yet full.
  void Flush();
  // True when every reader acknowledged everything written (waits up to wait_s).
  bool Acknowledged(double wait_s = 10.0);

  std::uint64_t samples() const { return samples_; }  // readings in messages written
  std::uint64_t messages() const { return messages_; }
  std::uint64_t failures() const { return failures_; }  // writes that failed
  // With wait_when_full: the writes that took over 1 ms (they found the history full and waited
  // for the readers: back-pressure), and the time they took in all.
  std::uint64_t waits() const { return waits_; }
  double wait_s() const { return wait_s_; }

 private:
  bool Write(std::size_t d, void* data, std::size_t readings);

  const std::vector<std::string>& ids_;
  const std::size_t batch_;  // 0: single readings
  const bool wait_when_full_;
  const char* topic_;
  std::optional<dds::Participant> participant_;
  // One (no partition), or one per device (device_partitions).
  std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
  msg::Imu single_;
  std::vector<msg::ImuBatch> batches_;  // one per device
  std::uint64_t samples_ = 0;
  std::uint64_t messages_ = 0;
  std::uint64_t failures_ = 0;
  std::uint64_t waits_ = 0;
  double wait_s_ = 0.0;
};

}  // namespace imupos::clients
