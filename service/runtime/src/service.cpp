#include "imupos/runtime/service.hpp"

#include <pthread.h>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstring>
#include <fastdds/dds/core/status/SampleRejectedStatus.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <mutex>
#include <thread>
#include <vector>

#include "imupos/core/estimator.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/dds/status.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/runtime/device_registry.hpp"
#include "imupos/runtime/log.hpp"
#include "imupos/runtime/output_policy.hpp"
#include "imupos/runtime/sample_queue.hpp"

namespace imupos::runtime {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using SteadyClock = std::chrono::steady_clock;

namespace {

// How often the worker looks for stale and releasable devices when no sample wakes it.
constexpr std::chrono::milliseconds kHousekeepingPeriod{50};
// Entries the worker moves out of the queue per lock.
constexpr std::size_t kPopBatch = 256;

std::int64_t SteadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch())
      .count();
}

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

WriterId ToWriterId(const fdds::InstanceHandle_t& handle) {
  WriterId id{};
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;
  std::memcpy(id.data(), bytes, id.size());
  return id;
}

void Accumulate(const core::SampleCounters& from, core::SampleCounters* into) {
  into->received += from.received;
  into->accepted += from.accepted;
  for (std::size_t i = 0; i < core::kSampleVerdictCount; ++i) into->rejected[i] += from.rejected[i];
  into->gaps += from.gaps;
  into->realignments += from.realignments;
}

// Takes single readings off imupos/imu on Fast DDS's threads and queues them. Nothing else.
class ImuListener : public fdds::DataReaderListener {
 public:
  explicit ImuListener(SampleQueue* queue) : queue_(queue) {}

  void on_data_available(fdds::DataReader* reader) override {
    // Fast DDS may call this from more than one receive thread (SHM and UDP): msg_ is guarded.
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;  // instance state changes (writer gone) carry no reading
      entry_.device = DeviceKey::From({msg_.device_id().c_str(), msg_.device_id().size()});
      entry_.writer = ToWriterId(info_.publication_handle);
      entry_.seq = msg_.reading().seq();
      entry_.sample = dds::ToCore(msg_.reading());
      entry_.received_ns = SteadyNs();
      queue_->Push(entry_);
    }
  }

 private:
  SampleQueue* queue_;
  std::mutex mutex_;
  msg::Imu msg_;
  fdds::SampleInfo info_;
  QueuedSample entry_;
};

// Takes batches off imupos/imu_batch and queues their readings, oldest first.
class ImuBatchListener : public fdds::DataReaderListener {
 public:
  explicit ImuBatchListener(SampleQueue* queue) : queue_(queue) { msg_.readings().reserve(64); }

  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&msg_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      const DeviceKey device = DeviceKey::From({msg_.device_id().c_str(), msg_.device_id().size()});
      const WriterId writer = ToWriterId(info_.publication_handle);
      const std::int64_t now_ns = SteadyNs();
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
        }
        queue_->PushMany(entries_.data(), n);
      }
    }
  }

 private:
  SampleQueue* queue_;
  std::mutex mutex_;
  msg::ImuBatch msg_;
  fdds::SampleInfo info_;
  std::array<QueuedSample, 64> entries_;
};

// Logs each subscriber a writer gains or loses (on Fast DDS's thread; rare, so logging is fine):
// an operator sees who reads the poses, and a script can wait until the service's writer has
// matched its subscriber (a reader matches the writer on its own side first: poses written
// before the writer's side matched never reach it, the topic being VOLATILE).
class MatchLogger : public fdds::DataWriterListener {
 public:
  explicit MatchLogger(const char* topic) : topic_(topic) {}
  void on_publication_matched(fdds::DataWriter* /*writer*/,
                              const fdds::PublicationMatchedStatus& info) override {
    Log(LogLevel::kInfo, "%s: %s a subscriber (%d matched)", topic_,
        info.current_count_change > 0 ? "matched" : "lost", info.current_count);
  }

 private:
  const char* topic_;
};

// What the worker keeps about one device besides its DeviceTracker.
struct DeviceSlot {
  DeviceSlot(const DeviceKey& device, const core::EstimatorConfig& estimator_config,
             const OutputPolicyConfig& policy_config)
      : estimator(estimator_config), policy(policy_config) {
    pose_msg.device_id(device.c_str());
    bias_msg.device_id(device.c_str());
    stillness_msg.device_id(device.c_str());
  }

  // Over every estimator the device had (resets included).
  core::SampleCounters counters() const {
    core::SampleCounters total = base_counters;
    Accumulate(estimator.counters(), &total);
    return total;
  }

  core::DeviceEstimator estimator;
  OutputPolicy policy;
  core::SampleCounters base_counters;  // of estimator runs before the last reset
  std::uint64_t poses_published = 0;

  // Preallocated output messages: device_id set once.
  msg::Pose pose_msg;
  msg::Bias bias_msg;
  msg::Stillness stillness_msg;
};

DeviceRegistryConfig RegistryConfigOf(const config::ServiceConfig& service) {
  DeviceRegistryConfig registry;
  registry.max_devices = static_cast<std::size_t>(service.max_devices);
  registry.stale_after_ns = core::SToNs(service.stale_after_s);
  registry.release_after_ns = core::SToNs(service.release_after_s);
  return registry;
}

// Totals of released devices, so that service-wide totals cover every device ever seen.
struct ReleasedTotals {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::uint64_t rejected = 0;
  std::uint64_t seq_missing = 0;
  std::uint64_t poses_published = 0;
};

}  // namespace

class Service::Impl {
 public:
  Impl(const config::Config& config, const ServiceOptions& options)
      : config_(config),
        options_(options),
        policy_config_(
            MakeOutputPolicyConfig(config.service.pose_rate_hz, config.service.status_period_s)),
        queue_(options.queue_capacity),
        imu_listener_(&queue_),
        batch_listener_(&queue_),
        registry_(RegistryConfigOf(config.service)),
        slots_(registry_.max_devices()) {
    pop_buffer_.resize(kPopBatch);
    status_.service_id = options_.service_id;
    // On this thread: the worker's status assembly allocates nothing for its own list.
    status_.devices.reserve(std::min(registry_.max_devices(), dds::kMaxStatusDevices));

    participant_ = std::make_unique<dds::Participant>(
        config_.service.domain_id, config_.service.dds_profile, "imupos-service");
    fdds::Topic* imu = participant_->MakeTopic(dds::kImuTopic, new msg::ImuPubSubType());
    fdds::Topic* batch =
        participant_->MakeTopic(dds::kImuBatchTopic, new msg::ImuBatchPubSubType());
    fdds::Topic* pose = participant_->MakeTopic(dds::kPoseTopic, new msg::PosePubSubType());
    fdds::Topic* bias = participant_->MakeTopic(dds::kBiasTopic, new msg::BiasPubSubType());
    fdds::Topic* stillness =
        participant_->MakeTopic(dds::kStillnessTopic, new msg::StillnessPubSubType());
    fdds::Topic* status =
        participant_->MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType());

    pose_writer_ = participant_->MakeWriter(pose, dds::kProfilePoseWriter, &pose_matches_,
                                            fdds::StatusMask::publication_matched());
    bias_writer_ = participant_->MakeWriter(bias, dds::kProfileStateWriter);
    stillness_writer_ = participant_->MakeWriter(stillness, dds::kProfileStateWriter);
    status_writer_ = participant_->MakeWriter(status, dds::kProfileStatusWriter);
    CheckInstanceLimit(pose_writer_->get_qos().resource_limits().max_instances,
                       dds::kProfilePoseWriter);
    CheckInstanceLimit(bias_writer_->get_qos().resource_limits().max_instances,
                       dds::kProfileStateWriter);

    // Readers last: samples may arrive as soon as they exist, and the worker is not running yet
    // (they wait in the queue).
    imu_reader_ = participant_->MakeReader(imu, dds::kProfileImuReader, &imu_listener_,
                                           fdds::StatusMask::data_available());
    CheckInstanceLimit(imu_reader_->get_qos().resource_limits().max_instances,
                       dds::kProfileImuReader);
    batch_reader_ = participant_->MakeReader(batch, dds::kProfileImuBatchReader, &batch_listener_,
                                             fdds::StatusMask::data_available());
    CheckInstanceLimit(batch_reader_->get_qos().resource_limits().max_instances,
                       dds::kProfileImuBatchReader);
    start_ns_ = SteadyNs();
  }

  ~Impl() {
    Stop();
    // The readers go before their listeners: delete the participant (and with it every entity)
    // first.
    participant_.reset();
  }

  void Start() {
    if (worker_.joinable()) return;
    stop_.store(false);
    worker_ = std::thread([this] { Run(); });
    Log(LogLevel::kInfo, "running on domain %d: max %d devices, queue of %zu samples",
        config_.service.domain_id, config_.service.max_devices, queue_.capacity());
  }

  void Stop() {
    if (!worker_.joinable()) return;
    stop_.store(true);
    queue_.Wake();
    worker_.join();
  }

 private:
  // Raising max_instances is what lets more than 10 devices through; refusing devices beyond
  // max_devices needs the reader to see them, so the profile must allow more.
  void CheckInstanceLimit(std::int32_t max_instances, const char* profile) const {
    if (max_instances > 0 && config_.service.max_devices > max_instances) {
      throw ConfigConflict("service.max_devices = " + std::to_string(config_.service.max_devices) +
                           ": must not exceed max_instances = " + std::to_string(max_instances) +
                           " of QoS profile " + profile);
    }
  }

  void Run() {
    // Named, so that tools (top -H, the tests' allocation probe) can tell it from Fast DDS's.
    pthread_setname_np(pthread_self(), "imupos-worker");
    PublishStatus(SteadyNs());
    auto next_housekeeping = SteadyClock::now();
    const std::int64_t status_period_ns = core::SToNs(config_.service.status_period_s);
    std::int64_t next_status_ns = SteadyNs() + status_period_ns;
    while (!stop_.load()) {
      const std::size_t n = queue_.PopUntil(&pop_buffer_, next_housekeeping);
      for (std::size_t i = 0; i < n; ++i) Process(pop_buffer_[i]);
      const auto now = SteadyClock::now();
      if (now >= next_housekeeping) {
        const std::int64_t now_ns = SteadyNs();
        Housekeeping(now_ns);
        if (now_ns >= next_status_ns) {
          PublishStatus(now_ns);
          next_status_ns = now_ns + status_period_ns;
        }
        next_housekeeping = now + kHousekeepingPeriod;
      }
    }
    // What was queued when the stop came is still processed (once: publishers may go on).
    for (std::size_t round = 0; round * kPopBatch < queue_.capacity(); ++round) {
      const std::size_t n = queue_.PopUntil(&pop_buffer_, SteadyClock::now());
      for (std::size_t i = 0; i < n; ++i) Process(pop_buffer_[i]);
      if (n < kPopBatch) break;
    }
    PublishStatus(SteadyNs());
  }

  // The per-sample path: no allocation once the device exists, no logging but for rare events.
  void Process(const QueuedSample& entry) {
    const Admitted admitted = Admit(entry.device);
    if (admitted.tracker == nullptr) return;
    DeviceSlot& slot = *slots_[admitted.slot];
    Track(*admitted.tracker, slot, entry);
    const core::StepResult result = slot.estimator.Step(entry.sample);
    if (result.accepted()) admitted.tracker->OnAccepted(entry.sample.t_ns);
    Publish(slot, entry, result);
  }

  Admitted Admit(const DeviceKey& key) {
    const Admitted admitted = registry_.Admit(key);
    if (admitted.admission == Admission::kCreated) {
      slots_[admitted.slot] = std::make_unique<DeviceSlot>(key, config_.estimator, policy_config_);
      Log(LogLevel::kInfo, "device %s: first sample, estimator created (%zu devices)", key.c_str(),
          registry_.size());
    } else if (admitted.admission == Admission::kRefusedFirst) {
      Log(LogLevel::kWarn, "device %s refused: %d devices already held (service.max_devices)",
          key.c_str(), config_.service.max_devices);
    }
    return admitted;
  }

  void Track(DeviceTracker& tracker, DeviceSlot& slot, const QueuedSample& entry) {
    const ArrivalVerdict verdict =
        tracker.OnReading(entry.writer, entry.seq, entry.sample.t_ns, entry.received_ns);
    const char* id = entry.device.c_str();
    if (verdict.back_from_stale) Log(LogLevel::kInfo, "device %s: samples again", id);
    if (verdict.reset) {
      Accumulate(slot.estimator.counters(), &slot.base_counters);
      slot.estimator.Reset();
      slot.policy.Reset();
      Log(LogLevel::kWarn, "device %s: new writer with its clock restarted: estimator reset", id);
    } else if (verdict.writer_changed) {
      Log(LogLevel::kWarn, "device %s: new writer (publisher restarted?): sequence restarts", id);
    }
    if (verdict.missing > 0) {
      Log(LogLevel::kDebug, "device %s: %llu samples missing before seq %llu", id,
          static_cast<unsigned long long>(verdict.missing),
          static_cast<unsigned long long>(entry.seq));
    }
  }

  void Publish(DeviceSlot& slot, const QueuedSample& entry, const core::StepResult& result) {
    const OutputDecision out = slot.policy.Decide(result, entry.sample.t_ns);
    if (out.pose) {
      dds::ToMsg(slot.estimator.pose(), entry.seq, &slot.pose_msg);
      Write(pose_writer_, &slot.pose_msg);
      ++slot.poses_published;
    }
    if (out.bias) {
      dds::ToMsg(slot.estimator.bias(), entry.seq, entry.sample.t_ns, &slot.bias_msg);
      Write(bias_writer_, &slot.bias_msg);
    }
    if (out.stillness) {
      dds::ToMsg(slot.estimator.stillness(), entry.seq, entry.sample.t_ns, &slot.stillness_msg);
      Write(stillness_writer_, &slot.stillness_msg);
    }
  }

  void Write(fdds::DataWriter* writer, void* sample) {
    const ReturnCode_t rc = writer->write(sample, fdds::HANDLE_NIL);
    if (rc != ReturnCode_t::RETCODE_OK) {
      if (publish_errors_++ == 0) {
        Log(LogLevel::kError,
            "write on %s failed with DDS return code %u (counted in publish_errors; logged once)",
            writer->get_topic()->get_name().c_str(), static_cast<unsigned>(rc()));
      }
    }
  }

  void Housekeeping(std::int64_t now_ns) {
    for (const SilenceEvent& event : registry_.Sweep(now_ns)) {
      if (event.kind == SilenceEvent::Kind::kReleased) {
        Release(event);
      } else {
        Log(LogLevel::kWarn, "device %s: stale (no sample for %.1f s)", event.key.c_str(),
            core::NsToS(event.silent_ns));
      }
    }
  }

  // The device is forgotten: its instances are disposed so that late joiners do not get the
  // state of a device that is gone, and its counts go into the service-wide totals.
  void Release(const SilenceEvent& event) {
    const std::unique_ptr<DeviceSlot> slot = std::move(slots_[event.slot]);
    const core::SampleCounters counters = slot->counters();
    released_.received += counters.received;
    released_.accepted += counters.accepted;
    released_.rejected += counters.rejected_total();
    released_.seq_missing += event.counters.seq_missing;
    released_.poses_published += slot->poses_published;
    pose_writer_->dispose(&slot->pose_msg, fdds::HANDLE_NIL);
    bias_writer_->dispose(&slot->bias_msg, fdds::HANDLE_NIL);
    stillness_writer_->dispose(&slot->stillness_msg, fdds::HANDLE_NIL);
    Log(LogLevel::kInfo, "device %s: released after %.1f s of silence (estimator freed)",
        event.key.c_str(), config_.service.release_after_s);
  }

  void PublishStatus(std::int64_t now_ns) {
    FillServiceCounts(now_ns);
    FillInputReaderCounts();
    FillDevices(now_ns);
    status_.publish_errors = publish_errors_;
    dds::ToMsg(status_, &status_msg_);
    Write(status_writer_, &status_msg_);
  }

  void FillServiceCounts(std::int64_t now_ns) {
    dds::ServiceStatus& s = status_;
    s.stamp_ns = WallNs();
    s.uptime_s = core::NsToS(now_ns - start_ns_);
    s.max_devices = static_cast<std::uint32_t>(config_.service.max_devices);
    s.devices_active = static_cast<std::uint32_t>(registry_.size());
    s.devices_created = registry_.devices_created();
    s.devices_released = registry_.devices_released();
    s.devices_refused = registry_.devices_refused();
    s.samples_refused = registry_.samples_refused();
    s.samples_bad_device_id = registry_.samples_bad_device_id();
    s.samples_queue_overflow = queue_.overflow_count();
    s.queue_capacity = static_cast<std::uint32_t>(queue_.capacity());
    s.queue_high_water = static_cast<std::uint32_t>(queue_.high_water());
  }

  // Fast DDS's own losses and rejections on the way in (SampleLost, SampleRejected).
  void FillInputReaderCounts() {
    std::uint64_t lost = 0;
    std::uint64_t rejected = 0;
    for (fdds::DataReader* reader : {imu_reader_, batch_reader_}) {
      fdds::SampleLostStatus lost_status;
      fdds::SampleRejectedStatus rejected_status;
      if (reader->get_sample_lost_status(lost_status) == ReturnCode_t::RETCODE_OK) {
        lost += static_cast<std::uint64_t>(lost_status.total_count);
      }
      if (reader->get_sample_rejected_status(rejected_status) == ReturnCode_t::RETCODE_OK) {
        rejected += rejected_status.total_count;
      }
    }
    status_.dds_samples_lost = lost;
    status_.dds_samples_rejected = rejected;
  }

  // Every device held (at most the IDL bound, sorted by id) and the totals over every device
  // ever seen.
  void FillDevices(std::int64_t now_ns) {
    ReleasedTotals totals = released_;
    std::uint32_t stale = 0;
    auto& list = status_.devices;
    list.clear();
    registry_.ForEach([&](const DeviceKey& key, std::size_t slot, const DeviceTracker& tracker) {
      dds::DeviceStatus d = DeviceStatusOf(key, *slots_[slot], tracker, now_ns);
      totals.received += d.samples.received;
      totals.accepted += d.samples.accepted;
      totals.rejected += d.samples.rejected_total();
      totals.seq_missing += d.stream.seq_missing;
      totals.poses_published += d.poses_published;
      if (d.stale) ++stale;
      if (list.size() < dds::kMaxStatusDevices) list.push_back(std::move(d));
    });
    std::sort(list.begin(), list.end(), [](const dds::DeviceStatus& a, const dds::DeviceStatus& b) {
      return a.device_id < b.device_id;
    });
    status_.devices_stale = stale;
    status_.received_total = totals.received;
    status_.accepted_total = totals.accepted;
    status_.rejected_total = totals.rejected;
    status_.seq_missing_total = totals.seq_missing;
    status_.poses_published_total = totals.poses_published;
  }

  static dds::DeviceStatus DeviceStatusOf(const DeviceKey& key, const DeviceSlot& slot,
                                          const DeviceTracker& tracker, std::int64_t now_ns) {
    dds::DeviceStatus d;
    d.device_id = key.view();
    d.stale = tracker.stale();
    d.last_sample_age_s = core::NsToS(now_ns - tracker.last_received_ns());
    d.last_t_ns = tracker.last_t_ns();
    d.samples = slot.counters();
    d.stream = tracker.counters();
    d.poses_published = slot.poses_published;
    return d;
  }

  const config::Config config_;
  const ServiceOptions options_;
  const OutputPolicyConfig policy_config_;

  SampleQueue queue_;
  ImuListener imu_listener_;
  ImuBatchListener batch_listener_;
  MatchLogger pose_matches_{dds::kPoseTopic};
  // After the listeners: destroyed (with every reader) before them.
  std::unique_ptr<dds::Participant> participant_;
  fdds::DataWriter* pose_writer_ = nullptr;
  fdds::DataWriter* bias_writer_ = nullptr;
  fdds::DataWriter* stillness_writer_ = nullptr;
  fdds::DataWriter* status_writer_ = nullptr;
  fdds::DataReader* imu_reader_ = nullptr;
  fdds::DataReader* batch_reader_ = nullptr;

  // Worker-thread state.
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::vector<QueuedSample> pop_buffer_;
  DeviceRegistry registry_;
  std::vector<std::unique_ptr<DeviceSlot>> slots_;  // by DeviceRegistry slot; null when free
  ReleasedTotals released_;
  std::uint64_t publish_errors_ = 0;
  std::int64_t start_ns_ = 0;
  dds::ServiceStatus status_;
  msg::ServiceStatus status_msg_;
};

Service::Service(const config::Config& config, const ServiceOptions& options)
    : impl_(std::make_unique<Impl>(config, options)) {}

Service::~Service() = default;

void Service::Start() { impl_->Start(); }

void Service::Stop() { impl_->Stop(); }

}  // namespace imupos::runtime
