// Small helpers shared by the simulator tests.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::sim::test {

// Rotation angle between two attitudes (rad), insensitive to the quaternion sign.
inline double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::fabs(a.normalized().dot(b.normalized()));
  return 2.0 * std::acos(std::fmin(1.0, d));
}

inline std::uint64_t Bits(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return u;
}

// FNV-1a over the timestamps and the bit patterns of every value: equal digests mean
// bit-identical streams.
inline std::uint64_t Digest(const std::vector<core::ImuSample>& samples) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto mix = [&h](std::uint64_t word) {
    for (int i = 0; i < 8; ++i) {
      h ^= (word >> (8 * i)) & 0xffU;
      h *= 0x100000001b3ULL;
    }
  };
  for (const auto& s : samples) {
    mix(static_cast<std::uint64_t>(s.t_ns));
    for (int i = 0; i < 3; ++i) mix(Bits(s.accel_m_s2[i]));
    for (int i = 0; i < 3; ++i) mix(Bits(s.gyro_rad_s[i]));
  }
  return h;
}

}  // namespace imupos::sim::test
