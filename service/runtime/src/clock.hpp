// The service's clocks, in int64 nanoseconds: the steady clock for arrival times, silences and
// periods, the wall clock (UTC) for status stamps. Only the runtime reads clocks; the core and
// the device bookkeeping are given times.
#pragma once

#include <chrono>
#include <cstdint>

namespace imupos::runtime {

inline std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace imupos::runtime
