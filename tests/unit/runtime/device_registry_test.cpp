// The devices the service holds: created on a first reading up to max_devices, further ones
// refused and counted (each id logged once), empty ids counted, silent ones marked stale and then
// released, their slots reused. Times are given (the service clock).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "imupos/runtime/device_registry.hpp"

namespace imupos::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

DeviceRegistryConfig Config(std::size_t max_devices) {
  DeviceRegistryConfig config;
  config.max_devices = max_devices;
  config.stale_after_ns = 1000 * kMs;
  config.release_after_ns = 4000 * kMs;
  return config;
}

DeviceKey Key(const std::string& id) { return DeviceKey::From(id); }

// Admits a reading of id arriving at received_ns; returns the admission.
Admission Reading(DeviceRegistry* registry, const std::string& id, std::int64_t received_ns) {
  const Admitted admitted = registry->Admit(Key(id), received_ns);
  if (admitted.tracker != nullptr) admitted.tracker->OnReading(WriterId{}, 0, 0, received_ns);
  return admitted.admission;
}

// Readings of id at received_ns, n of them 1 ms apart; returns the admission of the first.
Admission Readings(DeviceRegistry* registry, const std::string& id, std::int64_t received_ns,
                   std::uint64_t n) {
  Admission first = Admission::kBadId;
  for (std::uint64_t k = 0; k < n; ++k) {
    const Admission a = Reading(registry, id, received_ns + static_cast<std::int64_t>(k) * kMs);
    if (k == 0) first = a;
  }
  return first;
}

std::set<std::string> Held(const DeviceRegistry& registry) {
  std::set<std::string> ids;
  registry.ForEach([&](const DeviceKey& key, std::size_t, const DeviceTracker&) {
    ids.insert(std::string(key.view()));
  });
  return ids;
}

TEST(DeviceRegistry, CreatesOnTheFirstReadingThenKnowsTheDevice) {
  DeviceRegistry registry(Config(4));
  const Admitted created = registry.Admit(Key("a"), 0);
  EXPECT_EQ(created.admission, Admission::kCreated);
  ASSERT_NE(created.tracker, nullptr);
  const Admitted known = registry.Admit(Key("a"), 0);
  EXPECT_EQ(known.admission, Admission::kKnown);
  EXPECT_EQ(known.slot, created.slot);
  EXPECT_EQ(known.tracker, created.tracker);
  EXPECT_EQ(registry.size(), 1u);
  EXPECT_EQ(registry.devices_created(), 1u);
}

TEST(DeviceRegistry, SlotsAreDistinctAndBelowMaxDevices) {
  DeviceRegistry registry(Config(3));
  std::set<std::size_t> slots;
  for (const char* id : {"a", "b", "c"}) slots.insert(registry.Admit(Key(id), 0).slot);
  EXPECT_EQ(slots, (std::set<std::size_t>{0, 1, 2}));
}

TEST(DeviceRegistry, RefusesDevicesBeyondTheMaximumAndCountsThem) {
  DeviceRegistry registry(Config(2));
  EXPECT_EQ(Reading(&registry, "a", 0), Admission::kCreated);
  EXPECT_EQ(Reading(&registry, "b", 0), Admission::kCreated);
  const Admitted refused = registry.Admit(Key("c"), 0);
  EXPECT_EQ(refused.admission, Admission::kRefusedFirst) << "logged once per id";
  EXPECT_EQ(refused.tracker, nullptr);
  EXPECT_EQ(Reading(&registry, "c", 0), Admission::kRefused);
  EXPECT_EQ(Reading(&registry, "d", 0), Admission::kRefusedFirst);
  EXPECT_EQ(Reading(&registry, "a", 0), Admission::kKnown) << "held devices go on";
  EXPECT_EQ(registry.devices_refused(), 2u);
  EXPECT_EQ(registry.samples_refused(), 3u);
  EXPECT_EQ(registry.devices_created(), 2u);
  EXPECT_EQ(Held(registry), (std::set<std::string>{"a", "b"}));
}

TEST(DeviceRegistry, RemembersAtMostTheTrackedNumberOfRefusedIds) {
  DeviceRegistry registry(Config(1));
  Reading(&registry, "held", 0);
  for (std::size_t i = 0; i < kMaxRefusedTracked; ++i) {
    ASSERT_EQ(Reading(&registry, "r" + std::to_string(i), 0), Admission::kRefusedFirst) << i;
  }
  EXPECT_EQ(Reading(&registry, "one-more", 0), Admission::kRefused) << "no longer remembered";
  EXPECT_EQ(registry.devices_refused(), kMaxRefusedTracked);
  EXPECT_EQ(registry.samples_refused(), kMaxRefusedTracked + 1);
}

TEST(DeviceRegistry, CountsEmptyIdsAndHoldsNothingForThem) {
  DeviceRegistry registry(Config(2));
  const Admitted bad = registry.Admit(Key(""), 0);
  EXPECT_EQ(bad.admission, Admission::kBadId);
  EXPECT_EQ(bad.tracker, nullptr);
  EXPECT_EQ(registry.samples_bad_device_id(), 1u);
  EXPECT_EQ(registry.size(), 0u);
  EXPECT_EQ(registry.samples_refused(), 0u);
}

TEST(DeviceRegistry, SilentDevicesGoStaleOnceThenAreReleased) {
  DeviceRegistry registry(Config(4));
  Reading(&registry, "quiet", 0);
  Reading(&registry, "busy", 0);
  EXPECT_TRUE(registry.Sweep(1000 * kMs).empty()) << "silent exactly stale_after: not yet";
  Reading(&registry, "busy", 1000 * kMs);

  const std::vector<SilenceEvent> stale = registry.Sweep(1001 * kMs);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].kind, SilenceEvent::Kind::kStale);
  EXPECT_EQ(stale[0].key.view(), "quiet");
  EXPECT_EQ(stale[0].silent_ns, 1001 * kMs);
  EXPECT_TRUE(registry.Sweep(1500 * kMs).empty()) << "stale is reported once";

  Reading(&registry, "busy", 4000 * kMs);
  const std::vector<SilenceEvent> released = registry.Sweep(4001 * kMs);
  ASSERT_EQ(released.size(), 1u);
  EXPECT_EQ(released[0].kind, SilenceEvent::Kind::kReleased);
  EXPECT_EQ(released[0].key.view(), "quiet");
  EXPECT_EQ(registry.devices_released(), 1u);
  EXPECT_EQ(Held(registry), (std::set<std::string>{"busy"}));
}

TEST(DeviceRegistry, AReleasedDeviceCarriesItsCountsAndComesBackAfresh) {
  DeviceRegistry registry(Config(4));
  const Admitted first = registry.Admit(Key("x"), 0);
  first.tracker->OnReading(WriterId{}, 0, 0, 0);
  first.tracker->OnReading(WriterId{}, 5, 1, 0);  // 4 missing
  const std::vector<SilenceEvent> events = registry.Sweep(4001 * kMs);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SilenceEvent::Kind::kReleased) << "released without a stale sweep";
  EXPECT_EQ(events[0].slot, first.slot);
  EXPECT_EQ(events[0].counters.seq_missing, 4u);

  const Admitted again = registry.Admit(Key("x"), 0);
  EXPECT_EQ(again.admission, Admission::kCreated);
  EXPECT_EQ(again.tracker->counters().seq_missing, 0u);
  EXPECT_EQ(registry.devices_created(), 2u);
}

TEST(DeviceRegistry, ReleaseFreesASlotForARefusedDevice) {
  DeviceRegistry registry(Config(2));
  Readings(&registry, "a", 0, kEstablishedReadings);  // established: never evicted, released
  Reading(&registry, "b", 3500 * kMs);
  EXPECT_EQ(Reading(&registry, "c", 3500 * kMs), Admission::kRefusedFirst);
  const std::vector<SilenceEvent> events = registry.Sweep(4200 * kMs);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, SilenceEvent::Kind::kReleased);
  const std::size_t freed = events[0].slot;
  const Admitted c = registry.Admit(Key("c"), 4200 * kMs);
  EXPECT_FALSE(c.evicted);
  EXPECT_EQ(c.admission, Admission::kCreated);
  EXPECT_EQ(c.slot, freed) << "the released slot is reused";
  EXPECT_EQ(Held(registry), (std::set<std::string>{"b", "c"}));
}

TEST(DeviceRegistry, AFloodOfNewIdsCannotHoldTheSlotsAgainstANewDevice) {
  // 2000 ids with max_devices 64 once held every slot for release_after_s (30 s) and refused
  // every legitimate device that came meanwhile.
  DeviceRegistry registry(Config(64));
  for (int i = 0; i < 2000; ++i) Reading(&registry, "flood" + std::to_string(i), 0);
  EXPECT_EQ(registry.size(), 64u);
  // While the flood's ids are fresh, a newcomer is refused like any other.
  EXPECT_EQ(Reading(&registry, "headset", 500 * kMs), Admission::kRefusedFirst);
  // Once they are silent for stale_after (1 s here), each newcomer takes one's slot.
  const Admitted headset = registry.Admit(Key("headset"), 1001 * kMs);
  EXPECT_EQ(headset.admission, Admission::kCreated);
  ASSERT_TRUE(headset.evicted);
  EXPECT_EQ(headset.evicted_event.kind, SilenceEvent::Kind::kEvicted);
  EXPECT_EQ(headset.evicted_event.key.view().substr(0, 5), "flood");
  EXPECT_EQ(headset.slot, headset.evicted_event.slot) << "the newcomer takes the freed slot";
  EXPECT_EQ(registry.devices_evicted(), 1u);
  EXPECT_EQ(registry.size(), 64u);
}

TEST(DeviceRegistry, EstablishedDevicesKeepTheirSlotsWhenSilent) {
  DeviceRegistry registry(Config(2));
  Readings(&registry, "a", 0, kEstablishedReadings);      // established, then silent
  Readings(&registry, "b", 0, kEstablishedReadings - 1);  // still on probation
  // b is silent, a is silent but established: b goes, a stays until released.
  const Admitted c = registry.Admit(Key("c"), 2000 * kMs);
  EXPECT_EQ(c.admission, Admission::kCreated);
  ASSERT_TRUE(c.evicted);
  EXPECT_EQ(c.evicted_event.key.view(), "b");
  if (c.tracker != nullptr) c.tracker->OnReading(WriterId{}, 0, 0, 2000 * kMs);
  // Now a is established and c is sending: the next newcomer is refused.
  EXPECT_EQ(Reading(&registry, "d", 2500 * kMs), Admission::kRefusedFirst);
  EXPECT_EQ(Held(registry), (std::set<std::string>{"a", "c"}));
  EXPECT_EQ(registry.devices_evicted(), 1u);
}

}  // namespace
}  // namespace imupos::runtime
