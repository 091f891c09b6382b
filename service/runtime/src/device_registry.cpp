#include "imupos/runtime/device_registry.hpp"

namespace imupos::runtime {

DeviceRegistry::DeviceRegistry(const DeviceRegistryConfig& config) : config_(config) {
  devices_.reserve(config_.max_devices * 2);
  refused_.reserve(kMaxRefusedTracked * 2);
  free_slots_.reserve(config_.max_devices);
  events_.reserve(config_.max_devices);
}

Admitted DeviceRegistry::Admit(const DeviceKey& key) {
  if (key.length == 0) {
    ++samples_bad_device_id_;
    return {};
  }
  const auto it = devices_.find(key);
  if (it != devices_.end()) return {Admission::kKnown, it->second.slot, &it->second.tracker};
  if (devices_.size() >= config_.max_devices) return Refuse(key);
  Entry& entry = devices_.emplace(key, Entry{TakeSlot(), DeviceTracker()}).first->second;
  ++devices_created_;
  return {Admission::kCreated, entry.slot, &entry.tracker};
}

Admitted DeviceRegistry::Refuse(const DeviceKey& key) {
  ++samples_refused_;
  Admitted refused;
  refused.admission = refused_.size() < kMaxRefusedTracked && refused_.insert(key).second
                          ? Admission::kRefusedFirst
                          : Admission::kRefused;
  return refused;
}

std::size_t DeviceRegistry::TakeSlot() noexcept {
  if (free_slots_.empty()) return next_slot_++;
  const std::size_t slot = free_slots_.back();
  free_slots_.pop_back();
  return slot;
}

const std::vector<SilenceEvent>& DeviceRegistry::Sweep(std::int64_t now_ns) {
  events_.clear();
  for (auto it = devices_.begin(); it != devices_.end();) {
    Entry& entry = it->second;
    SilenceEvent event;
    event.key = it->first;
    event.slot = entry.slot;
    event.silent_ns = entry.tracker.silent_ns(now_ns);
    event.counters = entry.tracker.counters();
    if (event.silent_ns > config_.release_after_ns) {
      event.kind = SilenceEvent::Kind::kReleased;
      events_.push_back(event);
      free_slots_.push_back(entry.slot);
      ++devices_released_;
      it = devices_.erase(it);
      continue;
    }
    if (entry.tracker.MarkStaleIfSilent(now_ns, config_.stale_after_ns)) {
      event.kind = SilenceEvent::Kind::kStale;
      events_.push_back(event);
    }
    ++it;
  }
  return events_;
}

}  // namespace imupos::runtime
