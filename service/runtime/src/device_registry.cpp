#include "imupos/runtime/device_registry.hpp"

#include <algorithm>

namespace imupos::runtime {

namespace {
// Probation candidates looked at per refused newcomer: a bound on the work a flood can cause.
constexpr std::size_t kEvictionProbes = 8;
}  // namespace

DeviceRegistry::DeviceRegistry(const DeviceRegistryConfig& config)
    : config_(config), probation_(std::max<std::size_t>(config.max_devices, 1)) {
  devices_.reserve(config_.max_devices * 2);
  refused_.reserve(kMaxRefusedTracked * 2);
  free_slots_.reserve(config_.max_devices);
  events_.reserve(config_.max_devices);
}

Admitted DeviceRegistry::Admit(const DeviceKey& key, std::int64_t now_ns) {
  if (key.length == 0) {
    ++samples_bad_device_id_;
    return {};
  }
  const auto it = devices_.find(key);
  if (it != devices_.end()) {
    Admitted known;
    known.admission = Admission::kKnown;
    known.slot = it->second.slot;
    known.tracker = &it->second.tracker;
    return known;
  }
  Admitted created;
  if (devices_.size() >= config_.max_devices) {
    if (!EvictOnProbation(now_ns, &created.evicted_event)) return Refuse(key);
    created.evicted = true;
  }
  Entry& entry = devices_.emplace(key, Entry{TakeSlot(), DeviceTracker(config_.writer_takeover_ns)})
                     .first->second;
  ++devices_created_;
  if (probation_.full()) probation_.PopFront();  // only keys of devices gone since
  probation_.PushBack(key);
  created.admission = Admission::kCreated;
  created.slot = entry.slot;
  created.tracker = &entry.tracker;
  return created;
}

bool DeviceRegistry::EvictOnProbation(std::int64_t now_ns, SilenceEvent* evicted) {
  for (std::size_t probe = 0; probe < kEvictionProbes && !probation_.empty(); ++probe) {
    const DeviceKey key = probation_.front();
    probation_.PopFront();
    const auto it = devices_.find(key);
    if (it == devices_.end() || it->second.tracker.readings() >= kEstablishedReadings) continue;
    const std::int64_t silent_ns = it->second.tracker.silent_ns(now_ns);
    if (silent_ns <= config_.stale_after_ns) {
      probation_.PushBack(key);  // still sending: looked at again later
      continue;
    }
    evicted->kind = SilenceEvent::Kind::kEvicted;
    evicted->key = key;
    evicted->slot = it->second.slot;
    evicted->silent_ns = silent_ns;
    evicted->counters = it->second.tracker.counters();
    free_slots_.push_back(it->second.slot);
    devices_.erase(it);
    ++devices_evicted_;
    return true;
  }
  return false;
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
