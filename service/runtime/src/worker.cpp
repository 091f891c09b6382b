#include "worker.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/core/status/BaseStatus.hpp>
#include <fastdds/dds/core/status/SampleRejectedStatus.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <string>

#include "clock.hpp"
#include "imupos/core/estimator.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/guarded_type.hpp"
#include "imupos/dds/ros2_convert.hpp"
#include "imupos/runtime/log.hpp"

namespace imupos::runtime {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using SteadyClock = std::chrono::steady_clock;

namespace {

// How often the worker looks for stale and releasable devices when no sample wakes it.
constexpr std::chrono::milliseconds kHousekeepingPeriod{50};
// Entries the worker moves out of the queue per lock.
constexpr std::size_t kPopBatch = 256;

DeviceRegistryConfig RegistryConfigOf(const config::ServiceConfig& service) {
  DeviceRegistryConfig registry;
  registry.max_devices = static_cast<std::size_t>(service.max_devices);
  registry.stale_after_ns = core::SToNs(service.stale_after_s);
  registry.release_after_ns = core::SToNs(service.release_after_s);
  registry.writer_takeover_ns = core::SToNs(service.writer_takeover_s);
  return registry;
}

// The estimator's settings with every other section at its default: what a saved state depends
// on.
config::Config EstimatorOnly(const core::EstimatorConfig& estimator) {
  config::Config config;
  config.estimator = estimator;
  return config;
}

}  // namespace

// What the worker keeps about one device besides its DeviceTracker.
struct Worker::Slot {
  Slot(const DeviceKey& device, const core::EstimatorConfig& estimator_config,
       const OutputPolicyConfig& policy_config)
      : estimator(estimator_config), policy(policy_config) {
    pose_msg.device_id(device.c_str());
    pose_batch_msg.device_id(device.c_str());
    bias_msg.device_id(device.c_str());
    stillness_msg.device_id(device.c_str());
  }

  // Over every estimator the device had (resets included).
  core::SampleCounters counters() const {
    core::SampleCounters total = base_counters;
    total += estimator.counters();
    return total;
  }

  core::DeviceEstimator estimator;
  OutputPolicy policy;
  core::SampleCounters base_counters;  // of estimator runs before the last reset
  std::uint64_t poses_published = 0;
  std::uint64_t last_seq = 0;      // of the last reading stepped
  bool unsaved = false;            // stepped since the state was last offered to the saver
  std::int64_t next_offer_ns = 0;  // service clock: the state is offered at most this often
  bool restored = false;           // resumed from a saved state
  bool outage_pending = false;     // ... and its first reading since not seen yet
  std::uint64_t restored_last_seq = 0;
  std::uint64_t outage_readings = 0;
  bool warned_threshold_raised = false;  // the stillness limit below the noise was logged

  // Preallocated output messages: device_id set once.
  msg::Pose pose_msg;
  msg::PoseBatch pose_batch_msg;  // its poses reserved for service.pose_batch_max
  msg::Bias bias_msg;
  msg::Stillness stillness_msg;

  // The device's ROS 2 outputs (ros2.devices), frame ids set once; null for other devices.
  struct Ros2 {
    const WorkerEntities::Ros2Output* output = nullptr;
    nav_msgs::msg::Odometry odom_msg;
    geometry_msgs::msg::PoseStamped pose_msg;
  };
  std::unique_ptr<Ros2> ros2;
};

Worker::Worker(const config::Config& config, const ServiceOptions& options, SampleQueue* queue,
               const WorkerEntities& entities, StateSaver* saver, CommandQueue* commands,
               MetricsExporter* metrics, const FleetShare* fleet)
    : config_(config),
      policy_config_(
          MakeOutputPolicyConfig(config.service.pose_rate_hz, config.service.status_period_s)),
      status_period_ns_(core::SToNs(config.service.status_period_s)),
      liveliness_period_(
          std::chrono::nanoseconds(core::SToNs(config.service.liveliness_lease_s / 4))),
      queue_(queue),
      entities_(entities),
      start_ns_(SteadyNs()),
      pop_buffer_(kPopBatch),
      spin_(std::chrono::microseconds(config.service.worker_spin_us)),
      pose_single_(config.service.pose_output != "pose_batch"),
      pose_batch_max_(static_cast<std::size_t>(std::max(1, config.service.pose_batch_max))),
      registry_(RegistryConfigOf(config.service)),
      slots_(registry_.max_devices()),
      saver_(saver),
      commands_(commands),
      state_period_ns_(core::SToNs(config.service.state_save_period_s)),
      config_fingerprint_(EstimatorFingerprint(config::ToYaml(EstimatorOnly(config.estimator)))),
      health_(config.health),
      metrics_(metrics),
      timing_(start_ns_),
      fleet_(fleet) {
  status_.service_id = options.service_id;
  status_.timing.write_max_topic.reserve(31);  // the longest topic name the message holds
  reply_msg_.service_id(options.service_id.substr(0, 31));
  status_.devices.reserve(std::min(registry_.max_devices(), dds::kMaxStatusDevices));
  // A slot is listed again when its batch filled and got a pose in the same pass: at most one
  // extra entry per reading popped.
  pose_batched_.reserve(registry_.max_devices() + kPopBatch + 1);
}

Worker::~Worker() = default;

void Worker::Run(const std::atomic<bool>& stop) {
  // Named, so that tools (top -H, the tests' allocation probe) can tell it from Fast DDS's.
  pthread_setname_np(pthread_self(), "imupos-worker");
  std::unique_lock<std::mutex> pass(pass_mutex_);
  PublishStatus(SteadyNs());
  auto next_housekeeping = SteadyClock::now();
  auto next_liveliness = SteadyClock::now();
  std::int64_t next_status_ns = SteadyNs() + status_period_ns_;
  if (config_.service.step_on_receive) {
    receive_open_ = true;
    queue_->SetReceiveStepper(this);
  }
  while (!stop.load()) {
    // The wait is outside the pass: a receive thread may step readings meanwhile (TryStep).
    pass.unlock();
    const std::size_t n =
        queue_->PopUntil(&pop_buffer_, std::min(next_housekeeping, next_liveliness), spin_);
    pass.lock();
    pop_ns_ = SteadyNs();
    for (std::size_t i = 0; i < n; ++i) Process(pop_buffer_[i]);
    queue_->Finished(n);
    if (commands_ != nullptr && commands_->pending()) HandleCommands();
    FlushPoseBatches();
    // After the flush: a reading's outputs are written once its batch went out.
    if (metrics_ != nullptr && n > 0) ObserveLatency(pop_buffer_.data(), n);
    health_.MaybeBeat(BoottimeNs());
    const auto now = SteadyClock::now();
    if (now >= next_liveliness) {
      AssertLiveliness();
      next_liveliness = now + liveliness_period_;
    }
    if (now >= next_housekeeping) {
      const std::int64_t now_ns = SteadyNs();
      Housekeeping(now_ns);
      if (now_ns >= next_status_ns) {
        PublishStatus(now_ns);
        next_status_ns = now_ns + status_period_ns_;
      }
      next_housekeeping = now + kHousekeepingPeriod;
    }
    // The whole pass, from the pop to the next: what the readings queued behind it waited.
    timing_.ObservePass(SteadyNs() - pop_ns_);
  }
  // From here on every reading goes through the queue (a receive thread that loaded the stepper
  // before this finds receive_open_ false).
  receive_open_ = false;
  queue_->SetReceiveStepper(nullptr);
  Drain();
  if (saver_ != nullptr) {  // every device's last state, whatever the period
    const std::int64_t now_ns = SteadyNs();
    registry_.ForEach([&](const DeviceKey& key, std::size_t slot, const DeviceTracker&) {
      if (slots_[slot]->unsaved) OfferState(slot, key, *slots_[slot], now_ns);
    });
  }
  PublishStatus(SteadyNs());
}

bool Worker::TryStep(const QueuedSample* entries, std::size_t count) {
  // The worker's pass holds the mutex: try, never wait (a receive thread must not stall).
  std::unique_lock<std::mutex> pass(pass_mutex_, std::try_to_lock);
  if (!pass.owns_lock() || !receive_open_) return false;
  // A new device is the worker's to create (its estimator, a saved state read from disk): not on
  // a receive thread.
  for (std::size_t i = 0; i < count; ++i) {
    if (!entries[i].writer_gone && registry_.Find(entries[i].device) == nullptr) return false;
  }
  if (!queue_->Quiet()) return false;
  pop_ns_ = SteadyNs();
  for (std::size_t i = 0; i < count; ++i) Process(entries[i]);
  FlushPoseBatches();
  if (metrics_ != nullptr) ObserveLatency(entries, count);
  stepped_on_receive_ += count;
  timing_.ObservePass(SteadyNs() - pop_ns_);
  return true;
}

// What was queued when the stop came is still processed (once: publishers may go on).
void Worker::Drain() {
  for (std::size_t round = 0; round * kPopBatch < queue_->capacity(); ++round) {
    const std::size_t n = queue_->PopUntil(&pop_buffer_, SteadyClock::now());
    pop_ns_ = SteadyNs();
    for (std::size_t i = 0; i < n; ++i) Process(pop_buffer_[i]);
    queue_->Finished(n);
    FlushPoseBatches();
    if (n < kPopBatch) break;
  }
}

// The per-sample path: no allocation once the device exists, no logging but for rare events.
void Worker::Process(const QueuedSample& entry) {
  if (entry.writer_gone) {
    registry_.WriterGone(entry.writer);
    return;
  }
  if (entry.drops_only) {  // the queue's drops of a device that sent nothing since
    std::size_t slot = 0;
    if (DeviceTracker* tracker = registry_.Find(entry.device, &slot)) {
      // The estimator is told now: the next reading's sequence number follows the drops'.
      const std::uint64_t missing =
          tracker->OnQueueDropsThrough(entry.writer, entry.seq, entry.dropped_before);
      if (missing > 0) slots_[slot]->estimator.NoteLostReadings(missing);
    }
    return;
  }
  // A reading queued before its bucket went to another member of the fleet: not served here.
  if (fleet_ != nullptr && !fleet_->Serves(entry.device)) return;
  const Admitted admitted = Admit(entry.device, entry.received_ns);
  if (admitted.tracker == nullptr) return;
  Slot& slot = *slots_[admitted.slot];
  admitted.tracker->OnQueueDrops(entry.dropped_before);
  if (!Track(*admitted.tracker, slot, entry)) return;
  if (slot.outage_pending) CountOutage(entry.device, slot, entry.seq);
  const std::int64_t step_begin_ns = SteadyNs();
  const core::StepResult result = slot.estimator.Step(entry.sample);
  const std::int64_t step_end_ns = SteadyNs();
  slot.last_seq = entry.seq;
  if (result.accepted()) {
    admitted.tracker->OnAccepted(entry.sample.t_ns);
    slot.unsaved = true;
    if (saver_ != nullptr && entry.received_ns >= slot.next_offer_ns) {
      OfferState(admitted.slot, entry.device, slot, entry.received_ns);
    }
  }
  if (!slot.warned_threshold_raised) WarnOfRaisedThreshold(entry.device, slot);
  Publish(admitted.slot, slot, entry, result);
  timing_.ObserveReading(entry.transit_ns, pop_ns_ - entry.received_ns, step_end_ns - step_begin_ns,
                         SteadyNs() - step_end_ns);
}

// Once per device, when its measured noise first shows that the configured stillness limit is
// below what this sensor can resolve (stillness.raise_a_dot_max_to_noise raised it).
void Worker::WarnOfRaisedThreshold(const DeviceKey& key, Slot& slot) {
  const core::StillnessInfo& still = slot.estimator.stillness();
  if (!still.threshold_raised) return;
  slot.warned_threshold_raised = true;
  Log(LogLevel::kWarn,
      "device %s: stillness.a_dot_max_m_s2 = %g m/s^2 is below the noise of this sensor's step "
      "difference at stillness.step_s %g s: the paper detector uses its 99th percentile, %.3g "
      "m/s^2, from the noise of the first rest (stillness.raise_a_dot_max_to_noise)",
      key.c_str(), config_.estimator.stillness.a_dot_max_m_s2, config_.estimator.stillness.step_s,
      still.threshold);
}

Admitted Worker::Admit(const DeviceKey& key, std::int64_t now_ns) {
  const Admitted admitted = registry_.Admit(key, now_ns);
  if (admitted.evicted) Release(admitted.evicted_event);
  if (admitted.admission == Admission::kCreated) {
    slots_[admitted.slot] = std::make_unique<Slot>(key, config_.estimator, policy_config_);
    if (entities_.pose_batch != nullptr) {
      slots_[admitted.slot]->pose_batch_msg.poses().reserve(pose_batch_max_);
    }
    for (const WorkerEntities::Ros2Output& output : entities_.ros2_outputs) {
      if (!(output.device == key)) continue;
      auto ros2 = std::make_unique<Slot::Ros2>();
      ros2->output = &output;
      ros2->odom_msg.header().frame_id(output.frame_id);
      ros2->odom_msg.child_frame_id(output.child_frame_id);
      ros2->pose_msg.header().frame_id(output.frame_id);
      slots_[admitted.slot]->ros2 = std::move(ros2);
    }
    const bool adopted = fleet_ != nullptr && fleet_->Adopted(key);
    if (adopted) ++fleet_devices_adopted_;
    Log(LogLevel::kInfo, "device %s: first sample, estimator created (%zu devices)%s", key.c_str(),
        registry_.size(), adopted ? ", taken over from a fleet member" : "");
    if (saver_ != nullptr) Restore(key, *slots_[admitted.slot]);
  } else if (admitted.admission == Admission::kRefusedFirst) {
    Log(LogLevel::kWarn, "device %s refused: %d devices already held (service.max_devices)",
        key.c_str(), config_.service.max_devices);
  }
  return admitted;
}

bool Worker::Track(DeviceTracker& tracker, Slot& slot, const QueuedSample& entry) {
  const ArrivalVerdict verdict =
      tracker.OnReading(entry.writer, entry.seq, entry.sample.t_ns, entry.received_ns);
  const char* id = entry.device.c_str();
  if (verdict.foreign) {
    // Logged at the first refused reading and then at every 10000th: a flood cannot flood the log.
    const std::uint64_t n = tracker.counters().foreign_readings;
    if (n % 10000 == 1) {
      Log(LogLevel::kWarn,
          "device %s: readings of a second writer refused while its owner sends (%llu so far; "
          "service.writer_takeover_s)",
          id, static_cast<unsigned long long>(n));
    }
    return false;
  }
  if (verdict.back_from_stale) Log(LogLevel::kInfo, "device %s: samples again", id);
  if (verdict.reset) {
    ResetDevice(entry.device, slot, "new writer with its clock restarted");
  } else if (verdict.writer_changed) {
    Log(LogLevel::kWarn, "device %s: new writer (publisher restarted?): sequence restarts", id);
  }
  if (verdict.missing > 0) {
    slot.estimator.NoteLostReadings(verdict.missing);
    Log(LogLevel::kDebug, "device %s: %llu samples missing before seq %llu", id,
        static_cast<unsigned long long>(verdict.missing),
        static_cast<unsigned long long>(entry.seq));
  }
  return true;
}

void Worker::Publish(std::size_t slot_index, Slot& slot, const QueuedSample& entry,
                     const core::StepResult& result) {
  const OutputDecision out = slot.policy.Decide(result, entry.sample.t_ns);
  if (out.pose) {
    EmitPose(slot_index, slot, entry.seq);
    if (slot.ros2) PublishRos2(slot);
  }
  if (out.bias) {
    dds::ToMsg(slot.estimator.bias(), entry.seq, entry.sample.t_ns, &slot.bias_msg);
    Write(entities_.bias, &slot.bias_msg);
  }
  if (out.stillness) {
    dds::ToMsg(slot.estimator.stillness(), entry.seq, entry.sample.t_ns, &slot.stillness_msg);
    Write(entities_.stillness, &slot.stillness_msg);
  }
}

void Worker::EmitPose(std::size_t slot_index, Slot& slot, std::uint64_t seq) {
  ++slot.poses_published;
  dds::ToMsg(slot.estimator.pose(), seq, &slot.pose_msg);  // converted once, for either topic
  if (pose_single_) Write(entities_.pose, &slot.pose_msg);
  if (entities_.pose_batch == nullptr) return;
  auto& poses = slot.pose_batch_msg.poses();
  if (poses.empty()) pose_batched_.push_back(slot_index);
  poses.push_back(slot.pose_msg);  // within the reserved capacity: no allocation
  if (poses.size() >= pose_batch_max_) FlushPoseBatch(slot);
}

void Worker::FlushPoseBatch(Slot& slot) {
  if (slot.pose_batch_msg.poses().empty()) return;
  Write(entities_.pose_batch, &slot.pose_batch_msg);
  slot.pose_batch_msg.poses().clear();  // keeps its capacity
}

void Worker::FlushPoseBatches() {
  for (const std::size_t index : pose_batched_) {
    if (slots_[index]) FlushPoseBatch(*slots_[index]);
  }
  pose_batched_.clear();
}

void Worker::ResetDevice(const DeviceKey& key, Slot& slot, const char* why) {
  slot.base_counters += slot.estimator.counters();
  slot.estimator.Reset();
  slot.policy.Reset();
  Log(LogLevel::kWarn, "device %s: %s: estimator reset", key.c_str(), why);
}

void Worker::HandleCommands() {
  commands_->TakeAll(&command_buffer_);
  for (const QueuedCommand& command : command_buffer_) {
    const char* refused = Apply(command);
    const char* kind = dds::ToString(command.request.kind);
    if (refused == nullptr) {
      Log(LogLevel::kInfo, "device %s: command %s (id %llu) done", command.device.c_str(), kind,
          static_cast<unsigned long long>(command.request.id));
    } else {
      Log(LogLevel::kWarn, "device %s: command %s (id %llu) refused: %s", command.device.c_str(),
          kind, static_cast<unsigned long long>(command.request.id), refused);
    }
    if (entities_.command_reply == nullptr) continue;
    reply_msg_.device_id(command.device.c_str());
    reply_msg_.command_id(command.request.id);
    reply_msg_.accepted(refused == nullptr);
    reply_msg_.reason(refused == nullptr ? "" : refused);
    Write(entities_.command_reply, &reply_msg_);
  }
}

const char* Worker::Apply(const QueuedCommand& command) {
  const dds::CommandRequest& r = command.request;
  if (r.kind == dds::CommandKind::kUnknown) return "unknown command kind (a newer client?)";
  std::size_t index = 0;
  if (!registry_.FindSlot(command.device, &index)) {
    return "unknown device: no reading from it yet, or released";
  }
  Slot& slot = *slots_[index];
  const DeviceTracker* tracker = registry_.Find(command.device);
  const std::int64_t t_ns = tracker != nullptr ? tracker->last_t_ns() : 0;
  switch (r.kind) {
    case dds::CommandKind::kRecenter: {
      if (const char* why = slot.estimator.Recenter()) return why;
      // The recentred pose at once (the next reading's follows).
      EmitPose(index, slot, slot.last_seq);
      return nullptr;
    }
    case dds::CommandKind::kReset:
      ResetDevice(command.device, slot, "reset by command");
      return nullptr;
    case dds::CommandKind::kFreezeBias:
    case dds::CommandKind::kUnfreezeBias:
      slot.estimator.FreezeBias(r.kind == dds::CommandKind::kFreezeBias);
      break;
    case dds::CommandKind::kSeedGyroBias:
      if (const char* why =
              slot.estimator.SeedGyroBias(r.gyro_bias_body_rad_s, r.gyro_bias_sigma_rad_s)) {
        return why;
      }
      break;
    case dds::CommandKind::kUnknown:
      break;
  }
  // Freeze, unfreeze and seed show on the bias topic at once.
  dds::ToMsg(slot.estimator.bias(), slot.last_seq, t_ns, &slot.bias_msg);
  Write(entities_.bias, &slot.bias_msg);
  return nullptr;
}

// ROS 2 has no "not valid" in Odometry or PoseStamped: a pose before the device's first rest
// (all zero, covariance zero) would read as exact. Only valid poses go out there.
void Worker::PublishRos2(Slot& slot) {
  const core::PoseEstimate& pose = slot.estimator.pose();
  if (!pose.valid) return;
  Slot::Ros2& ros2 = *slot.ros2;
  dds::ToMsg(pose, config_.ros2.angular_rate_var_rad2_s2, &ros2.odom_msg);
  Write(ros2.output->odom, &ros2.odom_msg);
  dds::ToMsg(pose, &ros2.pose_msg);
  Write(ros2.output->pose, &ros2.pose_msg);
}

bool Worker::Write(fdds::DataWriter* writer, void* sample) {
  const std::int64_t begin_ns = SteadyNs();
  const ReturnCode_t rc = writer->write(sample, fdds::HANDLE_NIL);
  timing_.ObserveWrite(SteadyNs() - begin_ns, writer->get_topic()->get_name().c_str());
  if (rc == ReturnCode_t::RETCODE_OK) return true;
  if (publish_errors_++ == 0) {
    Log(LogLevel::kError,
        "write on %s failed with DDS return code %u (counted in publish_errors; logged once)",
        writer->get_topic()->get_name().c_str(), static_cast<unsigned>(rc()));
  }
  return false;
}

// One clock reading for the whole batch: each reading's latency ends when the batch is done.
void Worker::ObserveLatency(const QueuedSample* entries, std::size_t n) {
  const std::int64_t done_ns = SteadyNs();
  for (std::size_t i = 0; i < n; ++i) {
    const QueuedSample& entry = entries[i];
    if (entry.writer_gone || entry.drops_only) continue;
    latency_.Observe(done_ns - entry.received_ns);
  }
}

void Worker::Restore(const DeviceKey& key, Slot& slot) {
  DeviceState state;
  std::string error;
  const StateStore::Loaded loaded = saver_->store().Load(key.view(), &state, &error);
  if (loaded == StateStore::Loaded::kNone) return;
  const double age_s = core::NsToS(WallNs() - state.saved_unix_ns);
  if (loaded == StateStore::Loaded::kState) {
    if (state.config_fingerprint != config_fingerprint_) {
      error = "it was learned under other estimator settings";
    } else if (age_s > config_.service.state_max_age_s) {
      char text[128];
      std::snprintf(text, sizeof text, "saved %.0f s ago, more than service.state_max_age_s = %g s",
                    age_s, config_.service.state_max_age_s);
      error = text;
    } else if (age_s < -60.0) {
      error = "saved in the future (the wall clock went back)";
    } else if (!slot.estimator.Resume(state.learned)) {
      error = "the estimator refused it";
    }
  }
  if (!error.empty()) {
    ++state_restore_refused_;
    Log(LogLevel::kWarn, "device %s: saved state not used, the device starts over: %s", key.c_str(),
        error.c_str());
    return;
  }
  slot.restored = true;
  slot.outage_pending = true;
  slot.restored_last_seq = state.last_seq;
  ++devices_restored_;
  Log(LogLevel::kInfo,
      "device %s: resumed from its state saved %.1f s ago (up to seq %llu): noise, biases, "
      "heading and position kept; valid again after its first rest",
      key.c_str(), age_s, static_cast<unsigned long long>(state.last_seq));
}

void Worker::OfferState(std::size_t slot_index, const DeviceKey& key, Slot& slot,
                        std::int64_t now_ns) {
  DeviceState state;
  if (!slot.estimator.Learned(&state.learned)) return;  // nothing learned yet
  state.last_seq = slot.last_seq;
  state.config_fingerprint = config_fingerprint_;
  saver_->Offer(slot_index, key, state);
  slot.unsaved = false;
  slot.next_offer_ns = now_ns + state_period_ns_;
}

void Worker::CountOutage(const DeviceKey& key, Slot& slot, std::uint64_t seq) {
  slot.outage_pending = false;
  // Modulo 2^64, as the tracker compares seq; a publisher that restarted its sequence (seq at or
  // below the saved one) says nothing about what was missed.
  const std::uint64_t ahead = seq - slot.restored_last_seq;
  if (ahead < 2 || ahead > (std::uint64_t{1} << 62)) return;
  slot.outage_readings = ahead - 1;
  Log(LogLevel::kInfo,
      "device %s: %llu readings between its saved state and this one (sent while the service was "
      "down, or taken after its last save): counted in outage_readings",
      key.c_str(), static_cast<unsigned long long>(slot.outage_readings));
}

// A failure here shows at the readers as the liveliness lost: nothing to count.
void Worker::AssertLiveliness() {
  for (fdds::DataWriter* writer : {entities_.pose, entities_.bias, entities_.stillness}) {
    writer->assert_liveliness();
  }
  if (entities_.pose_batch != nullptr) entities_.pose_batch->assert_liveliness();
}

void Worker::Housekeeping(std::int64_t now_ns) {
  if (fleet_ != nullptr && fleet_->version() != fleet_version_) {
    fleet_version_ = fleet_->version();
    for (const SilenceEvent& event :
         registry_.HandOff([this](const DeviceKey& key) { return fleet_->Serves(key); })) {
      Release(event);
    }
    fleet_->Acknowledge(fleet_version_);
  }
  if (saver_ != nullptr) {  // a device that went quiet: its last readings' state
    registry_.ForEach([&](const DeviceKey& key, std::size_t slot, const DeviceTracker&) {
      Slot& s = *slots_[slot];
      if (s.unsaved && now_ns >= s.next_offer_ns) OfferState(slot, key, s, now_ns);
    });
  }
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
void Worker::Release(const SilenceEvent& event) {
  if (saver_ != nullptr && slots_[event.slot]->unsaved) {
    OfferState(event.slot, event.key, *slots_[event.slot], SteadyNs());
  }
  const std::unique_ptr<Slot> slot = std::move(slots_[event.slot]);
  if (entities_.pose_batch != nullptr) FlushPoseBatch(*slot);  // what it computed goes out
  const core::SampleCounters counters = slot->counters();
  released_.received += counters.received;
  released_.accepted += counters.accepted;
  released_.rejected += counters.rejected_total();
  released_.seq_missing += event.counters.seq_missing;
  released_.poses_published += slot->poses_published;
  if (event.kind == SilenceEvent::Kind::kHandedOff) {
    // Unregistered: an EXCLUSIVE subscriber takes the device's outputs from its new server at
    // once (a writer that only disposed would keep owning them while alive).
    entities_.pose->unregister_instance(&slot->pose_msg, fdds::HANDLE_NIL);
    if (entities_.pose_batch != nullptr) {
      entities_.pose_batch->unregister_instance(&slot->pose_batch_msg, fdds::HANDLE_NIL);
    }
    entities_.bias->unregister_instance(&slot->bias_msg, fdds::HANDLE_NIL);
    entities_.stillness->unregister_instance(&slot->stillness_msg, fdds::HANDLE_NIL);
    Log(LogLevel::kInfo, "device %s: handed off to another fleet member (estimator freed)",
        event.key.c_str());
    return;
  }
  entities_.pose->dispose(&slot->pose_msg, fdds::HANDLE_NIL);
  if (entities_.pose_batch != nullptr) {
    entities_.pose_batch->dispose(&slot->pose_batch_msg, fdds::HANDLE_NIL);
  }
  entities_.bias->dispose(&slot->bias_msg, fdds::HANDLE_NIL);
  entities_.stillness->dispose(&slot->stillness_msg, fdds::HANDLE_NIL);
  if (event.kind == SilenceEvent::Kind::kEvicted) {
    Log(LogLevel::kInfo,
        "device %s: evicted for a new device after %.1f s of silence with fewer than %llu "
        "readings (all service.max_devices slots held)",
        event.key.c_str(), core::NsToS(event.silent_ns),
        static_cast<unsigned long long>(kEstablishedReadings));
  } else {
    Log(LogLevel::kInfo, "device %s: released after %.1f s of silence (estimator freed)",
        event.key.c_str(), config_.service.release_after_s);
  }
}

void Worker::PublishStatus(std::int64_t now_ns) {
  FillServiceCounts(now_ns);
  FillInputReaderCounts();
  FillDevices(now_ns);
  status_.publish_errors = publish_errors_;
  status_.devices_restored = devices_restored_;
  status_.state_restore_refused = state_restore_refused_;
  status_.state_saves = saver_ != nullptr ? saver_->saves() : 0;
  status_.state_save_errors = saver_ != nullptr ? saver_->save_errors() : 0;
  timing_.Close(now_ns, &status_.timing);
  dds::ToMsg(status_, &status_msg_);
  // Ready once the first status is out: the participant is up and the worker turning.
  if (Write(entities_.status, &status_msg_)) health_.MarkReady();
  if (metrics_ != nullptr) metrics_->Offer(status_, latency_);
}

void Worker::FillServiceCounts(std::int64_t now_ns) {
  dds::ServiceStatus& s = status_;
  s.stamp_ns = WallNs();
  s.uptime_s = core::NsToS(now_ns - start_ns_);
  s.max_devices = static_cast<std::uint32_t>(config_.service.max_devices);
  s.devices_active = static_cast<std::uint32_t>(registry_.size());
  s.devices_created = registry_.devices_created();
  s.devices_released = registry_.devices_released();
  s.devices_evicted = registry_.devices_evicted();
  s.devices_refused = registry_.devices_refused();
  s.samples_refused = registry_.samples_refused();
  s.samples_bad_device_id = registry_.samples_bad_device_id();
  s.samples_queue_overflow = queue_->overflow_count();
  s.samples_queue_share_dropped = queue_->share_drops();
  s.messages_malformed = dds::MalformedMessages().load(std::memory_order_relaxed);
  s.queue_capacity = static_cast<std::uint32_t>(queue_->capacity());
  s.queue_high_water = static_cast<std::uint32_t>(queue_->high_water());
  s.samples_stepped_on_receive = stepped_on_receive_;
  if (fleet_ != nullptr) {
    s.fleet_members = fleet_->members();
    s.fleet_buckets_owned = fleet_->owned();
    s.fleet_membership_changes = fleet_->changes();
    s.fleet_devices_adopted = fleet_devices_adopted_;
    s.fleet_devices_handed_off = registry_.devices_handed_off();
  }
}

// Fast DDS's own losses and rejections on the way in (SampleLost, SampleRejected).
void Worker::FillInputReaderCounts() {
  std::uint64_t lost = 0;
  std::uint64_t rejected = 0;
  std::vector<fdds::DataReader*>& readers = input_readers_;
  readers.assign({entities_.imu, entities_.batch});
  readers.insert(readers.end(), entities_.ros2_imu.begin(), entities_.ros2_imu.end());
  for (fdds::DataReader* reader : readers) {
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
  if (entities_.ros2_counts != nullptr) {
    const Ros2InputCounts& c = *entities_.ros2_counts;
    status_.ros2_rejected_bad_stamp = c.bad_stamp.load(std::memory_order_relaxed);
    status_.ros2_rejected_no_gyro = c.no_gyro.load(std::memory_order_relaxed);
    status_.ros2_rejected_no_accel = c.no_accel.load(std::memory_order_relaxed);
  }
  if (entities_.binding_counts != nullptr) {
    const BindingCounts& b = *entities_.binding_counts;
    status_.readings_refused_not_partition = b.not_its_partition.load(std::memory_order_relaxed);
    status_.readings_refused_unknown_writer = b.unknown_writer.load(std::memory_order_relaxed);
    LogBindingRefusals();
  }
}

// An operator sees that a device identity writes ids not its own (or that discovery missed a
// writer), once per status period in which it happened.
void Worker::LogBindingRefusals() {
  const std::uint64_t refused =
      status_.readings_refused_not_partition + status_.readings_refused_unknown_writer;
  if (refused == binding_refusals_logged_) return;
  Log(LogLevel::kWarn,
      "device id binding: %llu readings refused since the last status (in all: %llu whose "
      "device_id their writer's partitions device/<id> do not name, %llu of unknown writers)",
      static_cast<unsigned long long>(refused - binding_refusals_logged_),
      static_cast<unsigned long long>(status_.readings_refused_not_partition),
      static_cast<unsigned long long>(status_.readings_refused_unknown_writer));
  binding_refusals_logged_ = refused;
}

// Every device held (at most the IDL bound, sorted by id) and the totals over every device ever
// seen.
void Worker::FillDevices(std::int64_t now_ns) {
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

dds::DeviceStatus Worker::DeviceStatusOf(const DeviceKey& key, const Slot& slot,
                                         const DeviceTracker& tracker, std::int64_t now_ns) const {
  dds::DeviceStatus d;
  d.device_id = key.view();
  d.stale = tracker.stale();
  d.last_sample_age_s = core::NsToS(now_ns - tracker.last_received_ns());
  d.last_t_ns = tracker.last_t_ns();
  d.samples = slot.counters();
  d.stream = tracker.counters();
  d.poses_published = slot.poses_published;
  d.restored = slot.restored;
  d.outage_readings = slot.outage_readings;
  return d;
}

}  // namespace imupos::runtime
