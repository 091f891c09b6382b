// The devices the service holds: up to max_devices, each with a DeviceTracker and a slot number
// in [0, max_devices) under which the caller keeps what it owns per device (its estimator, its
// output messages). Readings of further devices are refused and counted; a device silent for
// stale_after_ns is marked stale and one silent for release_after_ns is released (its slot freed
// for another device). Pure: no DDS, no clock (every time is passed in), no logging. Admit
// allocates only when a device is created or refused for the first time; Sweep never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "imupos/runtime/device_key.hpp"
#include "imupos/runtime/device_tracker.hpp"

namespace imupos::runtime {

struct DeviceRegistryConfig {
  std::size_t max_devices = 64;
  std::int64_t stale_after_ns = 0;    // silence (service clock) after which a device is stale
  std::int64_t release_after_ns = 0;  // silence after which it is released
};

// Distinct refused device ids remembered (for the distinct count); beyond it only samples count.
constexpr std::size_t kMaxRefusedTracked = 4096;

enum class Admission : std::uint8_t {
  kKnown,         // held already
  kCreated,       // its first reading: now held (the caller sets up its slot)
  kRefused,       // max_devices are held: the reading is refused and counted
  kRefusedFirst,  // the same, and the first refusal of this id (among kMaxRefusedTracked)
  kBadId,         // an empty device id: the reading is counted and dropped
};

struct Admitted {
  Admission admission = Admission::kBadId;
  std::size_t slot = 0;              // kKnown and kCreated: the device's slot
  DeviceTracker* tracker = nullptr;  // kKnown and kCreated: valid until the device is released
};

// A device that Sweep found silent.
struct SilenceEvent {
  enum class Kind : std::uint8_t {
    kStale,     // newly stale (once per silence)
    kReleased,  // forgotten: its slot is free again, the caller lets go of what it kept there
  };
  Kind kind = Kind::kStale;
  DeviceKey key;
  std::size_t slot = 0;
  std::int64_t silent_ns = 0;
  StreamCounters counters;  // the device's stream counts (the last ones, when released)
};

class DeviceRegistry {
 public:
  // Allocates for max_devices devices up front.
  explicit DeviceRegistry(const DeviceRegistryConfig& config);

  // The device of a reading (then, when held, tracker->OnReading with that reading).
  Admitted Admit(const DeviceKey& key);

  // Marks stale and releases by silence at now_ns (service clock). The events, in the order
  // found, stay valid until the next call.
  const std::vector<SilenceEvent>& Sweep(std::int64_t now_ns);

  // f(const DeviceKey&, std::size_t slot, const DeviceTracker&) for every device held, in no
  // particular order.
  template <class F>
  void ForEach(F&& f) const {
    for (const auto& [key, entry] : devices_) f(key, entry.slot, entry.tracker);
  }

  std::size_t max_devices() const noexcept { return config_.max_devices; }
  std::size_t size() const noexcept { return devices_.size(); }
  std::uint64_t devices_created() const noexcept { return devices_created_; }
  std::uint64_t devices_released() const noexcept { return devices_released_; }
  std::uint64_t devices_refused() const noexcept { return refused_.size(); }
  std::uint64_t samples_refused() const noexcept { return samples_refused_; }
  std::uint64_t samples_bad_device_id() const noexcept { return samples_bad_device_id_; }

 private:
  struct Entry {
    std::size_t slot = 0;
    DeviceTracker tracker;
  };

  Admitted Refuse(const DeviceKey& key);
  std::size_t TakeSlot() noexcept;

  DeviceRegistryConfig config_;
  std::unordered_map<DeviceKey, Entry, DeviceKeyHash> devices_;
  std::unordered_set<DeviceKey, DeviceKeyHash> refused_;
  std::vector<std::size_t> free_slots_;  // released slots, reused first
  std::size_t next_slot_ = 0;            // slots below it have been used
  std::vector<SilenceEvent> events_;
  std::uint64_t devices_created_ = 0;
  std::uint64_t devices_released_ = 0;
  std::uint64_t samples_refused_ = 0;
  std::uint64_t samples_bad_device_id_ = 0;
};

}  // namespace imupos::runtime
