// The refusal decision of bound device ids (writer_bindings.hpp): a writer in device/<id>
// partitions writes those ids only, a writer in none of them is not bound, an unknown writer is
// refused; and the map discovery keeps, with the listeners' caches.
#include "writer_bindings.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace imupos::runtime {
namespace {

DeviceKey Key(const char* id) { return DeviceKey::From(id); }

WriterId Writer(std::uint8_t n) {
  WriterId id{};
  id[15] = n;
  return id;
}

TEST(WriterBindings, AWriterInADevicesPartitionWritesThatIdOnly) {
  const WriterBinding b = BindingOfPartitions({"device/headset-0"});
  EXPECT_EQ(Judge(&b, Key("headset-0")), BindingVerdict::kAccepted);
  EXPECT_EQ(Judge(&b, Key("headset-1")), BindingVerdict::kNotItsPartition);
  EXPECT_EQ(Judge(&b, Key("")), BindingVerdict::kNotItsPartition);
  EXPECT_EQ(Judge(&b, Key("headset-00")), BindingVerdict::kNotItsPartition);
}

TEST(WriterBindings, AWriterInSeveralDevicesPartitionsWritesEachOfThem) {
  const WriterBinding b = BindingOfPartitions({"device/a", "elsewhere", "device/b"});
  EXPECT_EQ(Judge(&b, Key("a")), BindingVerdict::kAccepted);
  EXPECT_EQ(Judge(&b, Key("b")), BindingVerdict::kAccepted);
  EXPECT_EQ(Judge(&b, Key("elsewhere")), BindingVerdict::kNotItsPartition);
}

TEST(WriterBindings, AWriterInNoDevicePartitionIsNotBound) {
  for (const std::vector<std::string>& partitions :
       {std::vector<std::string>{}, std::vector<std::string>{""},
        std::vector<std::string>{"elsewhere"}}) {
    const WriterBinding b = BindingOfPartitions(partitions);
    EXPECT_EQ(Judge(&b, Key("anything")), BindingVerdict::kAccepted);
  }
}

TEST(WriterBindings, AWriterUnderDeviceWithoutAValidIdWritesNone) {
  for (const char* p : {"device/*", "device/", "device/abcdefghijklmnop"}) {
    const WriterBinding b = BindingOfPartitions({p});
    EXPECT_EQ(Judge(&b, Key("headset-0")), BindingVerdict::kNotItsPartition) << p;
    EXPECT_EQ(Judge(&b, Key("*")), BindingVerdict::kNotItsPartition) << p;
  }
  // A too long id is not cut to the 15 characters a DeviceKey keeps.
  const WriterBinding b = BindingOfPartitions({"device/abcdefghijklmnop"});
  EXPECT_EQ(Judge(&b, Key("abcdefghijklmno")), BindingVerdict::kNotItsPartition);
}

TEST(WriterBindings, AnUnknownWriterIsRefused) {
  EXPECT_EQ(Judge(nullptr, Key("headset-0")), BindingVerdict::kUnknownWriter);
  WriterBindings bindings;
  WriterBindings::Cache cache;
  EXPECT_EQ(bindings.Judge(Writer(1), Key("headset-0"), &cache), BindingVerdict::kUnknownWriter);
}

TEST(WriterBindings, DiscoveryChangesAndRemovalsReachACachedVerdict) {
  WriterBindings bindings;
  WriterBindings::Cache cache;
  bindings.Discovered(Writer(1), {"device/headset-0"});
  bindings.Discovered(Writer(2), {"device/headset-1"});
  EXPECT_EQ(bindings.size(), 2u);
  EXPECT_EQ(bindings.Judge(Writer(1), Key("headset-0"), &cache), BindingVerdict::kAccepted);
  EXPECT_EQ(bindings.Judge(Writer(1), Key("headset-1"), &cache), BindingVerdict::kNotItsPartition);
  // Another writer through the same cache.
  EXPECT_EQ(bindings.Judge(Writer(2), Key("headset-1"), &cache), BindingVerdict::kAccepted);
  // Its partitions changed (CHANGED_QOS_WRITER).
  bindings.Discovered(Writer(2), {"device/headset-2"});
  EXPECT_EQ(bindings.Judge(Writer(2), Key("headset-1"), &cache), BindingVerdict::kNotItsPartition);
  EXPECT_EQ(bindings.Judge(Writer(2), Key("headset-2"), &cache), BindingVerdict::kAccepted);
  bindings.Removed(Writer(2));
  EXPECT_EQ(bindings.Judge(Writer(2), Key("headset-2"), &cache), BindingVerdict::kUnknownWriter);
  EXPECT_EQ(bindings.size(), 1u);
}

// Discovery on one thread, a listener judging on another: every verdict is one of the writer's
// bindings at some time, never a mix (headset-0 in device/headset-0 is always accepted while
// its writer is known; headset-1 never is).
TEST(WriterBindings, ConcurrentDiscoveryNeverGivesAnotherWritersVerdict) {
  WriterBindings bindings;
  bindings.Discovered(Writer(1), {"device/headset-0"});
  std::atomic<bool> stop{false};
  std::thread discovery([&] {
    for (int i = 0; !stop.load(); ++i) {
      bindings.Discovered(Writer(2), {i % 2 == 0 ? "device/headset-1" : "elsewhere"});
      bindings.Removed(Writer(2));
    }
  });
  WriterBindings::Cache cache;
  for (int i = 0; i < 200000; ++i) {
    ASSERT_EQ(bindings.Judge(Writer(1), Key("headset-0"), &cache), BindingVerdict::kAccepted);
    ASSERT_EQ(bindings.Judge(Writer(1), Key("headset-1"), &cache),
              BindingVerdict::kNotItsPartition);
  }
  stop.store(true);
  discovery.join();
}

}  // namespace
}  // namespace imupos::runtime
