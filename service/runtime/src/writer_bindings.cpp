#include "writer_bindings.hpp"

#include <cstring>
#include <mutex>

#include "imupos/dds/partitions.hpp"

namespace imupos::runtime {

WriterBinding BindingOfPartitions(const std::vector<std::string>& partitions) {
  WriterBinding binding;
  for (const std::string& partition : partitions) {
    const dds::PartitionDevice of = dds::DeviceOfPartition(partition);
    if (of.kind == dds::PartitionKind::kOther) continue;
    binding.names_device = true;
    if (of.kind == dds::PartitionKind::kDevice && binding.count < WriterBinding::kMaxIds) {
      binding.ids[binding.count++] = DeviceKey::From(of.device_id);
    }
  }
  return binding;
}

BindingVerdict Judge(const WriterBinding* binding, const DeviceKey& device) noexcept {
  if (binding == nullptr) return BindingVerdict::kUnknownWriter;
  if (!binding->names_device) return BindingVerdict::kAccepted;
  for (std::uint8_t i = 0; i < binding->count; ++i) {
    if (binding->ids[i] == device) return BindingVerdict::kAccepted;
  }
  return BindingVerdict::kNotItsPartition;
}

std::size_t WriterBindings::WriterIdHash::operator()(const WriterId& id) const noexcept {
  // The GUID's last bytes (its prefix's counter and the entity id) differ between writers.
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  std::memcpy(&a, id.data(), 8);
  std::memcpy(&b, id.data() + 8, 8);
  return std::hash<std::uint64_t>{}(a ^ (b * 0x9E3779B97F4A7C15ULL));
}

void WriterBindings::Discovered(const WriterId& writer,
                                const std::vector<std::string>& partitions) {
  const WriterBinding binding = BindingOfPartitions(partitions);
  std::unique_lock<std::shared_mutex> lock(mutex_);
  writers_[writer] = binding;
  generation_.fetch_add(1, std::memory_order_release);
}

void WriterBindings::Removed(const WriterId& writer) {
  std::unique_lock<std::shared_mutex> lock(mutex_);
  if (writers_.erase(writer) > 0) generation_.fetch_add(1, std::memory_order_release);
}

BindingVerdict WriterBindings::Judge(const WriterId& writer, const DeviceKey& device,
                                     Cache* cache) const {
  if (cache->generation != generation_.load(std::memory_order_acquire) || cache->writer != writer) {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    cache->writer = writer;
    cache->generation = generation_.load(std::memory_order_relaxed);
    const auto it = writers_.find(writer);
    cache->known = it != writers_.end();
    if (cache->known) cache->binding = it->second;
  }
  return runtime::Judge(cache->known ? &cache->binding : nullptr, device);
}

std::size_t WriterBindings::size() const {
  std::shared_lock<std::shared_mutex> lock(mutex_);
  return writers_.size();
}

}  // namespace imupos::runtime
