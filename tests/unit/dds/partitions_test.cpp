// The partitions that bind a device id to a device identity (dds/partitions.hpp).
#include "imupos/dds/partitions.hpp"

#include <gtest/gtest.h>

#include <string>

namespace imupos::dds {
namespace {

TEST(Partitions, ADevicesPartitionIsDeviceSlashItsId) {
  EXPECT_EQ(DevicePartition("headset-0"), "device/headset-0");
  const std::vector<std::string> inputs = InputPartitions();
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(inputs[0], "") << "writers in no partition";
  EXPECT_EQ(inputs[1], "device/*") << "every device's own";
}

TEST(Partitions, APartitionUnderDeviceNamesTheIdAfterThePrefix) {
  const PartitionDevice of = DeviceOfPartition("device/headset-0");
  EXPECT_EQ(of.kind, PartitionKind::kDevice);
  EXPECT_EQ(of.device_id, "headset-0");
  const PartitionDevice longest = DeviceOfPartition("device/abcdefghijklmno");
  EXPECT_EQ(longest.kind, PartitionKind::kDevice);
  EXPECT_EQ(longest.device_id, "abcdefghijklmno");
}

TEST(Partitions, APartitionElsewhereNamesNoDevice) {
  for (const char* p : {"", "devices/headset-0", "Device/headset-0", "device", "x/device/a"}) {
    EXPECT_EQ(DeviceOfPartition(p).kind, PartitionKind::kOther) << p;
  }
}

TEST(Partitions, APatternAnEmptyOrATooLongIdUnderDeviceIsNoValidId) {
  for (const char* p :
       {"device/", "device/*", "device/headset-?", "device/[ab]", "device/abcdefghijklmnop"}) {
    const PartitionDevice of = DeviceOfPartition(p);
    EXPECT_EQ(of.kind, PartitionKind::kBadDevice) << p;
    EXPECT_TRUE(of.device_id.empty()) << p;
  }
}

}  // namespace
}  // namespace imupos::dds
