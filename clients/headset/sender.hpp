// imupos-headset's DDS side: the participant and one writer, of imupos/imu (one reading per
// message) or of imupos/imu_batch (--batch K per message and device), the wait for the service's
// reader, the writes and what became of them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "headset/options.hpp"
#include "imupos/core/types.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imupos.h"

namespace imupos::headset {

class Sender {
 public:
  // Throws cli::Failure (kExitDds) when the DDS set-up fails.
  Sender(const Options& options, const std::vector<std::string>& ids);

  const char* topic() const { return topic_; }

  enum class Match { kMatched, kTimedOut, kStopped };
  // Waits for a reader (readings written before it matched would go nowhere), at most wait_s or
  // until a stop is requested.
  Match WaitForReader(double wait_s);

  // Reading seq of device d: written at once, or when its device's batch is full.
  void Send(std::size_t d, const core::ImuSample& sample, std::uint64_t seq);
  // Writes the batches not yet full.
  void Flush();
  // True when every reader acknowledged everything written (waits up to 10 s).
  bool Acknowledged();

  std::uint64_t samples() const { return samples_; }  // readings in messages written
  std::uint64_t messages() const { return messages_; }
  std::uint64_t failures() const { return failures_; }  // writes that failed

 private:
  void Write(void* data, std::size_t readings);

  const std::vector<std::string>& ids_;
  const std::size_t batch_;  // 0: single readings
  const char* topic_;
  std::optional<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  msg::Imu single_;
  std::vector<msg::ImuBatch> batches_;  // one per device
  std::uint64_t samples_ = 0;
  std::uint64_t messages_ = 0;
  std::uint64_t failures_ = 0;
};

}  // namespace imupos::headset
