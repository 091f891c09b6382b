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
  // Not from the device's owner, which is still sending: refused, counted, nothing else changed.
  bool foreign = false;
};

class DeviceTracker {
 public:
  // takeover_after_ns: another writer's readings are refused while the owner sent within this
  // long (service.writer_takeover_s); 0 lets any new writer take over at once.
  explicit DeviceTracker(std::int64_t takeover_after_ns = 0) noexcept
      : takeover_after_ns_(takeover_after_ns) {}

  // Every reading of the device, in arrival order, before it reaches the estimator.
  // received_ns: the service clock when it arrived; t_ns: the reading's device time.
  ArrivalVerdict OnReading(const WriterId& writer, std::uint64_t seq, std::int64_t t_ns,
                           std::int64_t received_ns) noexcept;
  // After the estimator accepted the reading of device time t_ns.
  void OnAccepted(std::int64_t t_ns) noexcept;
  // Marks the device stale once silent for longer than stale_after_ns (service clock); true on
  // the reading-less call that does so, false otherwise.
  bool MarkStaleIfSilent(std::int64_t now_ns, std::int64_t stale_after_ns) noexcept;
  // Readings of the device the service's queue dropped before the one just seen.
  void OnQueueDrops(std::uint32_t count) noexcept { counters_.queue_dropped += count; }
  // Readings the queue dropped with no later reading queued (the end of a burst), the newest of
  // them seq from writer. When that writer owns the device, its sequence moves on to seq: what is
  // missing up to it, seq included, is counted (the drops and whatever DDS lost before them,
  // which no later reading may reveal). Returns how many readings that is (0: nothing known).
  std::uint64_t OnQueueDropsThrough(const WriterId& writer, std::uint64_t seq,
                                    std::uint32_t count) noexcept;
  // The writer left DDS: when it owns the device, the next writer takes over at once.
  void WriterGone(const WriterId& writer) noexcept {
    if (have_writer_ && writer == writer_) owner_gone_ = true;
  }

  std::int64_t silent_ns(std::int64_t now_ns) const noexcept { return now_ns - last_received_ns_; }
  bool stale() const noexcept { return stale_; }
  std::int64_t last_t_ns() const noexcept { return last_t_ns_; }
  std::int64_t last_received_ns() const noexcept { return last_received_ns_; }
  const StreamCounters& counters() const noexcept { return counters_; }
  // Readings taken from the owner since the device was first seen (foreign ones not counted).
  std::uint64_t readings() const noexcept { return readings_; }

 private:
  void TakeOver(std::int64_t t_ns, ArrivalVerdict* verdict) noexcept;
  void Sequence(std::uint64_t seq, ArrivalVerdict* verdict) noexcept;
  // How far seq is ahead of the last one, modulo 2^64; 0 when it is not ahead.
  std::uint64_t Ahead(std::uint64_t seq) const noexcept;

  std::int64_t takeover_after_ns_ = 0;
  bool have_writer_ = false;
  WriterId writer_{};
  bool owner_gone_ = false;  // the owner's writer left DDS
  bool have_seq_ = false;
  std::uint64_t last_seq_ = 0;
  bool have_accepted_ = false;
  std::int64_t last_accepted_t_ns_ = 0;
  std::int64_t last_t_ns_ = 0;
  std::int64_t last_received_ns_ = 0;
  bool stale_ = false;
  std::uint64_t readings_ = 0;
  StreamCounters counters_;
};

}  // namespace imupos::runtime
