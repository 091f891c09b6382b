// The hand-over queue and the output policy: order kept, overflow dropped and counted; which
// outputs follow a sample.
#include <gtest/gtest.h>

#include <chrono>

#include "imupos/runtime/output_policy.hpp"
#include "imupos/runtime/sample_queue.hpp"

namespace imupos::runtime {
namespace {

QueuedSample Entry(std::uint64_t seq) {
  QueuedSample e;
  e.device = DeviceKey::From("d");
  e.seq = seq;
  return e;
}

TEST(SampleQueue, KeepsOrderAndCountsOverflow) {
  SampleQueue q(4);
  for (std::uint64_t i = 0; i < 6; ++i) q.Push(Entry(i));
  EXPECT_EQ(q.overflow_count(), 2u);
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
  ASSERT_EQ(q.PopUntil(&out, now), 1u);
  EXPECT_EQ(out[0].seq, 12u);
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

}  // namespace
}  // namespace imupos::runtime
