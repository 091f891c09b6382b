// libFuzzer target: what imupos-service does with the bytes of an IMU message off the wire, on any
// bytes: the generated types read them (Fast CDR), the one conversion point turns them into core
// samples (imupos::dds::ToCore), and the runtime's parts check and use them as the worker does.
//
// The input is a run of frames (idl_frames.hpp), each one DATA message of imupos/imu or
// imupos/imu_batch from one of four writers. Each frame goes the service's way:
//   1. the DataReader: the generated PubSubType computes the instance key (a deserialize into a
//      key object, then getKey) and takes the sample (a deserialize into the listener's message,
//      one per topic, reused from frame to frame as the listeners reuse theirs). Like Fast DDS's
//      take, the return value of deserialize is not looked at;
//   2. the listener (service/runtime/src/listeners.cpp): device key, writer, seq, ToCore, the
//      readings of a batch queued 64 at a time on the SampleQueue; a writer that leaves queues
//      its marker;
//   3. the worker (service/runtime/src/worker.cpp, Process): the DeviceRegistry admits the device
//      (at most 4 here; one on probation may be evicted for a newcomer), its DeviceTracker judges
//      the reading (writer, seq), the DeviceEstimator steps (its sample gate: non-finite, out of
//      range, time going back), the OutputPolicy decides, and the pose, bias and stillness
//      messages are filled (ToMsg) and serialized as a DataWriter would; silent devices are swept
//      and released; at the end the status is filled, serialized and read back.
// This file mirrors that code (the listeners and the worker are private to the runtime and need a
// DDS participant): a change there is a change here.
//
// Besides not crashing, not letting an exception out and not tripping a sanitizer:
//   - ToCore keeps every field of a reading bit for bit;
//   - the estimator accepts only finite samples, and a valid pose it publishes is finite;
//   - every output message serializes within its type's bound and reads back to the same values.
//
// The input types are the service's guarded ones (dds/guarded_type.hpp): the generated types let
// Fast CDR's BadParamException out on the receive thread, which ended the service (the first
// finding of this target; regressions/idl).
#include <fastcdr/exceptions/Exception.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_check.hpp"
#include "idl_frames.hpp"
#include "imupos/config/config.hpp"
#include "imupos/core/estimator.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/guarded_type.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/runtime/device_key.hpp"
#include "imupos/runtime/device_registry.hpp"
#include "imupos/runtime/output_policy.hpp"
#include "imupos/runtime/sample_queue.hpp"

namespace imupos::fuzz {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr std::size_t kMaxDevices = 4;
// Small enough that a few batches fill it: the drops and the fair share are part of the run.
constexpr std::size_t kQueueCapacity = 128;
// The listener's batch chunk (ImuBatchListener::entries_).
constexpr std::size_t kListenerChunk = 64;

bool Same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool Same(const Eigen::Vector3d& a, const msg::Vector3& b) {
  return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}

bool Same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}

bool Same(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Same(a.w(), b.w()) && Same(a.vec(), b.vec());
}

runtime::WriterId WriterOf(unsigned index) {
  runtime::WriterId id{};
  id.fill(0x5a);
  id[15] = static_cast<std::uint8_t>(index + 1);
  return id;
}

// Step 1: what the DataReader does with a received payload. False when the frame is dropped
// (it did not deserialize: the guarded type counted it).
template <class PubSubType, class Message>
bool Receive(PubSubType& type, const Frame& frame, Message* message) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(frame.size));
  if (frame.size > 0) std::memcpy(payload.data, frame.payload, frame.size);
  payload.length = static_cast<std::uint32_t>(frame.size);
  // The service's guarded types (dds/guarded_type.hpp): a throw here is a finding. The key of
  // the instance, when the writer sent no key hash (DataReaderHistory), then the take into the
  // listener's message, whose result Fast DDS does not look at (the listener checks
  // LastDeserializeFailed).
  Message key_object;
  if (!type.deserialize(&payload, &key_object)) return false;
  eprosima::fastrtps::rtps::InstanceHandle_t handle;
  type.getKey(&key_object, &handle, false);
  type.deserialize(&payload, message);
  return !imupos::dds::LastDeserializeFailed();
}

// A message the worker writes: serialized as its DataWriter would (into a payload of the type's
// bound), then read back.
template <class PubSubType, class Message>
Message ThroughWriter(PubSubType& type, Message& message) {
  SerializedPayload_t payload(type.m_typeSize);
  IMUPOS_FUZZ_CHECK(type.serialize(&message, &payload), "an output message does not serialize");
  Message back;
  IMUPOS_FUZZ_CHECK(type.deserialize(&payload, &back), "an output message does not read back");
  return back;
}

// What the worker keeps per device (Worker::Slot).
struct Device {
  Device(const runtime::DeviceKey& key, const config::Config& config,
         const runtime::OutputPolicyConfig& policy_config)
      : estimator(config.estimator), policy(policy_config) {
    pose_msg.device_id(key.c_str());
    bias_msg.device_id(key.c_str());
    stillness_msg.device_id(key.c_str());
  }
  core::DeviceEstimator estimator;
  runtime::OutputPolicy policy;
  core::SampleCounters base_counters;
  std::uint64_t poses_published = 0;
  msg::Pose pose_msg;
  msg::Bias bias_msg;
  msg::Stillness stillness_msg;
};

config::Config FuzzConfig() {
  config::Config config;
  config.service.max_devices = static_cast<std::int32_t>(kMaxDevices);
  return config;
}

runtime::DeviceRegistryConfig RegistryConfigOf(const config::ServiceConfig& service) {
  runtime::DeviceRegistryConfig registry;
  registry.max_devices = static_cast<std::size_t>(service.max_devices);
  registry.stale_after_ns = core::SToNs(service.stale_after_s);
  registry.release_after_ns = core::SToNs(service.release_after_s);
  registry.writer_takeover_ns = core::SToNs(service.writer_takeover_s);
  return registry;
}

class Service {
 public:
  Service()
      : config_(FuzzConfig()),
        policy_config_(runtime::MakeOutputPolicyConfig(config_.service.pose_rate_hz,
                                                       config_.service.status_period_s)),
        queue_(kQueueCapacity, kMaxDevices),
        registry_(RegistryConfigOf(config_.service)),
        slots_(kMaxDevices),
        pop_buffer_(256) {
    batch_msg_.readings().reserve(kListenerChunk);
  }

  void OnFrame(const Frame& frame) {
    now_ns_ += frame.advance_ns;
    const runtime::WriterId writer = WriterOf(frame.writer);
    if (frame.batch) {
      if (Receive(batch_type_, frame, &batch_msg_)) QueueBatch(writer);
    } else {
      if (Receive(imu_type_, frame, &imu_msg_)) QueueImu(writer);
    }
    if (frame.writer_leaves) {  // QueueWriterGone
      runtime::QueuedSample marker;
      marker.writer = writer;
      marker.received_ns = now_ns_;
      marker.writer_gone = true;
      queue_.Push(marker);
    }
    if (!frame.worker_busy) Drain();
  }

  void Finish() {
    Drain();
    PublishStatus();
  }

 private:
  // Step 2: ImuListener::on_data_available.
  void QueueImu(const runtime::WriterId& writer) {
    runtime::QueuedSample entry;
    entry.device =
        runtime::DeviceKey::From({imu_msg_.device_id().c_str(), imu_msg_.device_id().size()});
    entry.writer = writer;
    entry.seq = imu_msg_.reading().seq();
    entry.sample = dds::ToCore(imu_msg_.reading());
    entry.received_ns = now_ns_;
    CheckConversion(imu_msg_.reading(), entry.sample);
    queue_.Push(entry);
  }

  // Step 2: ImuBatchListener::on_data_available.
  void QueueBatch(const runtime::WriterId& writer) {
    const runtime::DeviceKey device =
        runtime::DeviceKey::From({batch_msg_.device_id().c_str(), batch_msg_.device_id().size()});
    const auto& readings = batch_msg_.readings();
    for (std::size_t begin = 0; begin < readings.size(); begin += entries_.size()) {
      const std::size_t n = std::min(entries_.size(), readings.size() - begin);
      for (std::size_t i = 0; i < n; ++i) {
        runtime::QueuedSample& entry = entries_[i];
        entry = runtime::QueuedSample{};
        entry.device = device;
        entry.writer = writer;
        entry.seq = readings[begin + i].seq();
        entry.sample = dds::ToCore(readings[begin + i]);
        entry.received_ns = now_ns_;
        CheckConversion(readings[begin + i], entry.sample);
      }
      queue_.PushMany(entries_.data(), n);
    }
  }

  static void CheckConversion(const msg::ImuReading& reading, const core::ImuSample& sample) {
    IMUPOS_FUZZ_CHECK(sample.t_ns == reading.t_ns() &&
                          Same(sample.accel_m_s2, reading.accel_m_s2()) &&
                          Same(sample.gyro_rad_s, reading.gyro_rad_s()),
                      "ToCore changed a reading");
  }

  // Step 3: Worker::Run's loop and Housekeeping.
  void Drain() {
    for (;;) {
      const std::size_t n = queue_.PopUntil(&pop_buffer_, std::chrono::steady_clock::now());
      for (std::size_t i = 0; i < n; ++i) Process(pop_buffer_[i]);
      if (n < pop_buffer_.size()) break;
    }
    for (const runtime::SilenceEvent& event : registry_.Sweep(now_ns_)) {
      if (event.kind == runtime::SilenceEvent::Kind::kReleased) {
        IMUPOS_FUZZ_CHECK(slots_[event.slot] != nullptr, "slot %zu released twice", event.slot);
        slots_[event.slot].reset();
      }
    }
  }

  // Step 3: Worker::Process, Admit, Track and Publish.
  void Process(const runtime::QueuedSample& entry) {
    if (entry.writer_gone) {
      registry_.WriterGone(entry.writer);
      return;
    }
    if (entry.drops_only) {  // the queue's drops of a device that sent nothing since
      if (runtime::DeviceTracker* tracker = registry_.Find(entry.device)) {
        tracker->OnQueueDrops(entry.dropped_before);
      }
      return;
    }
    const runtime::Admitted admitted = registry_.Admit(entry.device, entry.received_ns);
    if (admitted.evicted) {  // a device on probation made room: its slot is the newcomer's
      IMUPOS_FUZZ_CHECK(admitted.evicted_event.slot < slots_.size() &&
                            slots_[admitted.evicted_event.slot] != nullptr,
                        "the registry evicted a device from slot %zu, which holds none",
                        admitted.evicted_event.slot);
      slots_[admitted.evicted_event.slot].reset();
    }
    if (admitted.admission == runtime::Admission::kCreated) {
      slots_[admitted.slot] = std::make_unique<Device>(entry.device, config_, policy_config_);
    }
    if (admitted.tracker == nullptr) return;
    IMUPOS_FUZZ_CHECK(admitted.slot < slots_.size() && slots_[admitted.slot] != nullptr,
                      "the registry admitted a device into slot %zu, which holds none",
                      admitted.slot);
    Device& device = *slots_[admitted.slot];
    admitted.tracker->OnQueueDrops(entry.dropped_before);
    const runtime::ArrivalVerdict verdict =
        admitted.tracker->OnReading(entry.writer, entry.seq, entry.sample.t_ns, entry.received_ns);
    if (verdict.foreign) return;
    if (verdict.reset) {
      device.base_counters += device.estimator.counters();
      device.estimator.Reset();
      device.policy.Reset();
    }
    if (verdict.missing > 0) device.estimator.NoteLostReadings(verdict.missing);
    const core::StepResult result = device.estimator.Step(entry.sample);
    if (result.accepted()) {
      IMUPOS_FUZZ_CHECK(entry.sample.accel_m_s2.allFinite() && entry.sample.gyro_rad_s.allFinite(),
                        "the estimator accepted a non-finite sample");
      admitted.tracker->OnAccepted(entry.sample.t_ns);
    }
    Publish(device, entry, result);
  }

  void Publish(Device& device, const runtime::QueuedSample& entry, const core::StepResult& result) {
    const runtime::OutputDecision out = device.policy.Decide(result, entry.sample.t_ns);
    if (out.pose) {
      const core::PoseEstimate& pose = device.estimator.pose();
      if (pose.valid) {
        IMUPOS_FUZZ_CHECK(pose.p_nav_m.allFinite() && pose.v_nav_m_s.allFinite() &&
                              pose.q_nav_body.coeffs().allFinite() &&
                              std::isfinite(pose.time_since_zupt_s),
                          "a valid pose to publish is not finite");
      }
      dds::ToMsg(pose, entry.seq, &device.pose_msg);
      const core::PoseEstimate back = dds::ToCore(ThroughWriter(pose_type_, device.pose_msg));
      IMUPOS_FUZZ_CHECK(back.t_ns == pose.t_ns && back.valid == pose.valid &&
                            back.still == pose.still && Same(back.p_nav_m, pose.p_nav_m) &&
                            Same(back.v_nav_m_s, pose.v_nav_m_s) &&
                            Same(back.q_nav_body, pose.q_nav_body) &&
                            Same(back.time_since_zupt_s, pose.time_since_zupt_s),
                        "a published pose does not read back");
      ++device.poses_published;
    }
    if (out.bias) {
      const core::BiasEstimate& bias = device.estimator.bias();
      dds::ToMsg(bias, entry.seq, entry.sample.t_ns, &device.bias_msg);
      const msg::Bias back_msg = ThroughWriter(bias_type_, device.bias_msg);
      const core::BiasEstimate back = dds::ToCore(back_msg);
      IMUPOS_FUZZ_CHECK(back.valid == bias.valid && back.accepted == bias.accepted &&
                            back.sequence == bias.sequence &&
                            Same(back.gyro_body_rad_s, bias.gyro_body_rad_s) &&
                            Same(back.accel_nav_m_s2, bias.accel_nav_m_s2),
                        "a published bias does not read back");
    }
    if (out.stillness) {
      const core::StillnessInfo& still = device.estimator.stillness();
      dds::ToMsg(still, entry.seq, entry.sample.t_ns, &device.stillness_msg);
      const core::StillnessInfo back =
          dds::ToCore(ThroughWriter(stillness_type_, device.stillness_msg));
      IMUPOS_FUZZ_CHECK(back.state == still.state && back.still == still.still &&
                            back.transitions == still.transitions &&
                            Same(back.statistic, still.statistic),
                        "a published stillness does not read back");
    }
  }

  // Worker::PublishStatus, without the DDS readers' counts.
  void PublishStatus() {
    dds::ServiceStatus status;
    status.service_id = "imupos-fuzz";
    status.max_devices = static_cast<std::uint32_t>(kMaxDevices);
    status.devices_active = static_cast<std::uint32_t>(registry_.size());
    status.devices_created = registry_.devices_created();
    status.devices_released = registry_.devices_released();
    status.devices_evicted = registry_.devices_evicted();
    status.devices_refused = registry_.devices_refused();
    status.samples_refused = registry_.samples_refused();
    status.samples_bad_device_id = registry_.samples_bad_device_id();
    status.samples_queue_overflow = queue_.overflow_count();
    status.samples_queue_share_dropped = queue_.share_drops();
    status.queue_capacity = static_cast<std::uint32_t>(queue_.capacity());
    status.queue_high_water = static_cast<std::uint32_t>(queue_.high_water());
    registry_.ForEach([&](const runtime::DeviceKey& key, std::size_t slot,
                          const runtime::DeviceTracker& tracker) {
      IMUPOS_FUZZ_CHECK(slots_[slot] != nullptr, "device %s held without its slot", key.c_str());
      const Device& device = *slots_[slot];
      dds::DeviceStatus d;
      d.device_id = std::string(key.view());
      d.stale = tracker.stale();
      d.last_sample_age_s = core::NsToS(tracker.silent_ns(now_ns_));
      d.last_t_ns = tracker.last_t_ns();
      d.samples = device.base_counters;
      d.samples += device.estimator.counters();
      d.stream = tracker.counters();
      d.poses_published = device.poses_published;
      status.devices.push_back(std::move(d));
    });
    dds::ToMsg(status, &status_msg_);
    const dds::ServiceStatus back = dds::FromMsg(ThroughWriter(status_type_, status_msg_));
    IMUPOS_FUZZ_CHECK(back.devices.size() == status.devices.size() &&
                          back.samples_refused == status.samples_refused &&
                          back.samples_bad_device_id == status.samples_bad_device_id,
                      "the status does not read back");
    for (std::size_t i = 0; i < back.devices.size(); ++i) {
      IMUPOS_FUZZ_CHECK(back.devices[i].device_id == status.devices[i].device_id &&
                            back.devices[i].samples.received == status.devices[i].samples.received,
                        "device %zu of the status does not read back", i);
    }
  }

  const config::Config config_;
  const runtime::OutputPolicyConfig policy_config_;
  runtime::SampleQueue queue_;
  runtime::DeviceRegistry registry_;
  std::vector<std::unique_ptr<Device>> slots_;
  std::vector<runtime::QueuedSample> pop_buffer_;
  std::array<runtime::QueuedSample, kListenerChunk> entries_;
  std::int64_t now_ns_ = 1'000'000'000;

  imupos::dds::GuardedImuType imu_type_;
  imupos::dds::GuardedImuBatchType batch_type_;
  msg::PosePubSubType pose_type_;
  msg::BiasPubSubType bias_type_;
  msg::StillnessPubSubType stillness_type_;
  msg::ServiceStatusPubSubType status_type_;
  msg::Imu imu_msg_;
  msg::ImuBatch batch_msg_;
  msg::ServiceStatus status_msg_;
};

}  // namespace
}  // namespace imupos::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imupos::fuzz;
  Service service;
  Frame frame;
  while (NextFrame(&data, &size, &frame)) service.OnFrame(frame);
  service.Finish();
  return 0;
}
