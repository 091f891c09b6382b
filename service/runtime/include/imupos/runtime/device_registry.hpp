// The devices the service holds: up to max_devices, each with a DeviceTracker and a slot number
// in [0, max_devices) under which the caller keeps what it owns per device (its estimator, its
// output messages). Readings of further devices are refused and counted; a device silent for
// stale_after_ns is marked stale and one silent for release_after_ns is released (its slot freed
// for another device). When all slots are held, a device on probation (fewer than
// kEstablishedReadings readings: a flood of ids sends one or a few each) that has been silent for
// stale_after_ns is evicted for the newcomer; established devices keep their slots until
// released, so a flood of new ids cannot starve the devices the service knows. Pure: no DDS, no
// clock (every time is passed in), no logging. Admit allocates only when a device is created or
// refused for the first time; Sweep never allocates.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "imupos/core/ring_buffer.hpp"
#include "imupos/runtime/device_key.hpp"
#include "imupos/runtime/device_tracker.hpp"

namespace imupos::runtime {

struct DeviceRegistryConfig {
  std::size_t max_devices = 64;
  std::int64_t stale_after_ns = 0;      // silence (service clock) after which a device is stale
  std::int64_t release_after_ns = 0;    // silence after which it is released
  std::int64_t writer_takeover_ns = 0;  // DeviceTracker's takeover_after_ns
};

// Distinct refused device ids remembered (for the distinct count); beyond it only samples count.
constexpr std::size_t kMaxRefusedTracked = 4096;
// Readings after which a device is established and no longer evicted for a newcomer (0.1 s at
// 1 kHz, 1 s at 100 Hz).
constexpr std::uint64_t kEstablishedReadings = 100;

enum class Admission : std::uint8_t {
  kKnown,         // held already
  kCreated,       // its first reading: now held (the caller sets up its slot)
  kRefused,       // max_devices are held: the reading is refused and counted
  kRefusedFirst,  // the same, and the first refusal of this id (among kMaxRefusedTracked)
  kBadId,         // an empty device id: the reading is counted and dropped
};

// A device that Sweep found silent.
struct SilenceEvent {
  enum class Kind : std::uint8_t {
    kStale,      // newly stale (once per silence)
    kReleased,   // forgotten: its slot is free again, the caller lets go of what it kept there
    kEvicted,    // the same, on probation and silent, for a newcomer when all slots were held
    kHandedOff,  // the same, because another service now serves it (fleet.enabled)
  };
  Kind kind = Kind::kStale;
  DeviceKey key;
  std::size_t slot = 0;
  std::int64_t silent_ns = 0;
  StreamCounters counters;  // the device's stream counts (the last ones, when released)
};

struct Admitted {
  Admission admission = Admission::kBadId;
  std::size_t slot = 0;              // kKnown and kCreated: the device's slot
  DeviceTracker* tracker = nullptr;  // kKnown and kCreated: valid until the device is released
  // kCreated only: a device on probation was evicted to make room (the caller lets go of what it
  // kept in evicted_event.slot first: the newcomer takes that slot).
  bool evicted = false;
  SilenceEvent evicted_event;
};

class DeviceRegistry {
 public:
  // Allocates for max_devices devices up front.
  explicit DeviceRegistry(const DeviceRegistryConfig& config);

  // The device of a reading arriving at now_ns (service clock; then, when held,
  // tracker->OnReading with that reading).
  Admitted Admit(const DeviceKey& key, std::int64_t now_ns);

  // Marks stale and releases by silence at now_ns (service clock). The events, in the order
  // found, stay valid until the next call.
  const std::vector<SilenceEvent>& Sweep(std::int64_t now_ns);
  // Releases every device held for which keep(const DeviceKey&) is false (fleet.enabled: its
  // bucket went to another member). The events (kHandedOff) stay valid until the next call of
  // Sweep or HandOff; allocates nothing.
  template <class Keep>
  const std::vector<SilenceEvent>& HandOff(Keep&& keep) {
    events_.clear();
    for (auto it = devices_.begin(); it != devices_.end();) {
      if (keep(it->first)) {
        ++it;
        continue;
      }
      SilenceEvent event;
      event.kind = SilenceEvent::Kind::kHandedOff;
      event.key = it->first;
      event.slot = it->second.slot;
      event.counters = it->second.tracker.counters();
      events_.push_back(event);
      free_slots_.push_back(it->second.slot);
      ++devices_handed_off_;
      it = devices_.erase(it);
    }
    return events_;
  }
  // The tracker of a device held, or nullptr; creates nothing.
  // The slot of a device held, in *slot; false when it is not held.
  bool FindSlot(const DeviceKey& key, std::size_t* slot) const noexcept {
    const auto it = devices_.find(key);
    if (it == devices_.end()) return false;
    *slot = it->second.slot;
    return true;
  }
  // With slot, also the device's slot there.
  DeviceTracker* Find(const DeviceKey& key, std::size_t* slot = nullptr) noexcept {
    const auto it = devices_.find(key);
    if (it == devices_.end()) return nullptr;
    if (slot != nullptr) *slot = it->second.slot;
    return &it->second.tracker;
  }
  // A writer left DDS: every device it owned may be taken over by the next writer at once.
  void WriterGone(const WriterId& writer) noexcept {
    for (auto& [key, entry] : devices_) entry.tracker.WriterGone(writer);
  }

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
  std::uint64_t devices_evicted() const noexcept { return devices_evicted_; }
  std::uint64_t devices_handed_off() const noexcept { return devices_handed_off_; }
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
  // A device on probation silent for stale_after_ns, forgotten; false when there is none.
  bool EvictOnProbation(std::int64_t now_ns, SilenceEvent* evicted);

  DeviceRegistryConfig config_;
  std::unordered_map<DeviceKey, Entry, DeviceKeyHash> devices_;
  std::unordered_set<DeviceKey, DeviceKeyHash> refused_;
  std::vector<std::size_t> free_slots_;  // released slots, reused first
  std::size_t next_slot_ = 0;            // slots below it have been used
  std::vector<SilenceEvent> events_;
  core::RingBuffer<DeviceKey> probation_;  // devices in creation order, not yet known established
  std::uint64_t devices_created_ = 0;
  std::uint64_t devices_released_ = 0;
  std::uint64_t devices_evicted_ = 0;
  std::uint64_t devices_handed_off_ = 0;
  std::uint64_t samples_refused_ = 0;
  std::uint64_t samples_bad_device_id_ = 0;
};

}  // namespace imupos::runtime
