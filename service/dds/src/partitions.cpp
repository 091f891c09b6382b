#include "imupos/dds/partitions.hpp"

namespace imupos::dds {

std::string DevicePartition(std::string_view device_id) {
  std::string partition(kDevicePartitionPrefix);
  partition.append(device_id);
  return partition;
}

std::vector<std::string> InputPartitions() { return {"", DevicePartition("*")}; }

PartitionDevice DeviceOfPartition(std::string_view partition) {
  if (partition.substr(0, kDevicePartitionPrefix.size()) != kDevicePartitionPrefix) return {};
  const std::string_view id = partition.substr(kDevicePartitionPrefix.size());
  // Fast DDS matches partitions as fnmatch patterns: a writer in "device/*" would match every
  // device's reader, so a pattern names no device.
  const bool pattern = id.find_first_of("*?[]") != std::string_view::npos;
  if (id.empty() || id.size() > kMaxDeviceIdLength || pattern) {
    return {PartitionKind::kBadDevice, {}};
  }
  return {PartitionKind::kDevice, id};
}

}  // namespace imupos::dds
