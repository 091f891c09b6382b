// Sharing the devices among the services of a fleet (docs/scaling.md): every device id falls in
// one of a fixed number of buckets by a hash every host computes alike, each bucket is owned by
// one live member by rendezvous hashing, and each service reads imupos/imu and imupos/imu_batch
// through a content-filtered topic of the filter class kFleetFilterClass whose one parameter is
// the set of buckets it owns. The filter reads the device id straight from the serialized sample
// (the key is the first member of both input types), so a reading not owned is dropped before it
// is deserialized or queued.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace imupos::dds {

// The filter class the service registers on its participant. A writer's participant that
// registers it too (imupos-headset's and the bridge's, through ImuSender) filters on the writer's
// side, so that each member is sent only its share; any other writer sends every reading and the
// reader's side filters.
constexpr const char* kFleetFilterClass = "IMUPOS_FLEET_BUCKETS";
// The expression of the filtered topics (Fast DDS passes an empty expression unfiltered): %0 the
// buckets served (BucketSet::ToParameter), %1 the number of buckets, so that a writer's side
// needs no configuration of its own.
constexpr const char* kFleetFilterExpression = "bucket(device_id) IN %0 OF %1";
// The most buckets a fleet may have (fleet.buckets): the parameter is a hex mask of this many bits,
// 64 characters, within DDS's 255-character parameter bound.
constexpr std::uint32_t kMaxFleetBuckets = 256;

// The bucket of a device id among `buckets` (>= 1): FNV-1a over the id's bytes, finished by a
// 64-bit mixer so that ids differing in their last character spread over every bucket. The same
// on every host and in every language that implements it.
std::uint32_t DeviceBucket(std::string_view device_id, std::uint32_t buckets) noexcept;

// The rendezvous (highest random weight) score of member for bucket: the bucket's owner is the
// live member with the highest score (ties to the smaller name). When a member leaves, only its
// buckets move, each to the member with the next highest score; the others keep theirs.
std::uint64_t RendezvousScore(std::string_view member, std::uint32_t bucket) noexcept;

// A set of buckets in [0, kMaxFleetBuckets).
class BucketSet {
 public:
  void Set(std::uint32_t bucket) noexcept { words_[bucket / 64] |= Bit(bucket); }
  bool Has(std::uint32_t bucket) const noexcept { return (words_[bucket / 64] & Bit(bucket)) != 0; }
  std::size_t Count() const noexcept;
  bool operator==(const BucketSet& other) const noexcept { return words_ == other.words_; }
  bool operator!=(const BucketSet& other) const noexcept { return !(*this == other); }
  // The filter's parameter: kMaxFleetBuckets / 4 hex digits, bucket 0 the lowest bit of the last.
  std::string ToParameter() const;
  // nullopt unless exactly that form.
  static std::optional<BucketSet> FromParameter(std::string_view text);
  const std::array<std::uint64_t, kMaxFleetBuckets / 64>& words() const noexcept { return words_; }

 private:
  static std::uint64_t Bit(std::uint32_t bucket) noexcept {
    return std::uint64_t{1} << (bucket % 64);
  }
  std::array<std::uint64_t, kMaxFleetBuckets / 64> words_{};
};

// The buckets `member` owns among `buckets` when `members` are the live ones (member among them).
BucketSet OwnedBuckets(const std::vector<std::string>& members, const std::string& member,
                       std::uint32_t buckets);

// The device id of a serialized imupos/imu or imupos/imu_batch sample (XCDR1 or XCDR2, either
// byte order, final extensibility: the key string right after the encapsulation header); nullopt
// when the payload is not that.
std::optional<std::string_view> PayloadDeviceId(const unsigned char* data,
                                                std::uint32_t length) noexcept;

// The filter of one filtered topic: passes a reading whose device's bucket is in its set. The set
// is replaced by set_expression_parameters (on the service's fleet thread) while Fast DDS's
// receive threads (or, on a writer's side, its writing thread) evaluate: each word is an atomic,
// so a reading sees the old or the new mask.
// A payload the filter cannot read passes (served twice is better than dropped).
class FleetFilter : public eprosima::fastdds::dds::IContentFilter {
 public:
  FleetFilter() = default;
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& sample_info,
                const GUID_t& reader_guid) const override;
  void Assign(const BucketSet& owned, std::uint32_t buckets) noexcept;
  // Readings evaluated and passed, for the tests and the status.
  std::uint64_t evaluated() const noexcept { return evaluated_.load(std::memory_order_relaxed); }
  std::uint64_t passed() const noexcept { return passed_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint32_t> buckets_{1};
  std::array<std::atomic<std::uint64_t>, kMaxFleetBuckets / 64> words_{};
  mutable std::atomic<std::uint64_t> evaluated_{0};
  mutable std::atomic<std::uint64_t> passed_{0};
};

// Makes the FleetFilter of each filtered topic; register on the participant under
// kFleetFilterClass before creating the topics, keep alive as long as the participant.
class FleetFilterFactory : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(
      const char* filter_class_name, const char* type_name,
      const eprosima::fastdds::dds::TopicDataType* data_type, const char* filter_expression,
      const ParameterSeq& filter_parameters,
      eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(
      const char* filter_class_name,
      eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};

// The filter's parameters: the buckets served and their number.
std::vector<std::string> FleetFilterParameters(const BucketSet& serving, std::uint32_t buckets);

}  // namespace imupos::dds
