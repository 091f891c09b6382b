#include "imupos/dds/fleet.hpp"

#include <algorithm>
#include <bitset>
#include <cstdlib>
#include <cstring>

namespace imupos::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

std::uint64_t Fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset) noexcept {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= kFnvPrime;
  }
  return h;
}

// splitmix64's finaliser: every input bit moves every output bit.
std::uint64_t Mix(std::uint64_t x) noexcept {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

int HexValue(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// The encapsulation identifiers of RTPS 2.x / XTypes 1.3 whose key string follows at once:
// CDR_BE, CDR_LE, PLAIN_CDR2_BE, PLAIN_CDR2_LE.
constexpr std::uint16_t kCdrBe = 0x0000;
constexpr std::uint16_t kCdrLe = 0x0001;
constexpr std::uint16_t kPlainCdr2Be = 0x0006;
constexpr std::uint16_t kPlainCdr2Le = 0x0007;
constexpr std::uint32_t kEncapsulationBytes = 4;

}  // namespace

std::uint32_t DeviceBucket(std::string_view device_id, std::uint32_t buckets) noexcept {
  if (buckets <= 1) return 0;
  return static_cast<std::uint32_t>(Mix(Fnv1a(device_id)) % buckets);
}

std::uint64_t RendezvousScore(std::string_view member, std::uint32_t bucket) noexcept {
  const std::uint64_t h = Fnv1a(member);
  return Mix(h ^ Mix(std::uint64_t{bucket} + 0x9e3779b97f4a7c15ULL));
}

std::size_t BucketSet::Count() const noexcept {
  std::size_t n = 0;
  for (const std::uint64_t w : words_) n += std::bitset<64>(w).count();
  return n;
}

std::string BucketSet::ToParameter() const {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text;
  text.reserve(kMaxFleetBuckets / 4);
  for (std::size_t i = words_.size(); i-- > 0;) {
    for (int shift = 60; shift >= 0; shift -= 4) text += kDigits[(words_[i] >> shift) & 0xf];
  }
  return text;
}

std::optional<BucketSet> BucketSet::FromParameter(std::string_view text) {
  if (text.size() != kMaxFleetBuckets / 4) return std::nullopt;
  BucketSet set;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const int v = HexValue(text[k]);
    if (v < 0) return std::nullopt;
    const std::size_t nibble = text.size() - 1 - k;  // 0: the last digit
    set.words_[nibble / 16] |= static_cast<std::uint64_t>(v) << ((nibble % 16) * 4);
  }
  return set;
}

BucketSet OwnedBuckets(const std::vector<std::string>& members, const std::string& member,
                       std::uint32_t buckets) {
  BucketSet owned;
  for (std::uint32_t b = 0; b < buckets && b < kMaxFleetBuckets; ++b) {
    const std::string* best = nullptr;
    std::uint64_t best_score = 0;
    for (const std::string& m : members) {
      const std::uint64_t score = RendezvousScore(m, b);
      if (best == nullptr || score > best_score || (score == best_score && m < *best)) {
        best = &m;
        best_score = score;
      }
    }
    if (best != nullptr && *best == member) owned.Set(b);
  }
  return owned;
}

std::optional<std::string_view> PayloadDeviceId(const unsigned char* data,
                                                std::uint32_t length) noexcept {
  if (data == nullptr || length < kEncapsulationBytes + 4) return std::nullopt;
  const std::uint16_t id = static_cast<std::uint16_t>((data[0] << 8) | data[1]);
  bool little = false;
  if (id == kCdrLe || id == kPlainCdr2Le) {
    little = true;
  } else if (id != kCdrBe && id != kPlainCdr2Be) {
    return std::nullopt;
  }
  const unsigned char* p = data + kEncapsulationBytes;
  const std::uint32_t n = little ? (std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 |
                                    std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24)
                                 : (std::uint32_t{p[3]} | std::uint32_t{p[2]} << 8 |
                                    std::uint32_t{p[1]} << 16 | std::uint32_t{p[0]} << 24);
  // n counts the terminating NUL; the IDL bounds the id to 15 characters.
  if (n < 1 || n > 16 || length < kEncapsulationBytes + 4 + n) return std::nullopt;
  const char* text = reinterpret_cast<const char*>(p + 4);
  if (text[n - 1] != '\0') return std::nullopt;
  return std::string_view(text, n - 1);
}

bool FleetFilter::evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*info*/,
                           const GUID_t& /*reader_guid*/) const {
  evaluated_.fetch_add(1, std::memory_order_relaxed);
  const std::optional<std::string_view> id = PayloadDeviceId(payload.data, payload.length);
  bool pass = true;
  if (id) {
    const std::uint32_t b = DeviceBucket(*id, buckets_.load(std::memory_order_relaxed));
    pass = (words_[b / 64].load(std::memory_order_relaxed) >> (b % 64) & 1U) != 0;
  }
  if (pass) passed_.fetch_add(1, std::memory_order_relaxed);
  return pass;
}

void FleetFilter::Assign(const BucketSet& owned, std::uint32_t buckets) noexcept {
  buckets_.store(buckets, std::memory_order_relaxed);
  for (std::size_t i = 0; i < words_.size(); ++i) {
    words_[i].store(owned.words()[i], std::memory_order_relaxed);
  }
}

ReturnCode_t FleetFilterFactory::create_content_filter(const char* filter_class_name,
                                                       const char* /*type_name*/,
                                                       const fdds::TopicDataType* /*data_type*/,
                                                       const char* filter_expression,
                                                       const ParameterSeq& filter_parameters,
                                                       fdds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kFleetFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // An update passes a null expression (the old one stays).
  if (filter_expression != nullptr && std::strcmp(filter_expression, kFleetFilterExpression) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_parameters.length() != 2 || filter_parameters[0] == nullptr ||
      filter_parameters[1] == nullptr) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  const std::optional<BucketSet> owned = BucketSet::FromParameter(filter_parameters[0]);
  char* end = nullptr;
  const unsigned long buckets = std::strtoul(filter_parameters[1], &end, 10);
  if (!owned || end == filter_parameters[1] || *end != '\0' || buckets < 1 ||
      buckets > kMaxFleetBuckets) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  auto* filter = static_cast<FleetFilter*>(filter_instance);
  if (filter == nullptr) filter = new FleetFilter();
  filter->Assign(*owned, static_cast<std::uint32_t>(buckets));
  filter_instance = filter;
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t FleetFilterFactory::delete_content_filter(const char* /*filter_class_name*/,
                                                       fdds::IContentFilter* filter_instance) {
  delete static_cast<FleetFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

std::vector<std::string> FleetFilterParameters(const BucketSet& serving, std::uint32_t buckets) {
  return {serving.ToParameter(), std::to_string(buckets)};
}

}  // namespace imupos::dds
