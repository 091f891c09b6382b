#include "listeners.hpp"

#include <algorithm>
#include <cstring>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>

#include "clock.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/guarded_type.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/dds/ros2_convert.hpp"
#include "imupos/runtime/log.hpp"

namespace imupos::runtime {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

WriterId ToWriterId(const fdds::InstanceHandle_t& handle) {
  WriterId id{};
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;
  std::memcpy(id.data(), bytes, id.size());
  return id;
}

// From the writer's source timestamp to now (wall clocks: one host, or synchronised clocks).
std::int64_t TransitNs(const fdds::SampleInfo& info) {
  return WallNs() - info.source_timestamp.to_ns();
}

// A discovered writer's GUID as the handle its samples carry (SampleInfo::publication_handle).
WriterId ToWriterId(const eprosima::fastrtps::rtps::GUID_t& guid) {
  return ToWriterId(fdds::InstanceHandle_t(guid));
}

}  // namespace

bool InputGate::Admit(const WriterId& writer, const DeviceKey& device, std::size_t readings) {
  if (bindings_ == nullptr) return true;
  switch (bindings_->Judge(writer, device, &cache_)) {
    case BindingVerdict::kAccepted:
      return true;
    case BindingVerdict::kNotItsPartition:
      counts_->not_its_partition.fetch_add(readings, std::memory_order_relaxed);
      return false;
    case BindingVerdict::kUnknownWriter:
      counts_->unknown_writer.fetch_add(readings, std::memory_order_relaxed);
      return false;
  }
  return false;
}

void InputWriterDiscovery::on_publisher_discovery(
    fdds::DomainParticipant* /*participant*/,
    eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Info = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  const std::string topic = info.info.topicName().to_string();
  if (topic != dds::kImuTopic && topic != dds::kImuBatchTopic) return;
  const WriterId writer = ToWriterId(info.info.guid());
  switch (info.status) {
    case Info::DISCOVERED_WRITER:
    case Info::CHANGED_QOS_WRITER: {
      const std::vector<std::string> partitions = info.info.m_qos.m_partition.names();
      bindings_->Discovered(writer, partitions);
      // Rare (a device starting): an operator sees which partitions bind which writer.
      std::string text;
      for (const std::string& p : partitions) text += (text.empty() ? "" : ", ") + p;
      Log(LogLevel::kInfo, "%s: a writer %s in partitions [%s]", topic.c_str(),
          info.status == Info::DISCOVERED_WRITER ? "discovered" : "changed", text.c_str());
      break;
    }
    case Info::REMOVED_WRITER:
      bindings_->Removed(writer);
      break;
  }
}

void QueueWriterGone(SampleQueue* queue, const fdds::SubscriptionMatchedStatus& info) noexcept {
  if (info.current_count_change >= 0) return;
  QueuedSample marker;
  marker.writer = ToWriterId(info.last_publication_handle);
  marker.received_ns = SteadyNs();
  marker.writer_gone = true;
  queue->Push(marker);
}

void ImuListener::on_subscription_matched(fdds::DataReader* /*reader*/,
                                          const fdds::SubscriptionMatchedStatus& info) {
  QueueWriterGone(queue_, info);
}

void ImuBatchListener::on_subscription_matched(fdds::DataReader* /*reader*/,
                                               const fdds::SubscriptionMatchedStatus& info) {
  QueueWriterGone(queue_, info);
}

void CommandListener::on_data_available(fdds::DataReader* reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  bool any = false;
  while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
    if (!info_.valid_data) continue;
    QueuedCommand command;
    command.device = DeviceKey::From({msg_.device_id().c_str(), msg_.device_id().size()});
    command.request = dds::ToCore(msg_);
    if (commands_->Push(command)) any = true;
  }
  if (any) samples_->Wake();
}

void ImuListener::on_data_available(fdds::DataReader* reader) {
  // Fast DDS may call this from more than one receive thread (SHM and UDP): msg_ is guarded.
  std::lock_guard<std::mutex> lock(mutex_);
  while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
    if (!info_.valid_data) continue;  // instance state changes (writer gone) carry no reading
    if (dds::LastDeserializeFailed()) continue;  // malformed: counted by the type, not queued
    entry_.device = DeviceKey::From({msg_.device_id().c_str(), msg_.device_id().size()});
    entry_.writer = ToWriterId(info_.publication_handle);
    if (!gate_.Admit(entry_.writer, entry_.device, 1)) continue;
    entry_.seq = msg_.reading().seq();
    entry_.sample = dds::ToCore(msg_.reading());
    entry_.received_ns = SteadyNs();
    entry_.transit_ns = TransitNs(info_);
    queue_->Push(entry_);
  }
}

void ImuBatchListener::on_data_available(fdds::DataReader* reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
    if (!info_.valid_data || dds::LastDeserializeFailed()) continue;
    const DeviceKey device = DeviceKey::From({msg_.device_id().c_str(), msg_.device_id().size()});
    const WriterId writer = ToWriterId(info_.publication_handle);
    if (!gate_.Admit(writer, device, msg_.readings().size())) continue;
    const std::int64_t now_ns = SteadyNs();
    const std::int64_t transit_ns = TransitNs(info_);
    const auto& readings = msg_.readings();
    for (std::size_t begin = 0; begin < readings.size(); begin += entries_.size()) {
      const std::size_t n = std::min(entries_.size(), readings.size() - begin);
      for (std::size_t i = 0; i < n; ++i) {
        QueuedSample& entry = entries_[i];
        entry.device = device;
        entry.writer = writer;
        entry.seq = readings[begin + i].seq();
        entry.sample = dds::ToCore(readings[begin + i]);
        entry.received_ns = now_ns;
        entry.transit_ns = transit_ns;
      }
      queue_->PushMany(entries_.data(), n);
    }
  }
}

void Ros2ImuListener::on_subscription_matched(fdds::DataReader* reader,
                                              const fdds::SubscriptionMatchedStatus& info) {
  if (info.current_count_change > 0) {
    // Rare (a driver starting): an operator sees it, and a test waits for it.
    Log(LogLevel::kInfo, "ros2 input: a writer matched on %s (%d now)",
        reader->get_topicdescription()->get_name().c_str(), info.current_count);
  }
  QueueWriterGone(queue_, info);
}

void Ros2ImuListener::on_data_available(fdds::DataReader* reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string& topic = reader->get_topicdescription()->get_name();
  const DeviceKey* device = nullptr;
  for (const auto& [name, key] : topics_) {
    if (name == topic) device = &key;
  }
  while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
    if (!info_.valid_data || dds::LastDeserializeFailed() || device == nullptr) continue;
    switch (dds::ToCore(msg_, &entry_.sample)) {
      case dds::RosImuVerdict::kOk:
        break;
      case dds::RosImuVerdict::kBadStamp:
        counts_->bad_stamp.fetch_add(1, std::memory_order_relaxed);
        continue;
      case dds::RosImuVerdict::kNoGyro:
        counts_->no_gyro.fetch_add(1, std::memory_order_relaxed);
        continue;
      case dds::RosImuVerdict::kNoAccel:
        counts_->no_accel.fetch_add(1, std::memory_order_relaxed);
        continue;
    }
    entry_.device = *device;
    entry_.writer = ToWriterId(info_.publication_handle);
    entry_.seq = static_cast<std::uint64_t>(info_.sample_identity.sequence_number().to64long());
    entry_.received_ns = SteadyNs();
    entry_.transit_ns = TransitNs(info_);
    queue_->Push(entry_);
  }
}

void MatchLogger::on_publication_matched(fdds::DataWriter* /*writer*/,
                                         const fdds::PublicationMatchedStatus& info) {
  Log(LogLevel::kInfo, "%s: %s a subscriber (%d matched)", topic_,
      info.current_count_change > 0 ? "matched" : "lost", info.current_count);
}

}  // namespace imupos::runtime
