// How the runtime names a device and the writer a reading came from: fixed-size values, usable as
// hash keys without allocating (the per-sample path looks them up).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string_view>

namespace imupos::runtime {

// A device id held by value (the IDL bounds it to 15 characters), usable as a hash key without
// allocating.
struct DeviceKey {
  std::array<char, 16> text{};  // NUL-terminated
  std::uint8_t length = 0;

  static DeviceKey From(std::string_view id) noexcept {
    DeviceKey key;
    key.length = static_cast<std::uint8_t>(id.size() < 15 ? id.size() : 15);
    std::memcpy(key.text.data(), id.data(), key.length);
    return key;
  }
  std::string_view view() const noexcept { return {text.data(), length}; }
  const char* c_str() const noexcept { return text.data(); }
  bool operator==(const DeviceKey& other) const noexcept {
    return length == other.length && std::memcmp(text.data(), other.text.data(), length) == 0;
  }
};

struct DeviceKeyHash {
  std::size_t operator()(const DeviceKey& key) const noexcept {
    return std::hash<std::string_view>{}(key.view());
  }
};

// The writer a sample came from (its GUID as the DDS publication handle).
using WriterId = std::array<std::uint8_t, 16>;

}  // namespace imupos::runtime
