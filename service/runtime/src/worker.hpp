// The service's worker: the one thread that owns every device's estimator. It pops readings off
// the SampleQueue in order, has the DeviceRegistry admit and track them, steps the estimator,
// lets the OutputPolicy decide what to publish and writes it, releases silent devices, and
// publishes the status. Private to the runtime (service.cpp starts and stops it).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "command_queue.hpp"
#include "fleet.hpp"
#include "health.hpp"
#include "imupos/config/config.hpp"
#include "imupos/dds/status.hpp"
#include "imupos/idl/imupos.h"
#include "imupos/runtime/device_registry.hpp"
#include "imupos/runtime/output_policy.hpp"
#include "imupos/runtime/sample_queue.hpp"
#include "imupos/runtime/service.hpp"
#include "imupos/runtime/state_saver.hpp"
#include "listeners.hpp"
#include "metrics.hpp"
#include "worker_timing.hpp"
#include "writer_bindings.hpp"

namespace imupos::runtime {

// The DDS entities the worker uses, owned by the service's participant.
struct WorkerEntities {
  eprosima::fastdds::dds::DataWriter* pose = nullptr;
  // imupos/pose_batch: null unless service.pose_output is pose_batch or both.
  eprosima::fastdds::dds::DataWriter* pose_batch = nullptr;
  eprosima::fastdds::dds::DataWriter* bias = nullptr;
  eprosima::fastdds::dds::DataWriter* stillness = nullptr;
  eprosima::fastdds::dds::DataWriter* status = nullptr;
  eprosima::fastdds::dds::DataWriter* command_reply = nullptr;
  // The input readers: their SampleLost and SampleRejected counts go into the status.
  eprosima::fastdds::dds::DataReader* imu = nullptr;
  eprosima::fastdds::dds::DataReader* batch = nullptr;
  // ROS 2 (ros2.enabled): each ROS device's Odometry and PoseStamped writers, with its frame ids
  // resolved; the sensor_msgs/Imu readers (their DDS losses go into the status too) and what
  // their listener refused.
  struct Ros2Output {
    DeviceKey device;
    eprosima::fastdds::dds::DataWriter* odom = nullptr;
    eprosima::fastdds::dds::DataWriter* pose = nullptr;
    std::string frame_id;
    std::string child_frame_id;
  };
  std::vector<Ros2Output> ros2_outputs;
  std::vector<eprosima::fastdds::dds::DataReader*> ros2_imu;
  const Ros2InputCounts* ros2_counts = nullptr;
  // security.bind_device_ids under DDS Security: the readings the input listeners refused.
  const BindingCounts* binding_counts = nullptr;
};

class Worker : public ReceiveStepper {
 public:
  // Allocates for config.service.max_devices devices up front (on the constructing thread).
  // saver: where the devices' learned states go and come from (service.state_dir); nullptr when
  // nothing is kept.
  // commands: a client's commands to the devices (imupos/command); nullptr: none.
  // metrics: where each status and the latency counts go (metrics.enabled); nullptr: none.
  // fleet: the device buckets this member serves (fleet.enabled); nullptr: every device.
  Worker(const config::Config& config, const ServiceOptions& options, SampleQueue* queue,
         const WorkerEntities& entities, StateSaver* saver = nullptr,
         CommandQueue* commands = nullptr, MetricsExporter* metrics = nullptr,
         const FleetShare* fleet = nullptr);
  ~Worker() override;
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // The worker thread's body: processes readings until stop is set, then what is queued, and
  // publishes a status at start, every service.status_period_s and at the end.
  void Run(const std::atomic<bool>& stop);

  // service.step_on_receive: on a DDS receive thread, steps the readings of one message at once
  // when the worker is idle (not in a pass), nothing is queued or in its hands, and their device
  // is held already; false (they are queued) otherwise, and whenever the worker is not running.
  bool TryStep(const QueuedSample* entries, std::size_t count) override;

 private:
  struct Slot;

  void Drain();
  // Applies the queued commands between two readings, each answered on imupos/command_reply.
  void HandleCommands();
  // nullptr when done, or why not.
  const char* Apply(const QueuedCommand& command);
  void ResetDevice(const DeviceKey& key, Slot& slot, const char* why);
  void Process(const QueuedSample& entry);
  Admitted Admit(const DeviceKey& key, std::int64_t now_ns);
  // False when the reading is refused (a second writer while the owner sends).
  bool Track(DeviceTracker& tracker, Slot& slot, const QueuedSample& entry);
  void Publish(std::size_t slot_index, Slot& slot, const QueuedSample& entry,
               const core::StepResult& result);
  // The device's pose after reading seq, where service.pose_output sends it: on imupos/pose at
  // once, and/or into the device's pose batch (written when full, or by FlushPoseBatches).
  void EmitPose(std::size_t slot_index, Slot& slot, std::uint64_t seq);
  // Writes every device's pose batch that holds poses: at the end of each pass over what the
  // worker took from the queue, so a batch never waits for readings to come.
  void FlushPoseBatches();
  void FlushPoseBatch(Slot& slot);
  // The pose on the device's ROS 2 topics, when it has them and the pose is valid.
  void PublishRos2(Slot& slot);
  void WarnOfRaisedThreshold(const DeviceKey& key, Slot& slot);
  // False when the write failed (counted in publish_errors).
  bool Write(eprosima::fastdds::dds::DataWriter* writer, void* sample);
  // The latency of the n readings just processed (metrics).
  void ObserveLatency(const QueuedSample* entries, std::size_t n);
  // Renews the liveliness of the pose, bias and stillness writers at their readers (hot standby:
  // a service whose worker stops asserting is passed over once the readers' lease runs out).
  void AssertLiveliness();
  void Housekeeping(std::int64_t now_ns);
  void Release(const SilenceEvent& event);
  // A new device resumes from its saved state, when there is one it may use.
  void Restore(const DeviceKey& key, Slot& slot);
  // The device's learned state to the saver (when it has one), and when the next is due.
  void OfferState(std::size_t slot_index, const DeviceKey& key, Slot& slot, std::int64_t now_ns);
  // The readings between a restored state and the device's first reading since.
  void CountOutage(const DeviceKey& key, Slot& slot, std::uint64_t seq);

  void PublishStatus(std::int64_t now_ns);
  void FillServiceCounts(std::int64_t now_ns);
  void FillInputReaderCounts();
  void LogBindingRefusals();
  void FillDevices(std::int64_t now_ns);
  dds::DeviceStatus DeviceStatusOf(const DeviceKey& key, const Slot& slot,
                                   const DeviceTracker& tracker, std::int64_t now_ns) const;

  // Totals of released devices, so that service-wide totals cover every device ever seen.
  struct ReleasedTotals {
    std::uint64_t received = 0;
    std::uint64_t accepted = 0;
    std::uint64_t rejected = 0;
    std::uint64_t seq_missing = 0;
    std::uint64_t poses_published = 0;
  };

  const config::Config config_;
  const OutputPolicyConfig policy_config_;
  const std::int64_t status_period_ns_;
  const std::chrono::steady_clock::duration liveliness_period_;  // a quarter of the lease
  SampleQueue* queue_;
  const WorkerEntities entities_;
  const std::int64_t start_ns_;

  std::vector<QueuedSample> pop_buffer_;
  const std::chrono::nanoseconds spin_;    // service.worker_spin_us
  const bool pose_single_;                 // service.pose_output writes imupos/pose
  const std::size_t pose_batch_max_;       // service.pose_batch_max
  std::vector<std::size_t> pose_batched_;  // slots whose batch got a pose since the last flush
  DeviceRegistry registry_;
  std::vector<std::unique_ptr<Slot>> slots_;  // by DeviceRegistry slot; null when free
  ReleasedTotals released_;
  std::uint64_t publish_errors_ = 0;
  StateSaver* const saver_;
  CommandQueue* const commands_;
  std::vector<QueuedCommand> command_buffer_;
  msg::CommandReply reply_msg_;
  const std::int64_t state_period_ns_;
  const std::uint64_t config_fingerprint_;
  std::uint64_t devices_restored_ = 0;
  std::uint64_t state_restore_refused_ = 0;
  dds::ServiceStatus status_;
  msg::ServiceStatus status_msg_;
  std::vector<eprosima::fastdds::dds::DataReader*> input_readers_;  // reused per status
  // The binding refusals (readings_refused_*) the log has told of: a warning per status period
  // in which they grew, never one per reading.
  std::uint64_t binding_refusals_logged_ = 0;
  HealthFiles health_;  // health.heartbeat_file, health.ready_file
  MetricsExporter* const metrics_;
  WorkerLatency latency_;    // worker only; copied to metrics_ with each status
  WorkerTiming timing_;      // the status's TimingSplit, one status period at a time
  std::int64_t pop_ns_ = 0;  // when the worker last took readings off the queue
  // service.step_on_receive: a pass of the worker, or readings stepped on a receive thread,
  // hold it; TryStep steps only while the worker runs (receive_open_, under it).
  std::mutex pass_mutex_;
  bool receive_open_ = false;
  std::uint64_t stepped_on_receive_ = 0;  // readings TryStep took (the status's count)
  const FleetShare* const fleet_;
  std::uint64_t fleet_version_ = 0;          // of the share last handed off by
  std::uint64_t fleet_devices_adopted_ = 0;  // created in a bucket a change gave this member
};

}  // namespace imupos::runtime
