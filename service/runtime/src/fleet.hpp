// The service's side of a fleet (fleet.enabled, docs/scaling.md): the filtered input topics, the
// heartbeats on imupos/fleet, and a thread of its own that follows the membership, re-points the
// filters when the share changes, and tells the worker what it serves through FleetShare.
// Private to the runtime (service.cpp makes it).
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "imupos/config/config.hpp"
#include "imupos/dds/fleet.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imupos.h"
#include "imupos/runtime/device_key.hpp"
#include "imupos/runtime/fleet_membership.hpp"

namespace imupos::runtime {

// What the worker reads of the fleet, written by the fleet thread: atomics, no lock.
class FleetShare {
 public:
  explicit FleetShare(std::uint32_t buckets) : buckets_(buckets) {}
  // The device's bucket is served here now (owned, or being handed over).
  bool Serves(const DeviceKey& device) const noexcept { return Has(serving_, device); }
  // ... and came here by a change of the membership after the start.
  bool Adopted(const DeviceKey& device) const noexcept { return Has(adopted_, device); }
  std::uint32_t members() const noexcept { return members_.load(std::memory_order_relaxed); }
  std::uint32_t owned() const noexcept { return owned_.load(std::memory_order_relaxed); }
  std::uint64_t changes() const noexcept { return changes_.load(std::memory_order_relaxed); }
  // +1 whenever the buckets served change: the worker hands devices off when it moves.
  std::uint64_t version() const noexcept { return version_.load(std::memory_order_acquire); }

  void Publish(const FleetMembership& membership) noexcept;
  // The worker has handed off every device the share of `version` does not serve.
  void Acknowledge(std::uint64_t version) const noexcept {
    acknowledged_.store(version, std::memory_order_release);
  }
  std::uint64_t acknowledged() const noexcept {
    return acknowledged_.load(std::memory_order_acquire);
  }
  bool ServesNothing() const noexcept {
    for (const auto& word : serving_) {
      if (word.load(std::memory_order_relaxed) != 0) return false;
    }
    return true;
  }

 private:
  using Words = std::array<std::atomic<std::uint64_t>, dds::kMaxFleetBuckets / 64>;
  bool Has(const Words& words, const DeviceKey& device) const noexcept {
    const std::uint32_t b = dds::DeviceBucket(device.view(), buckets_);
    return (words[b / 64].load(std::memory_order_relaxed) >> (b % 64) & 1U) != 0;
  }
  static void Store(Words* words, const dds::BucketSet& set) noexcept {
    for (std::size_t i = 0; i < words->size(); ++i) {
      (*words)[i].store(set.words()[i], std::memory_order_relaxed);
    }
  }

  const std::uint32_t buckets_;
  Words serving_{};
  Words adopted_{};
  std::atomic<std::uint32_t> members_{0};
  std::atomic<std::uint32_t> owned_{0};
  std::atomic<std::uint64_t> changes_{0};
  std::atomic<std::uint64_t> version_{0};
  mutable std::atomic<std::uint64_t> acknowledged_{0};
};

class Fleet {
 public:
  // Registers the filter class and makes the filtered topics over imu and batch (pass nothing
  // until the first share), the imupos/fleet topic, its writer and reader.
  Fleet(const config::FleetConfig& config, const std::string& service_id,
        dds::Participant* participant, eprosima::fastdds::dds::Topic* imu,
        eprosima::fastdds::dds::Topic* batch);
  ~Fleet();  // Stop()
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  // What the input readers are made on.
  eprosima::fastdds::dds::ContentFilteredTopic* imu_topic() const { return imu_cft_; }
  eprosima::fastdds::dds::ContentFilteredTopic* batch_topic() const { return batch_cft_; }
  const FleetShare& share() const { return share_; }

  void Start();
  // Announces that this member leaves and waits (at most lease_s + 2 handoff_s) until the others
  // count it out, so that its devices are read by them before it stops reading, then handoff_s
  // more (the overlap), until the worker has handed every device off (unregistered: a subscriber
  // takes it from its new server at once). The worker keeps running meanwhile.
  void Leave();
  void Stop();

 private:
  void Run();
  void Tick(std::int64_t now_ns);
  void TakeHeartbeats(std::int64_t now_ns);
  void Apply();
  void SendHeartbeat();

  const config::FleetConfig config_;
  const std::string service_id_;
  dds::FleetFilterFactory factory_;
  eprosima::fastdds::dds::DomainParticipant* participant_;
  eprosima::fastdds::dds::ContentFilteredTopic* imu_cft_ = nullptr;
  eprosima::fastdds::dds::ContentFilteredTopic* batch_cft_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  FleetShare share_;

  std::mutex mutex_;  // membership_, stop_, leaving_ between the fleet thread and Leave/Stop
  std::condition_variable wake_;
  FleetMembership membership_;
  bool stop_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  msg::FleetMember heartbeat_;
  msg::FleetMember received_;
  std::thread thread_;
};

}  // namespace imupos::runtime
