// The hand-over queue and the output policy: order kept, overflow dropped and counted; which
// outputs follow a sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "imupos/runtime/output_policy.hpp"
#include "imupos/runtime/sample_queue.hpp"

namespace imupos::runtime {
namespace {

// A reading of its own device (no fair share binds), or of the device given.
QueuedSample Entry(std::uint64_t seq, const char* device = nullptr) {
  QueuedSample e;
  e.device = DeviceKey::From(device != nullptr ? std::string(device) : "d" + std::to_string(seq));
  e.seq = seq;
  return e;
}

TEST(SampleQueue, KeepsOrderAndCountsOverflow) {
  SampleQueue q(4);
  for (std::uint64_t i = 0; i < 6; ++i) q.Push(Entry(i));
  EXPECT_EQ(q.overflow_count(), 2u);
  EXPECT_EQ(q.share_drops(), 0u) << "the ring was full";
  EXPECT_EQ(q.high_water(), 4u);
  std::vector<QueuedSample> out(3);
  const auto now = std::chrono::steady_clock::now();
  ASSERT_EQ(q.PopUntil(&out, now), 3u);
  EXPECT_EQ(out[0].seq, 0u);
  EXPECT_EQ(out[2].seq, 2u);
  QueuedSample batch[3] = {Entry(10), Entry(11), Entry(12)};
  EXPECT_EQ(q.PushMany(batch, 3), 0u);  // 1 left + 3 fit
  EXPECT_EQ(q.PushMany(batch, 1), 1u);
  EXPECT_EQ(q.overflow_count(), 3u);
  ASSERT_EQ(q.PopUntil(&out, now), 3u);
  EXPECT_EQ(out[0].seq, 3u);
  EXPECT_EQ(out[1].seq, 10u);
  // Then the last reading, and the drops of d4, d5 and d10 (devices that sent nothing since),
  // each on its own, as room in out allows.
  out.resize(8);
  ASSERT_EQ(q.PopUntil(&out, now), 4u);
  EXPECT_EQ(out[0].seq, 12u);
  std::vector<std::string> dropped;
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_TRUE(out[k].drops_only);
    EXPECT_EQ(out[k].dropped_before, 1u);
    dropped.emplace_back(out[k].device.view());
  }
  std::sort(dropped.begin(), dropped.end());
  EXPECT_EQ(dropped, (std::vector<std::string>{"d10", "d4", "d5"}));
  EXPECT_EQ(q.PopUntil(&out, now), 0u);
}

TEST(SampleQueue, WakeEndsTheWait) {
  SampleQueue q(4);
  q.Wake();
  std::vector<QueuedSample> out(1);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(q.PopUntil(&out, start + std::chrono::seconds(5)), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

// service.worker_spin_us: a reading pushed while the worker polls the empty ring is taken at
// once, and Wake() ends the poll too (a command waits for no spin).
TEST(SampleQueue, AReadingPushedWhileTheWorkerSpinsIsTakenBeforeTheSpinEnds) {
  SampleQueue q(16);
  std::vector<QueuedSample> out(8);
  const auto spin = std::chrono::seconds(30);
  const auto begin = std::chrono::steady_clock::now();
  std::thread pusher([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.Push(Entry(7));
  });
  const std::size_t n = q.PopUntil(&out, begin + std::chrono::seconds(60), spin);
  pusher.join();
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(out[0].seq, 7u);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, spin) << "the spin ran out first";
}

TEST(SampleQueue, WakeEndsASpinWithNothingTaken) {
  SampleQueue q(16);
  std::vector<QueuedSample> out(8);
  const auto spin = std::chrono::seconds(30);
  const auto begin = std::chrono::steady_clock::now();
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.Wake();
  });
  const std::size_t n = q.PopUntil(&out, begin + std::chrono::seconds(60), spin);
  waker.join();
  EXPECT_EQ(n, 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, spin) << "Wake() did not end the spin";
}

TEST(SampleQueue, ASpinNeverOutlastsTheDeadline) {
  SampleQueue q(16);
  std::vector<QueuedSample> out(8);
  const auto begin = std::chrono::steady_clock::now();
  const auto deadline = begin + std::chrono::milliseconds(50);
  EXPECT_EQ(q.PopUntil(&out, deadline, std::chrono::seconds(30)), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(30));
  EXPECT_GE(std::chrono::steady_clock::now(), deadline);
}

// service.step_on_receive: a stepper that takes what it is offered while the queue is quiet, as
// the worker does, and records it.
class QuietStepper : public ReceiveStepper {
 public:
  explicit QuietStepper(SampleQueue* queue) : queue_(queue) {}
  bool TryStep(const QueuedSample* entries, std::size_t count) override {
    if (!queue_->Quiet()) return false;
    for (std::size_t i = 0; i < count; ++i) stepped.push_back(entries[i].seq);
    return true;
  }
  std::vector<std::uint64_t> stepped;

 private:
  SampleQueue* queue_;
};

// A reading is stepped on the receive thread only when none is queued, in the worker's hands or
// owed as a drop: it can never overtake one before it.
TEST(SampleQueue, AReadingIsSteppedOnReceiveOnlyWhenNoneWaitsBeforeIt) {
  SampleQueue q(8, 1);
  QuietStepper stepper(&q);
  q.SetReceiveStepper(&stepper);
  const auto now = std::chrono::steady_clock::now();
  std::vector<QueuedSample> out(8);
  EXPECT_TRUE(q.Quiet());
  EXPECT_TRUE(q.Push(Entry(1, "a")));
  QueuedSample batch[2] = {Entry(2, "a"), Entry(3, "a")};
  EXPECT_EQ(q.PushMany(batch, 2), 0u);
  EXPECT_EQ(stepper.stepped, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(q.PopUntil(&out, now), 0u) << "nothing was queued";
  EXPECT_EQ(q.high_water(), 0u);

  // The worker holds readings it took (popped, not yet finished): the next ones queue behind.
  q.SetReceiveStepper(nullptr);
  EXPECT_TRUE(q.Push(Entry(4, "a")));
  q.SetReceiveStepper(&stepper);
  EXPECT_FALSE(q.Quiet()) << "one in the ring";
  ASSERT_EQ(q.PopUntil(&out, now), 1u);
  EXPECT_FALSE(q.Quiet()) << "one in the worker's hands";
  EXPECT_TRUE(q.Push(Entry(5, "a")));
  EXPECT_EQ(stepper.stepped.size(), 3u);
  q.Finished(1);
  EXPECT_FALSE(q.Quiet()) << "5 is queued";
  ASSERT_EQ(q.PopUntil(&out, now), 1u);
  EXPECT_EQ(out[0].seq, 5u);
  q.Finished(1);
  EXPECT_TRUE(q.Quiet());
  EXPECT_TRUE(q.Push(Entry(6, "a")));
  EXPECT_EQ(stepper.stepped.back(), 6u);

  // A drop not yet handed over (the device over its share): quiet only once the worker has it.
  q.SetReceiveStepper(nullptr);
  for (std::uint64_t i = 10; i < 15; ++i) q.Push(Entry(i, "a"));  // half the ring fits: 14 drops
  q.SetReceiveStepper(&stepper);
  out.resize(4);  // no room for the drop: it stays owed
  ASSERT_EQ(q.PopUntil(&out, now), 4u);
  q.Finished(4);
  EXPECT_FALSE(q.Quiet()) << "the drop of 14 is owed to device a";
  EXPECT_TRUE(q.Push(Entry(19, "a")));
  EXPECT_EQ(stepper.stepped.back(), 6u) << "19 queued behind the drop";
  ASSERT_EQ(q.PopUntil(&out, now), 1u);
  EXPECT_EQ(out[0].seq, 19u);
  EXPECT_EQ(out[0].dropped_before, 1u);
  q.Finished(1);
  EXPECT_TRUE(q.Quiet());
}

TEST(DeviceKey, BoundedAndComparable) {
  EXPECT_EQ(DeviceKey::From("abc"), DeviceKey::From("abc"));
  EXPECT_FALSE(DeviceKey::From("abc") == DeviceKey::From("abd"));
  EXPECT_EQ(DeviceKey::From("0123456789abcdefXYZ").view(), "0123456789abcde");
}

TEST(OutputPolicy, EverySampleOrDecimated) {
  core::StepResult ok;
  OutputPolicy every(MakeOutputPolicyConfig(0.0, 1.0));
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(every.Decide(ok, i * 5'000'000).pose);

  OutputPolicy decimated(MakeOutputPolicyConfig(50.0, 1.0));  // 20 ms at 5 ms samples
  int poses = 0;
  for (int i = 0; i < 40; ++i) poses += decimated.Decide(ok, i * 5'000'000).pose ? 1 : 0;
  EXPECT_EQ(poses, 10);

  core::StepResult rejected;
  rejected.verdict = core::SampleVerdict::kNonFinite;
  OutputPolicy fresh;
  const OutputDecision first = fresh.Decide(rejected, 0);
  EXPECT_FALSE(first.pose);
  EXPECT_TRUE(first.stillness) << "a new device shows its stillness state at once";
  core::StepResult change;
  change.state_changed = true;
  change.bias_updated = true;
  const OutputDecision d = fresh.Decide(change, 1);
  EXPECT_TRUE(d.pose && d.bias && d.stillness);
}

TEST(OutputPolicy, ARefusedFirstTimeAtTheInt64LimitDoesNotOverflowTheNextDecision) {
  // The fuzzer's finding: a first reading at the lowest int64 (refused by the gate) set the
  // stillness reference, and the next accepted reading's t - reference overflowed.
  core::StepResult refused;
  refused.verdict = core::SampleVerdict::kOutOfRange;
  core::StepResult ok;
  OutputPolicy policy(MakeOutputPolicyConfig(100.0, 1.0));
  EXPECT_TRUE(policy.Decide(refused, std::numeric_limits<std::int64_t>::min()).stillness);
  const OutputDecision d = policy.Decide(ok, 5'040'000'000);
  EXPECT_TRUE(d.pose);
  EXPECT_TRUE(d.stillness) << "the reference is an eternity ago";
  EXPECT_EQ(core::ElapsedNs(std::numeric_limits<std::int64_t>::max(), -1),
            std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(core::ElapsedNs(std::numeric_limits<std::int64_t>::min(), 1),
            std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(core::ElapsedNs(5, 7), -2);
}

TEST(SampleQueue, OneDevicesBurstIsDroppedOnThatDeviceWhileTheOthersGetIn) {
  // One device bursting once overflowed the shared queue: the other devices lost readings and
  // one reported x = 29.8 m with valid true.
  SampleQueue q(100, 8);
  // Alone, the burster may hold half the ring: the other half stays for a device with none queued.
  for (std::uint64_t i = 0; i < 80; ++i) q.Push(Entry(i, "burst"));
  EXPECT_EQ(q.overflow_count(), 30u);
  EXPECT_EQ(q.share_drops(), 30u) << "dropped for its share, the ring had room";
  // A calm device's readings get in while the burster is held to its share (now 100/3).
  for (std::uint64_t i = 0; i < 10; ++i) EXPECT_TRUE(q.Push(Entry(1000 + i, "calm")));
  EXPECT_FALSE(q.Push(Entry(80, "burst")));
  // The worker drains: the burster's next queued reading carries the 31 dropped before it.
  std::vector<QueuedSample> out(200);
  const auto now = std::chrono::steady_clock::now();
  out.resize(60);
  ASSERT_EQ(q.PopUntil(&out, now), 60u);  // no room left in out for the drops: they wait
  for (std::size_t i = 0; i < 60; ++i) EXPECT_EQ(out[i].dropped_before, 0u);
  EXPECT_TRUE(q.Push(Entry(81, "burst")));
  out.resize(200);
  ASSERT_EQ(q.PopUntil(&out, now), 1u);
  EXPECT_EQ(out[0].seq, 81u);
  EXPECT_EQ(out[0].dropped_before, 31u) << "handed over with its next reading";
  EXPECT_EQ(q.overflow_count(), 31u);
  // Drops at the end of a burst, with no later reading, go out on their own.
  for (std::uint64_t i = 0; i < 60; ++i) q.Push(Entry(100 + i, "burst"));
  ASSERT_EQ(q.PopUntil(&out, now), 51u);
  EXPECT_FALSE(out[49].drops_only);
  EXPECT_TRUE(out[50].drops_only);
  EXPECT_EQ(out[50].device.view(), "burst");
  EXPECT_EQ(out[50].dropped_before, 10u);
  EXPECT_EQ(out[50].seq, 159u) << "the newest reading dropped, so that its sequence moves on";
}

TEST(SampleQueue, AWriterGoneMarkerPassesWithoutAShare) {
  SampleQueue q(4, 1);
  QueuedSample marker;
  marker.writer_gone = true;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.Push(marker));
  EXPECT_FALSE(q.Push(marker)) << "only a full ring drops it";
  std::vector<QueuedSample> out(8);
  EXPECT_EQ(q.PopUntil(&out, std::chrono::steady_clock::now()), 4u);
  EXPECT_TRUE(out[3].writer_gone);
}

}  // namespace
}  // namespace imupos::runtime
