// The DDS partitions that bind a device id to a device identity (docs/security.md, "Binding a
// device id to a device identity"): a device writes its readings from a publisher in partition
// device/<its id>; under DDS Security its permissions grant it that partition only, and the
// service refuses a reading whose device_id is not the one its writer's partition names.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imupos/dds/convert.hpp"  // kMaxDeviceIdLength

namespace imupos::dds {

// "device/": the prefix of a device's partition.
constexpr std::string_view kDevicePartitionPrefix = "device/";

// The partition device `device_id` writes its readings in: "device/<device_id>".
std::string DevicePartition(std::string_view device_id);

// The partitions of the service's input subscriber: "" (writers in no partition: the unsecured
// clients of before, the bridge, a test or benchmark probe) and the pattern "device/*" (every
// device's own partition). Fast DDS matches a writer in no partition with the "" of a reader's
// list, and a writer in device/x with the pattern (tests/integration/partition_permissions_test).
std::vector<std::string> InputPartitions();

// What one partition of a writer says about the device ids it may write.
enum class PartitionKind {
  kOther,      // not under device/: names no device
  kDevice,     // device/<id>, id a valid device id (the id is returned)
  kBadDevice,  // under device/ but no valid id: empty, too long, or a pattern (* ? [ ])
};
struct PartitionDevice {
  PartitionKind kind = PartitionKind::kOther;
  std::string_view device_id;  // kDevice: a view into the partition given
};
PartitionDevice DeviceOfPartition(std::string_view partition);

}  // namespace imupos::dds
