// The service's DDS listeners, run on Fast DDS's receive threads: the two input listeners only
// take readings, convert them (dds/convert.hpp) and hand them to the SampleQueue; the match
// logger logs the pose writer's subscribers. Private to the runtime.
#pragma once

#include <array>
#include <atomic>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <string>
#include <vector>

#include "command_queue.hpp"
#include "imupos/idl/imupos.h"
#include "imupos/ros2/ros2_msgs.h"
#include "imupos/runtime/sample_queue.hpp"
#include "writer_bindings.hpp"

namespace imupos::runtime {

// A writer of an input topic left DDS: a marker through the queue (after its last readings), so
// that another writer may take over its devices at once.
void QueueWriterGone(SampleQueue* queue,
                     const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) noexcept;

// security.bind_device_ids under DDS Security: whether a reading may go on, by its writer's
// binding (writer_bindings.hpp); a refused one is counted by reason. Used under its listener's
// lock. Without bindings (not enforced) every reading goes on.
class InputGate {
 public:
  InputGate() = default;
  InputGate(const WriterBindings* bindings, BindingCounts* counts)
      : bindings_(bindings), counts_(counts) {}
  // readings: how many the message carries (all of one device).
  bool Admit(const WriterId& writer, const DeviceKey& device, std::size_t readings);

 private:
  const WriterBindings* bindings_ = nullptr;
  BindingCounts* counts_ = nullptr;
  WriterBindings::Cache cache_;
};

// Tells WriterBindings of every remote writer of imupos/imu and imupos/imu_batch and its
// partitions as discovery finds, changes or loses it (on a Fast DDS discovery thread, before the
// writer is matched with the service's readers: its first reading finds it known).
class InputWriterDiscovery : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit InputWriterDiscovery(WriterBindings* bindings) : bindings_(bindings) {}
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  WriterBindings* bindings_;
};

// Takes single readings off imupos/imu on Fast DDS's threads and queues them. Nothing else.
class ImuListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ImuListener(SampleQueue* queue, InputGate gate = {}) : queue_(queue), gate_(gate) {}
  // What it takes into (the guarded type counts failures into it).
  const void* message() const noexcept { return &msg_; }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;

 private:
  SampleQueue* queue_;
  std::mutex mutex_;
  InputGate gate_;
  msg::Imu msg_;
  eprosima::fastdds::dds::SampleInfo info_;
  QueuedSample entry_;
};

// Takes batches off imupos/imu_batch and queues their readings, oldest first.
class ImuBatchListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ImuBatchListener(SampleQueue* queue, InputGate gate = {}) : queue_(queue), gate_(gate) {
    msg_.readings().reserve(64);
  }
  const void* message() const noexcept { return &msg_; }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;

 private:
  SampleQueue* queue_;
  std::mutex mutex_;
  InputGate gate_;
  msg::ImuBatch msg_;
  eprosima::fastdds::dds::SampleInfo info_;
  std::array<QueuedSample, 64> entries_;
};

// Takes commands off imupos/command into the CommandQueue and wakes the worker.
class CommandListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  CommandListener(CommandQueue* commands, SampleQueue* samples)
      : commands_(commands), samples_(samples) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

 private:
  CommandQueue* commands_;
  SampleQueue* samples_;  // woken, so that the worker sees the command at once
  std::mutex mutex_;
  msg::Command msg_;
  eprosima::fastdds::dds::SampleInfo info_;
};

// sensor_msgs/Imu messages refused by the ROS 2 listener (ros2.enabled), by reason; read by the
// worker for the status.
struct Ros2InputCounts {
  std::atomic<std::uint64_t> bad_stamp{0};
  std::atomic<std::uint64_t> no_gyro{0};
  std::atomic<std::uint64_t> no_accel{0};
};

// Takes sensor_msgs/Imu off every ROS 2 input topic (one per device: ROS messages are keyless)
// and queues them as readings of the topic's device, through the same queue as imupos/imu.
// ROS's Imu carries no sequence number: the reading's seq is the sample's RTPS sequence number
// of its writer, +1 per message that writer wrote, so that what DDS lost on the way (a
// BEST_EFFORT gap, a KEEP_LAST overwrite before delivery) shows as the device's seq_missing as for
// native input; what a driver never wrote cannot show. A message refused here (dds/ros2_convert's
// RosImuVerdict) is counted in Ros2InputCounts and leaves a hole in that sequence: the estimator
// is told readings are missing, as it must not integrate over them.
class Ros2ImuListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // topics: the DDS topic name ("rt/imupos/imu0/imu") of each input and its device.
  Ros2ImuListener(SampleQueue* queue, std::vector<std::pair<std::string, DeviceKey>> topics,
                  Ros2InputCounts* counts)
      : queue_(queue), topics_(std::move(topics)), counts_(counts) {}
  const void* message() const noexcept { return &msg_; }
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;

 private:
  SampleQueue* queue_;
  const std::vector<std::pair<std::string, DeviceKey>> topics_;
  Ros2InputCounts* counts_;
  std::mutex mutex_;
  sensor_msgs::msg::Imu msg_;
  eprosima::fastdds::dds::SampleInfo info_;
  QueuedSample entry_;
};

// Logs each subscriber a writer gains or loses (on Fast DDS's thread; rare, so logging is fine):
// an operator sees who reads the poses, and a script can wait until the service's writer has
// matched its subscriber (a reader matches the writer on its own side first: poses written
// before the writer's side matched never reach it, the topic being VOLATILE).
class MatchLogger : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit MatchLogger(const char* topic) : topic_(topic) {}
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::PublicationMatchedStatus& info) override;

 private:
  const char* topic_;
};

}  // namespace imupos::runtime
