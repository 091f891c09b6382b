// One device's stream of readings as the service sees it arrive, before the estimator: which
// writer owns it, its sequence numbers (gaps, readings missing, out of order), a new writer taking
// over (a publisher restart) and whether its clock went back with it, and when it last sent.
// Pure: no DDS, no clock (every time is passed in), no allocation, no logging; the service logs
// what the verdicts say.
#pragma once

#include <cstdint>

#include "imupos/dds/status.hpp"
#include "imupos/runtime/device_key.hpp"

namespace imupos::runtime {

// Counts since the device was first seen: the status's own values (dds/status.hpp, plain C++).
using dds::StreamCounters;

// What one reading reveals about the stream.
struct ArrivalVerdict {
  bool back_from_stale = false;  // the device was stale: this reading ends its silence
  bool writer_changed = false;   // a new writer took over: its sequence restarts, no gap counted
  // The new writer's clock went back (t_ns not after the last accepted reading): the caller
  // starts the device's estimator over, which would otherwise reject every reading as time going
  // back.
  bool reset = false;
  std::uint64_t missing = 0;  // readings skipped right before this one (0: none)
  bool out_of_order = false;  // seq not above the last one of this writer (repeated or late)
};

class DeviceTracker {
 public:
  // Every reading of the device, in arrival order, before it reaches the estimator.
  // received_ns: the service clock when it arrived; t_ns: the reading's device time.
  ArrivalVerdict OnReading(const WriterId& writer, std::uint64_t seq, std::int64_t t_ns,
                           std::int64_t received_ns) noexcept;
  // After the estimator accepted the reading of device time t_ns.
  void OnAccepted(std::int64_t t_ns) noexcept;
  // Marks the device stale once silent for longer than stale_after_ns (service clock); true on
  // the reading-less call that does so, false otherwise.
  bool MarkStaleIfSilent(std::int64_t now_ns, std::int64_t stale_after_ns) noexcept;

  std::int64_t silent_ns(std::int64_t now_ns) const noexcept { return now_ns - last_received_ns_; }
  bool stale() const noexcept { return stale_; }
  std::int64_t last_t_ns() const noexcept { return last_t_ns_; }
  std::int64_t last_received_ns() const noexcept { return last_received_ns_; }
  const StreamCounters& counters() const noexcept { return counters_; }

 private:
  void TakeOver(std::int64_t t_ns, ArrivalVerdict* verdict) noexcept;
  void Sequence(std::uint64_t seq, ArrivalVerdict* verdict) noexcept;

  bool have_writer_ = false;
  WriterId writer_{};
  bool have_seq_ = false;
  std::uint64_t last_seq_ = 0;
  bool have_accepted_ = false;
  std::int64_t last_accepted_t_ns_ = 0;
  std::int64_t last_t_ns_ = 0;
  std::int64_t last_received_ns_ = 0;
  bool stale_ = false;
  StreamCounters counters_;
};

}  // namespace imupos::runtime
