// The fleet's pure parts (docs/scaling.md): the device-id buckets and their owners by rendezvous
// hashing, the filter's parameter and its reading of a serialized sample, the membership one
// member keeps (settle, lease, hand-off overlap, leaving), and the registry's hand-off.
#include <gtest/gtest.h>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "imupos/dds/fleet.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/runtime/device_registry.hpp"
#include "imupos/runtime/fleet_membership.hpp"

namespace imupos::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::uint32_t kBuckets = 64;

std::vector<std::string> Ids(int n) {
  std::vector<std::string> ids;
  for (int h = 0; h < 3; ++h) {
    for (int d = 0; d < n / 3; ++d)
      ids.push_back("h" + std::to_string(h) + "-" + std::to_string(d));
  }
  return ids;
}

TEST(FleetBuckets, ADeviceIdHasOneBucketOnEveryHost) {
  // Pinned: another host, build or implementation must give the same bucket, or two members
  // would serve the device (or none).
  EXPECT_EQ(dds::DeviceBucket("headset-0", kBuckets), dds::DeviceBucket("headset-0", kBuckets));
  EXPECT_EQ(dds::DeviceBucket("headset-0", 1), 0u);
  for (const std::string& id : Ids(300)) EXPECT_LT(dds::DeviceBucket(id, kBuckets), kBuckets);
  // FNV-1a 64 then splitmix64's finaliser, modulo the buckets (checked by hand in Python).
  EXPECT_EQ(dds::DeviceBucket("headset-0", 256), 29u);
  EXPECT_EQ(dds::DeviceBucket("h1-42", 64), 54u);
}

TEST(FleetBuckets, SimilarIdsSpreadOverTheBuckets) {
  std::map<std::uint32_t, int> per_bucket;
  for (const std::string& id : Ids(300)) ++per_bucket[dds::DeviceBucket(id, kBuckets)];
  // 300 ids in 64 buckets: about 4.7 each; every bucket used by some and none by a crowd.
  EXPECT_GE(per_bucket.size(), 58u);
  for (const auto& [bucket, n] : per_bucket) EXPECT_LE(n, 14) << "bucket " << bucket;
}

TEST(FleetOwners, EveryBucketHasExactlyOneOwner) {
  const std::vector<std::string> members = {"fleet-a", "fleet-b", "fleet-c"};
  std::map<std::uint32_t, int> owners;
  for (const std::string& m : members) {
    const dds::BucketSet owned = dds::OwnedBuckets(members, m, kBuckets);
    EXPECT_GE(owned.Count(), 12u) << m;  // an even share is 21.3
    EXPECT_LE(owned.Count(), 31u) << m;
    for (std::uint32_t b = 0; b < kBuckets; ++b) owners[b] += owned.Has(b) ? 1 : 0;
  }
  for (std::uint32_t b = 0; b < kBuckets; ++b) EXPECT_EQ(owners[b], 1) << "bucket " << b;
  EXPECT_EQ(dds::OwnedBuckets({"fleet-a"}, "fleet-a", kBuckets).Count(), kBuckets);
  EXPECT_EQ(dds::OwnedBuckets({"fleet-a"}, "fleet-x", kBuckets).Count(), 0u);
}

TEST(FleetOwners, AMemberLeavingMovesOnlyItsBuckets) {
  const std::vector<std::string> three = {"fleet-a", "fleet-b", "fleet-c"};
  const std::vector<std::string> two = {"fleet-a", "fleet-c"};
  for (const std::string& m : two) {
    const dds::BucketSet before = dds::OwnedBuckets(three, m, kBuckets);
    const dds::BucketSet after = dds::OwnedBuckets(two, m, kBuckets);
    for (std::uint32_t b = 0; b < kBuckets; ++b) {
      if (before.Has(b)) {
        EXPECT_TRUE(after.Has(b)) << m << " lost bucket " << b;
      }
    }
  }
}

TEST(FleetFilterParameter, RoundTripsAndRefusesAnythingElse) {
  dds::BucketSet set;
  for (std::uint32_t b : {0u, 1u, 63u, 64u, 200u, 255u}) set.Set(b);
  const std::string text = set.ToParameter();
  EXPECT_EQ(text.size(), 64u);
  const std::optional<dds::BucketSet> back = dds::BucketSet::FromParameter(text);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(*back, set);
  EXPECT_EQ(back->Count(), 6u);
  EXPECT_FALSE(dds::BucketSet::FromParameter(text.substr(1)).has_value());
  EXPECT_FALSE(dds::BucketSet::FromParameter(std::string(64, 'g')).has_value());
  EXPECT_EQ(dds::BucketSet::FromParameter(std::string(64, '0'))->Count(), 0u);
}

// A reading serialized as the headset sends it.
eprosima::fastrtps::rtps::SerializedPayload_t Serialized(const std::string& id, bool batch) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(4096);
  if (batch) {
    msg::ImuBatch m;
    m.device_id(id);
    m.readings().resize(3);
    msg::ImuBatchPubSubType type;
    EXPECT_TRUE(type.serialize(&m, &payload));
  } else {
    msg::Imu m;
    m.device_id(id);
    m.reading().seq(7);
    msg::ImuPubSubType type;
    EXPECT_TRUE(type.serialize(&m, &payload));
  }
  return payload;
}

TEST(FleetFilter, ReadsTheDeviceIdOfASerializedReading) {
  for (bool batch : {false, true}) {
    for (const std::string id : {"h0-1", "headset-299", "x", "fifteen-chars-x"}) {
      const auto payload = Serialized(id, batch);
      const auto read = dds::PayloadDeviceId(payload.data, payload.length);
      ASSERT_TRUE(read.has_value()) << id;
      EXPECT_EQ(*read, id);
    }
  }
  const unsigned char junk[] = {0x00, 0x01, 0, 0, 0xff, 0xff, 0xff, 0xff, 'a', 0};
  EXPECT_FALSE(dds::PayloadDeviceId(junk, sizeof junk).has_value());
  EXPECT_FALSE(dds::PayloadDeviceId(junk, 3).has_value());
}

TEST(FleetFilter, PassesTheReadingsOfTheBucketsItIsGivenAndTheNewOnesAfterAnUpdate) {
  dds::FleetFilterFactory factory;
  const std::string a = "h0-1";
  const std::uint32_t bucket_a = dds::DeviceBucket(a, kBuckets);
  std::string b = "h0-2";
  for (int i = 3; dds::DeviceBucket(b, kBuckets) == bucket_a; ++i) b = "h0-" + std::to_string(i);
  dds::BucketSet only_a;
  only_a.Set(bucket_a);
  const std::string parameter = only_a.ToParameter();
  const std::string buckets = std::to_string(kBuckets);
  eprosima::fastdds::dds::LoanableSequence<const char*> params(2);
  params.length(2);
  params[0] = parameter.c_str();
  params[1] = buckets.c_str();
  eprosima::fastdds::dds::IContentFilter* filter = nullptr;
  ASSERT_EQ(factory.create_content_filter(dds::kFleetFilterClass, "imupos::msg::Imu", nullptr,
                                          dds::kFleetFilterExpression, params, filter),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  ASSERT_NE(filter, nullptr);
  const eprosima::fastdds::dds::IContentFilter::FilterSampleInfo info;
  const eprosima::fastrtps::rtps::GUID_t reader;
  EXPECT_TRUE(filter->evaluate(Serialized(a, false), info, reader));
  EXPECT_FALSE(filter->evaluate(Serialized(b, false), info, reader));
  EXPECT_FALSE(filter->evaluate(Serialized(b, true), info, reader));

  // set_expression_parameters: the same filter, a null expression, the new buckets.
  dds::BucketSet only_b;
  only_b.Set(dds::DeviceBucket(b, kBuckets));
  const std::string parameter_b = only_b.ToParameter();
  params[0] = parameter_b.c_str();
  eprosima::fastdds::dds::IContentFilter* same = filter;
  ASSERT_EQ(factory.create_content_filter(dds::kFleetFilterClass, "imupos::msg::Imu", nullptr,
                                          nullptr, params, same),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  EXPECT_EQ(same, filter);
  EXPECT_FALSE(filter->evaluate(Serialized(a, false), info, reader));
  EXPECT_TRUE(filter->evaluate(Serialized(b, true), info, reader));

  params[1] = "0";
  EXPECT_NE(factory.create_content_filter(dds::kFleetFilterClass, "imupos::msg::Imu", nullptr,
                                          nullptr, params, same),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  params[1] = buckets.c_str();
  params[0] = "not a mask";
  EXPECT_NE(factory.create_content_filter(dds::kFleetFilterClass, "imupos::msg::Imu", nullptr,
                                          nullptr, params, same),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  factory.delete_content_filter(dds::kFleetFilterClass, filter);
}

FleetMembershipConfig MemberConfig(const std::string& self) {
  FleetMembershipConfig c;
  c.self = self;
  c.fleet = "test";
  c.buckets = kBuckets;
  c.lease_ns = 1000 * kMs;
  c.handoff_ns = 500 * kMs;
  c.settle_ns = 1000 * kMs;
  return c;
}

FleetHeartbeat Beat(const std::string& id, std::vector<std::string> view = {}) {
  FleetHeartbeat h;
  h.service_id = id;
  h.fleet = "test";
  h.buckets = kBuckets;
  h.view = std::move(view);
  return h;
}

TEST(FleetMembership, ServesNothingUntilItHasHeardTheMembersThenItsShare) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  EXPECT_FALSE(m.Update(500 * kMs));
  EXPECT_EQ(m.serving().Count(), 0u);
  m.OnHeartbeat(Beat("fleet-b"), 600 * kMs);
  EXPECT_TRUE(m.Update(1000 * kMs));
  EXPECT_EQ(m.members(), (std::vector<std::string>{"fleet-a", "fleet-b"}));
  EXPECT_EQ(m.owned(), dds::OwnedBuckets({"fleet-a", "fleet-b"}, "fleet-a", kBuckets));
  EXPECT_EQ(m.serving(), m.owned());
  EXPECT_EQ(m.adopted().Count(), 0u);  // the first share is not a takeover
  EXPECT_EQ(m.changes(), 0u);
}

TEST(FleetMembership, ANewMemberWaitsForEveryMemberItsPeersNameBeforeTakingAShare) {
  FleetMembership m(MemberConfig("fleet-d"), 0);
  m.OnHeartbeat(Beat("fleet-a", {"fleet-a", "fleet-b"}), 900 * kMs);
  EXPECT_FALSE(m.Update(1000 * kMs));  // fleet-b is named but not heard yet
  EXPECT_EQ(m.serving().Count(), 0u);
  m.OnHeartbeat(Beat("fleet-a", {"fleet-a", "fleet-b"}), 1400 * kMs);
  m.OnHeartbeat(Beat("fleet-b", {"fleet-a", "fleet-b"}), 1500 * kMs);
  EXPECT_TRUE(m.Update(1500 * kMs));
  EXPECT_EQ(m.owned(), dds::OwnedBuckets({"fleet-a", "fleet-b", "fleet-d"}, "fleet-d", kBuckets));
  // A member named but never heard holds a newcomer back for three settle times at most.
  FleetMembership late(MemberConfig("fleet-e"), 0);
  for (std::int64_t t = 900; t < 3000; t += 200) {
    late.OnHeartbeat(Beat("fleet-a", {"fleet-a", "fleet-x"}), t * kMs);
  }
  EXPECT_FALSE(late.Update(2900 * kMs));
  late.OnHeartbeat(Beat("fleet-a", {"fleet-a", "fleet-x"}), 3000 * kMs);
  EXPECT_TRUE(late.Update(3000 * kMs));
}

TEST(FleetMembership, AMemberThatHearsNobodyServesAloneAfterThreeSettleTimes) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  EXPECT_FALSE(m.Update(2999 * kMs));
  EXPECT_TRUE(m.Update(3000 * kMs));
  EXPECT_EQ(m.serving().Count(), kBuckets);
}

TEST(FleetMembership, AMemberWhoseHeartbeatsStopIsGoneAfterTheLeaseAndItsBucketsAdopted) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  m.OnHeartbeat(Beat("fleet-b"), 900 * kMs);
  m.Update(1000 * kMs);
  const dds::BucketSet with_b = m.owned();
  m.OnHeartbeat(Beat("fleet-b"), 1100 * kMs);
  EXPECT_FALSE(m.Update(2000 * kMs));  // 0.9 s since its heartbeat: within the lease
  EXPECT_TRUE(m.Update(2101 * kMs));
  EXPECT_EQ(m.members(), (std::vector<std::string>{"fleet-a"}));
  EXPECT_EQ(m.owned().Count(), kBuckets);
  EXPECT_EQ(m.adopted().Count(), kBuckets - with_b.Count());
  EXPECT_EQ(m.changes(), 1u);
}

TEST(FleetMembership, ABucketLostToANewMemberIsServedForTheHandOffThenLetGo) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  m.Update(3000 * kMs);
  EXPECT_EQ(m.serving().Count(), kBuckets);
  m.OnHeartbeat(Beat("fleet-b"), 3200 * kMs);
  m.Update(3200 * kMs);
  const dds::BucketSet owned = dds::OwnedBuckets({"fleet-a", "fleet-b"}, "fleet-a", kBuckets);
  EXPECT_EQ(m.owned(), owned);
  EXPECT_EQ(m.serving().Count(), kBuckets);  // the overlap
  m.OnHeartbeat(Beat("fleet-b"), 3600 * kMs);
  EXPECT_FALSE(m.Update(3650 * kMs));
  EXPECT_TRUE(m.Update(3700 * kMs));
  EXPECT_EQ(m.serving(), owned);
}

TEST(FleetMembership, ALeavingMemberIsHandedOverOnceThePeersCountItOut) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  m.OnHeartbeat(Beat("fleet-b", {"fleet-a", "fleet-b"}), 900 * kMs);
  m.Update(1000 * kMs);
  m.Leave(1100 * kMs);
  m.Update(1100 * kMs);
  EXPECT_EQ(m.owned().Count(), 0u);
  EXPECT_GT(m.serving().Count(), 0u);  // until the hand-off time
  EXPECT_FALSE(m.HandedOver());        // fleet-b still counts it
  m.Update(1900 * kMs);                // past the hand-off time, not handed over: still served
  EXPECT_EQ(m.serving(), dds::OwnedBuckets({"fleet-a", "fleet-b"}, "fleet-a", kBuckets));
  m.OnHeartbeat(Beat("fleet-b", {"fleet-b"}), 2000 * kMs);
  EXPECT_TRUE(m.HandedOver());
  m.Update(2000 * kMs);
  EXPECT_GT(m.serving().Count(), 0u);
  m.Update(2400 * kMs);
  EXPECT_EQ(m.serving().Count(), 0u);
}

TEST(FleetMembership, HeartbeatsOfAnotherFleetOrBucketCountAreLeftOut) {
  FleetMembership m(MemberConfig("fleet-a"), 0);
  FleetHeartbeat other = Beat("fleet-x");
  other.fleet = "other";
  m.OnHeartbeat(other, 900 * kMs);
  FleetHeartbeat mismatched = Beat("fleet-y");
  mismatched.buckets = 32;
  m.OnHeartbeat(mismatched, 900 * kMs);
  m.OnHeartbeat(Beat("fleet-a"), 900 * kMs);  // its own
  m.Update(1000 * kMs);
  EXPECT_EQ(m.members(), (std::vector<std::string>{"fleet-a"}));
  EXPECT_EQ(m.mismatched(), 1u);
}

TEST(DeviceRegistryHandOff, ReleasesExactlyTheDevicesNotKept) {
  DeviceRegistryConfig config;
  config.max_devices = 8;
  config.stale_after_ns = 1000 * kMs;
  config.release_after_ns = 4000 * kMs;
  DeviceRegistry registry(config);
  for (const char* id : {"a", "b", "c"}) registry.Admit(DeviceKey::From(id), 0);
  const auto& events = registry.HandOff([](const DeviceKey& key) { return key.view() != "b"; });
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].key.view(), "b");
  EXPECT_EQ(events[0].kind, SilenceEvent::Kind::kHandedOff);
  EXPECT_EQ(registry.size(), 2u);
  EXPECT_EQ(registry.devices_handed_off(), 1u);
  EXPECT_EQ(registry.devices_released(), 0u);
  EXPECT_EQ(registry.Admit(DeviceKey::From("b"), 10).admission, Admission::kCreated);
}

}  // namespace
}  // namespace imupos::runtime
