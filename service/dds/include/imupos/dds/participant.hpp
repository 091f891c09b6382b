// RAII around Fast DDS entities. A Participant owns one DomainParticipant with one Publisher and
// one Subscriber; topics, writers and readers made through it are deleted with it
// (delete_contained_entities, then delete_participant). QoS comes from the XML profile file
// loaded by LoadQosProfiles: the participant from the DDS profile it is given (its transports and
// discovery: see kDdsProfile*), each writer and each reader from the profile named in kProfile*.
// Set-up failures throw DdsError; nothing here is used per sample except the entities themselves.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "imupos/dds/security.hpp"

namespace imupos::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Topic names (docs/topics.md describes each).
constexpr const char* kImuTopic = "imupos/imu";
constexpr const char* kImuBatchTopic = "imupos/imu_batch";
constexpr const char* kPoseTopic = "imupos/pose";
constexpr const char* kPoseBatchTopic = "imupos/pose_batch";
constexpr const char* kBiasTopic = "imupos/bias";
constexpr const char* kStillnessTopic = "imupos/stillness";
constexpr const char* kStatusTopic = "imupos/status";
constexpr const char* kCommandTopic = "imupos/command";
constexpr const char* kCommandReplyTopic = "imupos/command_reply";
constexpr const char* kFleetTopic = "imupos/fleet";  // fleet.enabled: the members' heartbeats

// DDS profiles: where a participant's traffic may go. The participant profile of DDS profile
// NAME is kParticipantProfilePrefix + NAME in the loaded XML file; config/imupos_qos.xml ships
// these four (a file of one's own may add more under the same prefix). docs/topics.md says which
// to use where: the network ones for real deployments, the loopback ones for tests, benchmarks
// and a one-machine demo (nothing leaves the host).
constexpr const char* kParticipantProfilePrefix = "imupos_participant_";
// Shared memory between processes of one host, UDPv4 on every interface with multicast
// discovery: Fast DDS's transports, sized for imupos. The default.
constexpr const char* kDdsProfileNetwork = "network";
// UDPv4 only (containers that do not share /dev/shm).
constexpr const char* kDdsProfileNetworkUdp = "network_udp";
// Shared memory, and UDPv4 on 127.0.0.1 only with unicast discovery: no socket on another
// interface, no multicast group joined.
constexpr const char* kDdsProfileLoopback = "loopback";
// UDPv4 on 127.0.0.1 only, no shared memory.
constexpr const char* kDdsProfileLoopbackUdp = "loopback_udp";

// kParticipantProfilePrefix + dds_profile.
std::string ParticipantProfileName(const std::string& dds_profile);

// Writer and reader profile names in config/imupos_qos.xml.
constexpr const char* kProfileImuWriter = "imupos_imu_writer";
constexpr const char* kProfileImuReader = "imupos_imu_reader";
constexpr const char* kProfileImuBatchWriter = "imupos_imu_batch_writer";
constexpr const char* kProfileImuBatchReader = "imupos_imu_batch_reader";
constexpr const char* kProfilePoseWriter = "imupos_pose_writer";
constexpr const char* kProfilePoseReader = "imupos_pose_reader";
constexpr const char* kProfilePoseBatchWriter = "imupos_pose_batch_writer";
constexpr const char* kProfilePoseBatchReader = "imupos_pose_batch_reader";
constexpr const char* kProfileStateWriter = "imupos_state_writer";  // bias, stillness
constexpr const char* kProfileStateReader = "imupos_state_reader";
constexpr const char* kProfileStatusWriter = "imupos_status_writer";
constexpr const char* kProfileStatusReader = "imupos_status_reader";
constexpr const char* kProfileCommandWriter = "imupos_command_writer";  // command and reply
constexpr const char* kProfileCommandReader = "imupos_command_reader";
constexpr const char* kProfileFleetWriter = "imupos_fleet_writer";  // imupos/fleet
constexpr const char* kProfileFleetReader = "imupos_fleet_reader";
// ROS 2 interoperability (ros2.enabled, docs/ros2.md): the service's sensor_msgs/Imu reader
// (BEST_EFFORT: matches BEST_EFFORT and RELIABLE writers), a writer with ROS 2's sensor-data QoS
// for tests and tools, the service's Odometry / PoseStamped writers (ROS 2's default QoS) and a
// reader of them.
constexpr const char* kProfileRos2ImuReader = "imupos_ros2_imu_reader";
constexpr const char* kProfileRos2ImuWriter = "imupos_ros2_imu_writer";
constexpr const char* kProfileRos2OutputWriter = "imupos_ros2_output_writer";
constexpr const char* kProfileRos2OutputReader = "imupos_ros2_output_reader";

// The shipped config/imupos_qos.xml: the source tree's copy when it exists (build-tree runs and
// tests), else the installed one.
std::string DefaultQosFile();

// Loads an XML profile file into Fast DDS (process-wide; loading the same file again is
// harmless). Throws DdsError naming the file when it cannot be read or parsed.
void LoadQosProfiles(const std::string& path);

class Participant {
 public:
  // dds_profile: one of kDdsProfile* (or a profile of one's own file); name: the participant's
  // name in discovery. Throws DdsError when the participant cannot be created (no such profile,
  // no network, ...). security: DDS Security's files (security.hpp), enabled or not; when
  // enabled, a file that is missing, unreadable or does not verify is named in the DdsError
  // before Fast DDS is asked. interfaces: the IPv4 addresses of this host its UDP may use
  // (interfaces.hpp; empty: the profile's own choice); an address the host does not have, or a
  // profile it cannot apply to, is named in the DdsError. listener: told of discovery (remote
  // writers and their partitions) from the participant's creation on, on Fast DDS's threads;
  // it must outlive the participant.
  Participant(int domain_id, const std::string& dds_profile, const std::string& name,
              const SecurityFiles& security = {}, const std::vector<std::string>& interfaces = {},
              eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers the type (once per participant) and creates the topic.
  eprosima::fastdds::dds::Topic* MakeTopic(const std::string& topic_name,
                                           eprosima::fastdds::dds::TopicDataType* type);

  eprosima::fastdds::dds::DataWriter* MakeWriter(
      eprosima::fastdds::dds::Topic* topic, const std::string& profile,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none());
  // The QoS of a writer or reader profile of the loaded file (throws DdsError naming a missing
  // one), for a policy to be set in code: what is set replaces the profile's value of that
  // policy, everything else stays as the file says. Then MakeWriterWithQos.
  eprosima::fastdds::dds::DataWriterQos WriterQos(const std::string& profile) const;
  eprosima::fastdds::dds::DataReaderQos ReaderQos(const std::string& profile) const;
  // profile: only named in the error message. publisher: one of MakePublisher's (default: the
  // participant's own, in no partition).
  eprosima::fastdds::dds::DataWriter* MakeWriterWithQos(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataWriterQos& qos,
      const std::string& profile, eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none(),
      eprosima::fastdds::dds::Publisher* publisher = nullptr);
  // topic: a Topic or a ContentFilteredTopic. subscriber: one of MakeSubscriber's (default: the
  // participant's own, in no partition).
  eprosima::fastdds::dds::DataReader* MakeReader(
      eprosima::fastdds::dds::TopicDescription* topic, const std::string& profile,
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none(),
      eprosima::fastdds::dds::Subscriber* subscriber = nullptr);

  // A publisher or subscriber of its own in these DDS partitions (partitions.hpp), deleted with
  // the participant. Throws DdsError.
  eprosima::fastdds::dds::Publisher* MakePublisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* MakeSubscriber(const std::vector<std::string>& partitions);

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  bool secured_ = false;  // DDS Security on: a writer or reader may be refused by permissions
};

}  // namespace imupos::dds
