#include "imupos/runtime/device_tracker.hpp"

namespace imupos::runtime {

ArrivalVerdict DeviceTracker::OnReading(const WriterId& writer, std::uint64_t seq,
                                        std::int64_t t_ns, std::int64_t received_ns) noexcept {
  ArrivalVerdict verdict;
  if (have_writer_ && writer != writer_ && !owner_gone_ && takeover_after_ns_ > 0 &&
      received_ns - last_received_ns_ <= takeover_after_ns_) {
    // The owner is sending: a second writer on its id (a mistake or an attack) may neither feed
    // the device nor reset it, nor keep it from going stale.
    ++counters_.foreign_readings;
    verdict.foreign = true;
    return verdict;
  }
  last_received_ns_ = received_ns;
  last_t_ns_ = t_ns;
  ++readings_;
  if (stale_) {
    stale_ = false;
    verdict.back_from_stale = true;
  }
  if (have_writer_ && writer != writer_) TakeOver(t_ns, &verdict);
  writer_ = writer;
  have_writer_ = true;
  owner_gone_ = false;
  Sequence(seq, &verdict);
  return verdict;
}

// A new DataWriter took the device over: its publisher restarted (the owner left DDS or fell
// silent for the takeover time). Its sequence numbers start afresh.
void DeviceTracker::TakeOver(std::int64_t t_ns, ArrivalVerdict* verdict) noexcept {
  ++counters_.writer_changes;
  verdict->writer_changed = true;
  have_seq_ = false;
  if (have_accepted_ && t_ns <= last_accepted_t_ns_) {
    // Its clock restarted too: the old state would reject every reading as time going back.
    have_accepted_ = false;
    ++counters_.resets;
    verdict->reset = true;
  }
}

std::uint64_t DeviceTracker::Ahead(std::uint64_t seq) const noexcept {
  // Sequence numbers compared modulo 2^64 (serial-number arithmetic): a step forward by less
  // than 2^63 is ahead, so a counter that wraps from 2^64 - 1 to 0 goes on without a false gap
  // or every later reading counted out of order.
  const std::uint64_t ahead = seq - last_seq_;
  return ahead < (std::uint64_t{1} << 63) ? ahead : 0;
}

void DeviceTracker::Sequence(std::uint64_t seq, ArrivalVerdict* verdict) noexcept {
  const std::uint64_t ahead = Ahead(seq);
  const bool forward = !have_seq_ || ahead != 0;
  if (have_seq_) {
    if (forward && ahead > 1) {
      ++counters_.seq_gaps;
      verdict->missing = ahead - 1;
      counters_.seq_missing += verdict->missing;
    } else if (!forward) {
      ++counters_.seq_out_of_order;
      verdict->out_of_order = true;
    }
  }
  if (forward) {
    last_seq_ = seq;
    have_seq_ = true;
  }
}

std::uint64_t DeviceTracker::OnQueueDropsThrough(const WriterId& writer, std::uint64_t seq,
                                                 std::uint32_t count) noexcept {
  OnQueueDrops(count);
  if (!have_writer_ || !(writer == writer_) || !have_seq_) return 0;
  const std::uint64_t ahead = Ahead(seq);
  if (ahead == 0) return 0;
  ++counters_.seq_gaps;
  counters_.seq_missing += ahead;
  last_seq_ = seq;
  return ahead;
}

void DeviceTracker::OnAccepted(std::int64_t t_ns) noexcept {
  have_accepted_ = true;
  last_accepted_t_ns_ = t_ns;
}

bool DeviceTracker::MarkStaleIfSilent(std::int64_t now_ns, std::int64_t stale_after_ns) noexcept {
  if (stale_ || silent_ns(now_ns) <= stale_after_ns) return false;
  stale_ = true;
  return true;
}

}  // namespace imupos::runtime
