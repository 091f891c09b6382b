// Which device ids each remote writer of the input topics may write (docs/security.md, "Binding
// a device id to a device identity"), from the partitions discovery gives (DomainParticipant-
// Listener::on_publisher_discovery, on a Fast DDS discovery thread), and the decision on each
// reading (in the input listeners, on Fast DDS's receive threads). Private to the runtime.
//
// A writer in partitions device/<id> writes only those ids; a writer in no partition under
// device/ is not bound (under DDS Security only an identity granted such a partition, the
// empty one for instance, can make it: access control judges that, in this process, against
// the permissions the writer's participant presented); a writer in device/ partitions that
// name no valid id (a pattern, an empty or too long id) writes none.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <shared_mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "imupos/runtime/device_key.hpp"

namespace imupos::runtime {

struct WriterBinding {
  // Partitions beyond this many device ids are ignored: the ids they name are refused.
  static constexpr std::size_t kMaxIds = 4;
  std::array<DeviceKey, kMaxIds> ids{};
  std::uint8_t count = 0;
  bool names_device = false;  // some partition under device/, valid or not
};

// The binding of a writer in these partitions.
WriterBinding BindingOfPartitions(const std::vector<std::string>& partitions);

enum class BindingVerdict {
  kAccepted,
  kNotItsPartition,  // the writer's device/ partitions do not name this device id
  kUnknownWriter,    // no discovery of the writer (gone already, or never told)
};
// binding nullptr: the writer is unknown.
BindingVerdict Judge(const WriterBinding* binding, const DeviceKey& device) noexcept;

// Readings refused by the binding, by reason: read by the worker for the status.
struct BindingCounts {
  std::atomic<std::uint64_t> not_its_partition{0};
  std::atomic<std::uint64_t> unknown_writer{0};
};

// The writers known from discovery. Changes (discovery thread) take the lock exclusively and
// bump a generation; a listener keeps the binding of its last writer in a Cache of its own and
// takes the lock (shared) only when the writer or the generation changed: per reading, the hot
// path is one atomic load and a compare.
class WriterBindings {
 public:
  struct Cache {
    WriterId writer{};
    std::uint64_t generation = 0;  // 0: nothing cached
    bool known = false;
    WriterBinding binding;
  };

  // A writer discovered, or its QoS (partitions) changed.
  void Discovered(const WriterId& writer, const std::vector<std::string>& partitions);
  void Removed(const WriterId& writer);
  // cache: the caller's own (not shared between threads).
  BindingVerdict Judge(const WriterId& writer, const DeviceKey& device, Cache* cache) const;
  std::size_t size() const;

 private:
  struct WriterIdHash {
    std::size_t operator()(const WriterId& id) const noexcept;
  };
  mutable std::shared_mutex mutex_;
  std::unordered_map<WriterId, WriterBinding, WriterIdHash> writers_;
  std::atomic<std::uint64_t> generation_{1};
};

}  // namespace imupos::runtime
