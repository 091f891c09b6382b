// One device's stream as the service sees it arrive: the owning writer, sequence gaps and missing
// readings, repeats, a new writer taking over (with its clock going on, or gone back: a reset),
// and silence. Times are given, as the service gives them (device clock and service clock).
#include <gtest/gtest.h>

#include <cstdint>

#include "imupos/runtime/device_tracker.hpp"

namespace imupos::runtime {
namespace {

constexpr std::int64_t kMs = 1'000'000;

WriterId Writer(std::uint8_t n) {
  WriterId id{};
  id[0] = n;
  id[15] = static_cast<std::uint8_t>(0xff - n);
  return id;
}

// Feeds readings seq first..last of one writer, 5 ms apart on both clocks, each accepted.
void Feed(DeviceTracker* tracker, const WriterId& writer, std::uint64_t first, std::uint64_t last,
          std::int64_t t0_ns) {
  for (std::uint64_t seq = first; seq <= last; ++seq) {
    const std::int64_t t = t0_ns + static_cast<std::int64_t>(seq - first) * 5 * kMs;
    tracker->OnReading(writer, seq, t, t);
    tracker->OnAccepted(t);
  }
}

TEST(DeviceTracker, ConsecutiveReadingsOfOneWriterCountNothing) {
  DeviceTracker tracker;
  const ArrivalVerdict first = tracker.OnReading(Writer(1), 1000, 7 * kMs, 3 * kMs);
  EXPECT_FALSE(first.writer_changed) << "the first writer takes the device, it does not change";
  EXPECT_EQ(first.missing, 0u) << "a stream may start at any seq";
  Feed(&tracker, Writer(1), 1001, 1100, 8 * kMs);
  const StreamCounters& c = tracker.counters();
  EXPECT_EQ(c.seq_gaps + c.seq_missing + c.seq_out_of_order + c.writer_changes + c.resets, 0u);
  EXPECT_EQ(tracker.last_t_ns(), 8 * kMs + 99 * 5 * kMs);
}

TEST(DeviceTracker, ASequenceCounterThatWrapsGoesOnWithoutAFalseGap) {
  // The counter wrapping at 2^64 once counted 4651 readings missing that were never lost.
  DeviceTracker tracker;
  const std::uint64_t top = ~std::uint64_t{0};
  tracker.OnReading(Writer(1), top - 2, 0, 0);
  tracker.OnReading(Writer(1), top - 1, 5 * kMs, 5 * kMs);
  tracker.OnReading(Writer(1), top, 10 * kMs, 10 * kMs);
  const ArrivalVerdict wrapped = tracker.OnReading(Writer(1), 0, 15 * kMs, 15 * kMs);
  EXPECT_EQ(wrapped.missing, 0u);
  EXPECT_FALSE(wrapped.out_of_order);
  const ArrivalVerdict after = tracker.OnReading(Writer(1), 3, 20 * kMs, 20 * kMs);
  EXPECT_EQ(after.missing, 2u);  // 1 and 2 lost after the wrap
  EXPECT_FALSE(tracker.OnReading(Writer(1), top, 25 * kMs, 25 * kMs).missing > 0);
  const StreamCounters& c = tracker.counters();
  EXPECT_EQ(c.seq_missing, 2u);
  EXPECT_EQ(c.seq_out_of_order, 1u);  // top again: behind 3
}

TEST(DeviceTracker, GapsCountEventsAndTheReadingsTheySkipped) {
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 0, 9, 0);
  const ArrivalVerdict jump = tracker.OnReading(Writer(1), 13, 100 * kMs, 100 * kMs);
  EXPECT_EQ(jump.missing, 3u);
  EXPECT_FALSE(jump.out_of_order);
  EXPECT_EQ(tracker.OnReading(Writer(1), 14, 105 * kMs, 105 * kMs).missing, 0u);
  EXPECT_EQ(tracker.OnReading(Writer(1), 20, 110 * kMs, 110 * kMs).missing, 5u);
  EXPECT_EQ(tracker.counters().seq_gaps, 2u);
  EXPECT_EQ(tracker.counters().seq_missing, 8u);
}

TEST(DeviceTracker, DropsAtTheEndOfABurstCountWhatDdsLostBeforeThemAsMissing) {
  // 0-9 processed; DDS lost 10-19 (the writer's history overwrote them); the queue dropped
  // 20-29 and no later reading came: handed over with the newest dropped, 29, all 20 count.
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 0, 9, 0);
  EXPECT_EQ(tracker.OnQueueDropsThrough(Writer(1), 29, 10), 20u);
  EXPECT_EQ(tracker.counters().queue_dropped, 10u);
  EXPECT_EQ(tracker.counters().seq_missing, 20u);
  EXPECT_EQ(tracker.counters().seq_gaps, 1u);
  // The sequence moved on: the next reading is no gap.
  EXPECT_EQ(tracker.OnReading(Writer(1), 30, 200 * kMs, 200 * kMs).missing, 0u);
  // Another writer's drops, or drops behind the sequence, move nothing but the drop count.
  EXPECT_EQ(tracker.OnQueueDropsThrough(Writer(2), 90, 5), 0u);
  EXPECT_EQ(tracker.OnQueueDropsThrough(Writer(1), 25, 1), 0u);
  EXPECT_EQ(tracker.counters().seq_missing, 20u);
  EXPECT_EQ(tracker.counters().queue_dropped, 16u);
}

TEST(DeviceTracker, RepeatsAndLateReadingsAreOutOfOrderAndMoveNothing) {
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 0, 10, 0);
  EXPECT_TRUE(tracker.OnReading(Writer(1), 10, 60 * kMs, 60 * kMs).out_of_order);  // repeated
  EXPECT_TRUE(tracker.OnReading(Writer(1), 4, 61 * kMs, 61 * kMs).out_of_order);   // late
  // The last seq stays 10: the next one in order is no gap, a late one fills no hole.
  const ArrivalVerdict next = tracker.OnReading(Writer(1), 11, 62 * kMs, 62 * kMs);
  EXPECT_FALSE(next.out_of_order);
  EXPECT_EQ(next.missing, 0u);
  EXPECT_EQ(tracker.counters().seq_out_of_order, 2u);
  EXPECT_EQ(tracker.counters().seq_gaps, 0u);
}

TEST(DeviceTracker, NewWriterWithItsClockGoingOnRestartsTheSequenceOnly) {
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 500, 600, 1000 * kMs);
  const std::int64_t last_t = tracker.last_t_ns();
  // The publisher restarted: new writer, sequence from 0, its clock later than before.
  const ArrivalVerdict v = tracker.OnReading(Writer(2), 0, last_t + 8500 * kMs, last_t);
  EXPECT_TRUE(v.writer_changed);
  EXPECT_FALSE(v.reset);
  EXPECT_EQ(v.missing, 0u) << "a restarted sequence is not a gap";
  EXPECT_FALSE(v.out_of_order) << "nor out of order";
  EXPECT_EQ(tracker.OnReading(Writer(2), 1, last_t + 8505 * kMs, last_t).missing, 0u);
  EXPECT_EQ(tracker.counters().writer_changes, 1u);
  EXPECT_EQ(tracker.counters().resets, 0u);
}

TEST(DeviceTracker, ASecondWriterIsRefusedWhileTheOwnerSends) {
  // A foreign writer sending 12 messages once caused 9 estimator resets, and two writers on one
  // id 11868 resets and 91 % of poses invalid.
  DeviceTracker tracker(500 * kMs);
  Feed(&tracker, Writer(1), 0, 100, 1000 * kMs);  // the owner, every 5 ms up to 1500 ms
  const std::int64_t last_received = tracker.last_received_ns();
  for (int k = 0; k < 12; ++k) {
    const ArrivalVerdict v = tracker.OnReading(Writer(2), 0, 0, last_received + k * kMs);
    EXPECT_TRUE(v.foreign);
    EXPECT_FALSE(v.writer_changed);
    EXPECT_FALSE(v.reset);
  }
  EXPECT_EQ(tracker.counters().foreign_readings, 12u);
  EXPECT_EQ(tracker.counters().writer_changes, 0u);
  EXPECT_EQ(tracker.counters().resets, 0u);
  EXPECT_EQ(tracker.last_received_ns(), last_received) << "a foreign writer keeps nothing alive";
  // The owner goes on as if nothing happened.
  const ArrivalVerdict own = tracker.OnReading(Writer(1), 101, 1505 * kMs, last_received + 5 * kMs);
  EXPECT_FALSE(own.foreign);
  EXPECT_EQ(own.missing, 0u);
}

TEST(DeviceTracker, AnotherWriterTakesOverWhenTheOwnerIsSilentOrLeftDds) {
  DeviceTracker tracker(500 * kMs);
  Feed(&tracker, Writer(1), 0, 10, 1000 * kMs);
  const std::int64_t last = tracker.last_received_ns();
  EXPECT_TRUE(tracker.OnReading(Writer(2), 0, 5000 * kMs, last + 500 * kMs).foreign)
      << "silent exactly the takeover time: still the owner";
  const ArrivalVerdict v = tracker.OnReading(Writer(2), 1, 5005 * kMs, last + 501 * kMs);
  EXPECT_FALSE(v.foreign);
  EXPECT_TRUE(v.writer_changed);
  // Writer 2 owns it now; writer 3 is foreign until writer 2 leaves DDS, then takes over at once.
  EXPECT_TRUE(tracker.OnReading(Writer(3), 0, 6000 * kMs, last + 502 * kMs).foreign);
  tracker.WriterGone(Writer(1));  // not the owner: changes nothing
  EXPECT_TRUE(tracker.OnReading(Writer(3), 0, 6000 * kMs, last + 503 * kMs).foreign);
  tracker.WriterGone(Writer(2));
  const ArrivalVerdict w = tracker.OnReading(Writer(3), 1, 6005 * kMs, last + 504 * kMs);
  EXPECT_FALSE(w.foreign);
  EXPECT_TRUE(w.writer_changed);
  EXPECT_EQ(tracker.counters().writer_changes, 2u);
  EXPECT_EQ(tracker.counters().foreign_readings, 3u);
}

TEST(DeviceTracker, NewWriterWhoseClockWentBackResets) {
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 0, 100, 1000 * kMs);
  // Not after the last accepted reading (equal counts as going back: dt would be 0).
  const ArrivalVerdict v = tracker.OnReading(Writer(2), 0, tracker.last_t_ns(), 2000 * kMs);
  EXPECT_TRUE(v.writer_changed);
  EXPECT_TRUE(v.reset);
  EXPECT_EQ(tracker.counters().resets, 1u);
  // After a reset nothing is accepted yet: a third writer cannot reset again before the new
  // stream has a reading accepted.
  EXPECT_FALSE(tracker.OnReading(Writer(3), 0, 0, 2001 * kMs).reset);
  tracker.OnAccepted(0);
  EXPECT_TRUE(tracker.OnReading(Writer(4), 0, 0, 2002 * kMs).reset);
  EXPECT_EQ(tracker.counters().writer_changes, 3u);
  EXPECT_EQ(tracker.counters().resets, 2u);
}

TEST(DeviceTracker, TimeGoingBackWithinOneWriterIsTheEstimatorsToJudge) {
  DeviceTracker tracker;
  Feed(&tracker, Writer(1), 0, 10, 1000 * kMs);
  const ArrivalVerdict v = tracker.OnReading(Writer(1), 11, 0, 1100 * kMs);
  EXPECT_FALSE(v.reset);
  EXPECT_FALSE(v.writer_changed);
}

TEST(DeviceTracker, StaleOnceWhenSilentThenBackWithTheNextReading) {
  DeviceTracker tracker;
  tracker.OnReading(Writer(1), 0, 0, 100 * kMs);
  EXPECT_EQ(tracker.silent_ns(350 * kMs), 250 * kMs);
  EXPECT_FALSE(tracker.MarkStaleIfSilent(300 * kMs, 200 * kMs)) << "silent exactly the limit";
  EXPECT_TRUE(tracker.MarkStaleIfSilent(301 * kMs, 200 * kMs));
  EXPECT_TRUE(tracker.stale());
  EXPECT_FALSE(tracker.MarkStaleIfSilent(900 * kMs, 200 * kMs)) << "reported once per silence";
  const ArrivalVerdict v = tracker.OnReading(Writer(1), 1, 5 * kMs, 950 * kMs);
  EXPECT_TRUE(v.back_from_stale);
  EXPECT_FALSE(tracker.stale());
  EXPECT_EQ(tracker.last_received_ns(), 950 * kMs);
  EXPECT_FALSE(tracker.OnReading(Writer(1), 2, 10 * kMs, 955 * kMs).back_from_stale);
}

}  // namespace
}  // namespace imupos::runtime
