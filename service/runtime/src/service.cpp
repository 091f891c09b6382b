#include "imupos/runtime/service.hpp"

#include <atomic>
#include <cstdint>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <sstream>
#include <thread>

#include "fleet.hpp"
#include "imupos/dds/guarded_type.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/dds/partitions.hpp"
#include "imupos/dds/ros2_convert.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/ros2/ros2_msgsPubSubTypes.h"
#include "imupos/runtime/log.hpp"
#include "imupos/runtime/sample_queue.hpp"
#include "imupos/runtime/state_saver.hpp"
#include "listeners.hpp"
#include "metrics.hpp"
#include "worker.hpp"

namespace imupos::runtime {

namespace fdds = eprosima::fastdds::dds;

namespace {

// The security section as the participant takes it.
dds::SecurityFiles SecurityOf(const config::Config& config) {
  const config::SecurityConfig& s = config.security;
  dds::SecurityFiles files;
  files.enabled = s.enabled;
  files.identity_ca = s.identity_ca;
  files.identity_certificate = s.identity_certificate;
  files.private_key = s.private_key;
  files.permissions_ca = s.permissions_ca;
  files.governance = s.governance;
  files.permissions = s.permissions;
  return files;
}

// security.bind_device_ids under DDS Security: readings bound to their writer's partition.
bool BindsDeviceIds(const config::Config& config) {
  return config.security.enabled && config.security.bind_device_ids;
}

}  // namespace

class Service::Impl {
 public:
  Impl(const config::Config& config, const ServiceOptions& options)
      : config_(config),
        service_id_(options.service_id),
        queue_(static_cast<std::size_t>(config.service.queue_capacity),
               static_cast<std::size_t>(config.service.max_devices)),
        imu_listener_(&queue_, Gate()),
        batch_listener_(&queue_, Gate()),
        commands_(kCommandQueueCapacity),
        command_listener_(&commands_, &queue_) {
    participant_ = std::make_unique<dds::Participant>(
        config_.service.domain_id, config_.service.dds_profile, "imupos-service",
        SecurityOf(config_), config::DdsInterfaces(config_.service),
        BindsDeviceIds(config_) ? &writer_discovery_ : nullptr);
    if (config_.security.enabled) {
      Log(LogLevel::kInfo, "DDS Security on: identity %s, permissions %s",
          config_.security.identity_certificate.c_str(), config_.security.permissions.c_str());
    }
    if (BindsDeviceIds(config_)) {
      Log(LogLevel::kInfo,
          "device ids bound to their writers' partitions (security.bind_device_ids): a reading "
          "of a writer in partition %s<id> must carry that id",
          std::string(dds::kDevicePartitionPrefix).c_str());
    }
    if (!config_.service.state_dir.empty()) {
      StateStore store(config_.service.state_dir);
      std::string error;
      if (!store.Prepare(&error)) {
        throw ConfigConflict("service.state_dir = " + config_.service.state_dir +
                             ": must be a directory the service can write: " + error);
      }
      saver_ = std::make_unique<StateSaver>(std::move(store),
                                            static_cast<std::size_t>(config_.service.max_devices),
                                            core::SToNs(config_.service.state_save_period_s));
    }
    const WorkerEntities entities = MakeEntities();
    if (config_.metrics.enabled) {
      try {
        metrics_ = std::make_unique<MetricsExporter>(config_.metrics.listen, &queue_);
      } catch (const std::exception& e) {
        throw ConfigConflict("metrics.listen = " + config_.metrics.listen + ": " + e.what());
      }
      const std::string& listen = config_.metrics.listen;
      Log(LogLevel::kInfo, "metrics: Prometheus endpoint on http://%s:%d/metrics",
          listen.substr(0, listen.rfind(':')).c_str(), metrics_->port());
    }
    worker_ =
        std::make_unique<Worker>(config_, options, &queue_, entities, saver_.get(), &commands_,
                                 metrics_.get(), fleet_ ? &fleet_->share() : nullptr);
  }

  ~Impl() {
    Stop();
    // The readers go before their listeners: delete the participant (and with it every entity)
    // first.
    participant_.reset();
  }

  // The input listeners' gate: the bindings when they are enforced, else none.
  InputGate Gate() {
    return BindsDeviceIds(config_) ? InputGate(&bindings_, &binding_counts_) : InputGate();
  }

  void Start() {
    if (thread_.joinable()) return;
    if (saver_) saver_->Start();
    stop_.store(false);
    thread_ = std::thread([this] { worker_->Run(stop_); });
    if (fleet_) fleet_->Start();
    Log(LogLevel::kInfo, "running on domain %d: max %d devices, queue of %zu samples",
        config_.service.domain_id, config_.service.max_devices, queue_.capacity());
  }

  void Stop() {
    if (!thread_.joinable()) return;
    // A member of a fleet hands its devices over while it still serves them.
    if (fleet_) fleet_->Leave();
    stop_.store(true);
    queue_.Wake();
    thread_.join();
    if (fleet_) fleet_->Stop();
    if (saver_) saver_->Stop();  // after the worker's last offers
  }

 private:
  WorkerEntities MakeEntities() {
    dds::Participant& p = *participant_;
    // The input types drop and count a message that does not deserialize (dds/guarded_type.hpp).
    auto* imu_type = new dds::GuardedImuType();
    auto* batch_type = new dds::GuardedImuBatchType();
    imu_type->CountFailuresInto(imu_listener_.message());
    batch_type->CountFailuresInto(batch_listener_.message());
    fdds::Topic* imu = p.MakeTopic(dds::kImuTopic, imu_type);
    fdds::Topic* batch = p.MakeTopic(dds::kImuBatchTopic, batch_type);
    fdds::Topic* pose = p.MakeTopic(dds::kPoseTopic, new msg::PosePubSubType());
    fdds::Topic* bias = p.MakeTopic(dds::kBiasTopic, new msg::BiasPubSubType());
    fdds::Topic* stillness = p.MakeTopic(dds::kStillnessTopic, new msg::StillnessPubSubType());
    fdds::Topic* status = p.MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType());
    fdds::Topic* command = p.MakeTopic(dds::kCommandTopic, new msg::CommandPubSubType());
    fdds::Topic* reply = p.MakeTopic(dds::kCommandReplyTopic, new msg::CommandReplyPubSubType());

    WorkerEntities e;
    // Pose, bias and stillness are owned (hot standby); status is not: each service its own.
    CheckLivelinessLease(dds::kProfilePoseReader);
    CheckLivelinessLease(dds::kProfileStateReader);
    e.pose =
        p.MakeWriterWithQos(pose, OwnedWriterQos(dds::kProfilePoseWriter), dds::kProfilePoseWriter,
                            &pose_matches_, fdds::StatusMask::publication_matched());
    const fdds::DataWriterQos state_qos = OwnedWriterQos(dds::kProfileStateWriter);
    e.bias = p.MakeWriterWithQos(bias, state_qos, dds::kProfileStateWriter);
    e.stillness = p.MakeWriterWithQos(stillness, state_qos, dds::kProfileStateWriter);
    if (config_.service.pose_output != "pose") {
      CheckLivelinessLease(dds::kProfilePoseBatchReader);
      fdds::Topic* pose_batch = p.MakeTopic(dds::kPoseBatchTopic, new msg::PoseBatchPubSubType());
      e.pose_batch = p.MakeWriterWithQos(pose_batch, OwnedWriterQos(dds::kProfilePoseBatchWriter),
                                         dds::kProfilePoseBatchWriter);
      CheckInstanceLimit(e.pose_batch->get_qos().resource_limits().max_instances,
                         dds::kProfilePoseBatchWriter);
      Log(LogLevel::kInfo, "poses on %s%s, up to %d per message", dds::kPoseBatchTopic,
          config_.service.pose_output == "both" ? " and imupos/pose" : " (imupos/pose silent)",
          config_.service.pose_batch_max);
    }
    LogOwnership(e.pose->get_qos());
    e.status = p.MakeWriter(status, dds::kProfileStatusWriter);
    e.command_reply = p.MakeWriter(reply, dds::kProfileCommandWriter);
    CheckInstanceLimit(e.pose->get_qos().resource_limits().max_instances, dds::kProfilePoseWriter);
    CheckInstanceLimit(e.bias->get_qos().resource_limits().max_instances, dds::kProfileStateWriter);

    // Readers last: samples may arrive as soon as they exist, and the worker is not running yet
    // (they wait in the queue).
    // Data, and writers leaving (a device's owner gone: another writer may take it over).
    const fdds::StatusMask input_mask = fdds::StatusMask::data_available()
                                        << fdds::StatusMask::subscription_matched();
    // fleet.enabled: through the filters of the buckets this member serves (docs/scaling.md).
    fdds::TopicDescription* imu_in = imu;
    fdds::TopicDescription* batch_in = batch;
    if (config_.fleet.enabled) {
      fleet_ = std::make_unique<Fleet>(config_.fleet, service_id_, &p, imu, batch);
      imu_in = fleet_->imu_topic();
      batch_in = fleet_->batch_topic();
    }
    // In no partition and in every device's (dds/partitions.hpp): the clients that write in none
    // and the devices that write in their own.
    fdds::Subscriber* inputs = p.MakeSubscriber(dds::InputPartitions());
    e.imu = p.MakeReader(imu_in, dds::kProfileImuReader, &imu_listener_, input_mask, inputs);
    CheckInstanceLimit(e.imu->get_qos().resource_limits().max_instances, dds::kProfileImuReader);
    e.batch =
        p.MakeReader(batch_in, dds::kProfileImuBatchReader, &batch_listener_, input_mask, inputs);
    CheckInstanceLimit(e.batch->get_qos().resource_limits().max_instances,
                       dds::kProfileImuBatchReader);
    p.MakeReader(command, dds::kProfileCommandReader, &command_listener_,
                 fdds::StatusMask::data_available());
    if (config_.ros2.enabled) MakeRos2Entities(&e);
    if (BindsDeviceIds(config_)) e.binding_counts = &binding_counts_;
    return e;
  }

  // ros2.enabled: per device of ros2.devices a sensor_msgs/Imu reader and Odometry and
  // PoseStamped writers on ROS 2 topic names (docs/ros2.md). Writers first, as above.
  void MakeRos2Entities(WorkerEntities* e) {
    std::string error;
    const std::vector<config::Ros2Device> devices = config::Ros2Devices(config_.ros2, &error);
    if (devices.empty()) {
      throw ConfigConflict("ros2.enabled = true: ros2.devices must name at least one device" +
                           (error.empty() ? std::string() : " (" + error + ")"));
    }
    dds::Participant& p = *participant_;
    const std::string& ns = config_.ros2.ros_namespace;
    std::vector<std::pair<std::string, DeviceKey>> inputs;
    for (const config::Ros2Device& device : devices) {
      WorkerEntities::Ros2Output out;
      out.device = DeviceKey::From(device.device_id);
      const std::string odom_topic = dds::RosOdomTopic(ns, device.device_id);
      const std::string pose_topic = dds::RosPoseTopic(ns, device.device_id);
      out.odom = p.MakeWriter(
          p.MakeTopic(dds::RosTopicToDds(odom_topic), new nav_msgs::msg::OdometryPubSubType()),
          dds::kProfileRos2OutputWriter);
      out.pose = p.MakeWriter(p.MakeTopic(dds::RosTopicToDds(pose_topic),
                                          new geometry_msgs::msg::PoseStampedPubSubType()),
                              dds::kProfileRos2OutputWriter);
      out.frame_id = dds::RosFrameId(config_.ros2.frame_id, device.device_id);
      out.child_frame_id = dds::RosFrameId(config_.ros2.child_frame_id, device.device_id);
      e->ros2_outputs.push_back(out);
      inputs.emplace_back(dds::RosTopicToDds(device.imu_topic), out.device);
      Log(LogLevel::kInfo,
          "ros2: device %s reads %s (sensor_msgs/msg/Imu), writes %s "
          "(nav_msgs/msg/Odometry) and %s (geometry_msgs/msg/PoseStamped), frames %s -> %s",
          device.device_id.c_str(), device.imu_topic.c_str(), odom_topic.c_str(),
          pose_topic.c_str(), out.frame_id.c_str(), out.child_frame_id.c_str());
    }
    ros2_listener_ = std::make_unique<Ros2ImuListener>(&queue_, inputs, &ros2_counts_);
    const fdds::StatusMask input_mask = fdds::StatusMask::data_available()
                                        << fdds::StatusMask::subscription_matched();
    for (const auto& [topic_name, device] : inputs) {
      auto* type = new dds::GuardedRos2ImuType();
      type->CountFailuresInto(ros2_listener_->message());
      fdds::Topic* topic = p.MakeTopic(topic_name, type);
      e->ros2_imu.push_back(
          p.MakeReader(topic, dds::kProfileRos2ImuReader, ros2_listener_.get(), input_mask));
    }
    e->ros2_counts = &ros2_counts_;
  }

  // The profile's QoS with this service's ownership strength and liveliness lease (QoS set here
  // replaces those policies of the profile, nothing else): of several services on the domain,
  // subscribers take each device's outputs from the strongest alive.
  fdds::DataWriterQos OwnedWriterQos(const char* profile) const {
    fdds::DataWriterQos qos = participant_->WriterQos(profile);
    const double lease_s = config_.service.liveliness_lease_s;
    qos.ownership_strength().value = static_cast<std::uint32_t>(config_.service.ownership_strength);
    // MANUAL_BY_TOPIC in the shipped profiles: renewed by every write and by the worker
    // (Worker::AssertLiveliness). The announcement period serves AUTOMATIC, which a QoS file of
    // one's own may ask for; Fast DDS refuses a writer whose lease is not longer than it.
    qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(lease_s);
    qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(lease_s / 4);
    return qos;
  }

  // Fast DDS matches a writer only with readers whose lease is at least the writer's: a longer
  // lease here and no subscriber of the QoS file would receive anything, without a word.
  void CheckLivelinessLease(const char* reader_profile) const {
    fdds::DataReaderQos reader;
    try {
      reader = participant_->ReaderQos(reader_profile);
    } catch (const dds::DdsError&) {
      return;  // a QoS file without the clients' profiles: nothing to hold the lease to
    }
    const eprosima::fastrtps::Duration_t lease(config_.service.liveliness_lease_s);
    const eprosima::fastrtps::Duration_t& asked = reader.liveliness().lease_duration;
    if (asked < lease) {
      std::ostringstream message;
      message << "service.liveliness_lease_s = " << config_.service.liveliness_lease_s
              << ": must not exceed the liveliness lease of "
              << static_cast<double>(asked.seconds) + asked.nanosec * 1e-9 << " s of QoS profile "
              << reader_profile << " (its readers would not match the service's writers)";
      throw ConfigConflict(message.str());
    }
  }

  // Which service the subscribers receive: the strength, and the writers' GUID prefix (the
  // participant's), which a subscriber sees in SampleInfo::publication_handle.
  void LogOwnership(const fdds::DataWriterQos& qos) const {
    std::ostringstream prefix;
    prefix << participant_->get()->guid().guidPrefix;
    const bool exclusive = qos.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
    Log(LogLevel::kInfo,
        "imupos/pose, imupos/bias, imupos/stillness: %s ownership, strength %u, liveliness "
        "lease %g s; writer GUID prefix %s",
        exclusive ? "EXCLUSIVE" : "SHARED", qos.ownership_strength().value,
        config_.service.liveliness_lease_s, prefix.str().c_str());
  }

  // Raising max_instances is what lets more than 10 devices through; refusing devices beyond
  // max_devices needs the reader to see them, so the profile must allow more.
  void CheckInstanceLimit(std::int32_t max_instances, const char* profile) const {
    if (max_instances > 0 && config_.service.max_devices > max_instances) {
      throw ConfigConflict("service.max_devices = " + std::to_string(config_.service.max_devices) +
                           ": must not exceed max_instances = " + std::to_string(max_instances) +
                           " of QoS profile " + profile);
    }
  }

  const config::Config config_;
  const std::string service_id_;
  SampleQueue queue_;
  // security.bind_device_ids: the input writers' partitions from discovery, what the listeners
  // refused by them, and the participant's listener that keeps them (before the listeners and
  // the participant: they outlive both).
  WriterBindings bindings_;
  BindingCounts binding_counts_;
  InputWriterDiscovery writer_discovery_{&bindings_};
  ImuListener imu_listener_;
  ImuBatchListener batch_listener_;
  // Commands wait here for the worker; a flood beyond this is dropped (counted, logged).
  static constexpr std::size_t kCommandQueueCapacity = 256;
  CommandQueue commands_;
  CommandListener command_listener_;
  MatchLogger pose_matches_{dds::kPoseTopic};
  Ros2InputCounts ros2_counts_;
  std::unique_ptr<Ros2ImuListener> ros2_listener_;  // ros2.enabled
  // fleet.enabled. Declared before the participant: its filter factory outlives the filtered
  // topics (the participant, and with it every topic, goes first).
  std::unique_ptr<Fleet> fleet_;
  // After the listeners: destroyed (with every reader) before them.
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<StateSaver> saver_;         // service.state_dir set
  std::unique_ptr<MetricsExporter> metrics_;  // metrics.enabled; destroyed after the worker
  std::unique_ptr<Worker> worker_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

Service::Service(const config::Config& config, const ServiceOptions& options)
    : impl_(std::make_unique<Impl>(config, options)) {}

Service::~Service() = default;

void Service::Start() { impl_->Start(); }

void Service::Stop() { impl_->Stop(); }

}  // namespace imupos::runtime
