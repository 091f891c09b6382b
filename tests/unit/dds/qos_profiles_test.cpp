// The shipped QoS file: every profile the code names is in it and loads, and each DDS profile's
// participant has the transports and discovery its name promises (the loopback ones can reach
// nothing but 127.0.0.1).
#include <gtest/gtest.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "imupos/dds/participant.hpp"

namespace imupos::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

std::string ShippedFile() { return std::string(IMUPOS_SOURCE_DIR) + "/config/imupos_qos.xml"; }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(QosProfiles, EveryNamedProfileIsShipped) {
  const std::string xml = Read(ShippedFile());
  ASSERT_FALSE(xml.empty());
  for (const char* profile :
       {kProfileImuWriter, kProfileImuReader, kProfileImuBatchWriter, kProfileImuBatchReader,
        kProfilePoseWriter, kProfilePoseReader, kProfileStateWriter, kProfileStateReader,
        kProfileStatusWriter, kProfileStatusReader, kProfileRos2ImuReader, kProfileRos2ImuWriter,
        kProfileRos2OutputWriter, kProfileRos2OutputReader, kProfileFleetWriter,
        kProfileFleetReader}) {
    EXPECT_NE(xml.find(std::string("profile_name=\"") + profile + "\""), std::string::npos)
        << profile;
  }
  for (const char* dds_profile :
       {kDdsProfileNetwork, kDdsProfileNetworkUdp, kDdsProfileLoopback, kDdsProfileLoopbackUdp}) {
    EXPECT_NE(xml.find("profile_name=\"" + ParticipantProfileName(dds_profile) + "\""),
              std::string::npos)
        << dds_profile;
  }
  // The network profile is the one a client loading the file through
  // FASTRTPS_DEFAULT_PROFILES_FILE gets.
  EXPECT_NE(xml.find("profile_name=\"imupos_participant_network\" is_default_profile=\"true\""),
            std::string::npos);
}

TEST(QosProfiles, DefaultFileIsTheShippedOne) { EXPECT_EQ(DefaultQosFile(), ShippedFile()); }

// What a DDS profile's participant QoS says about where its traffic may go.
struct Transports {
  bool shm = false;
  bool udp = false;
  std::vector<std::string> udp_allow_list;  // empty: every interface
  bool builtin = true;                      // Fast DDS's built-in transports added
};

Transports TransportsOf(const fdds::DomainParticipantQos& qos) {
  Transports t;
  t.builtin = qos.transport().use_builtin_transports;
  for (const auto& d : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d)) t.shm = true;
    if (auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) {
      t.udp = true;
      t.udp_allow_list = udp->interfaceWhiteList;
    }
  }
  return t;
}

fdds::DomainParticipantQos ParticipantQos(const std::string& dds_profile) {
  LoadQosProfiles(ShippedFile());
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                ParticipantProfileName(dds_profile), qos),
            ReturnCode_t::RETCODE_OK)
      << dds_profile;
  return qos;
}

TEST(QosProfiles, NetworkProfilesUseEveryInterface) {
  for (const char* name : {kDdsProfileNetwork, kDdsProfileNetworkUdp}) {
    SCOPED_TRACE(name);
    const fdds::DomainParticipantQos qos = ParticipantQos(name);
    const Transports t = TransportsOf(qos);
    EXPECT_FALSE(t.builtin);
    EXPECT_TRUE(t.udp);
    EXPECT_TRUE(t.udp_allow_list.empty());
    EXPECT_EQ(t.shm, std::string(name) == kDdsProfileNetwork);
    // Fast DDS's default discovery: multicast (no locators given).
    EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficUnicastLocatorList.empty());
  }
}

TEST(QosProfiles, LoopbackProfilesReachOnlyThisHost) {
  for (const char* name : {kDdsProfileLoopback, kDdsProfileLoopbackUdp}) {
    SCOPED_TRACE(name);
    const fdds::DomainParticipantQos qos = ParticipantQos(name);
    const Transports t = TransportsOf(qos);
    EXPECT_FALSE(t.builtin) << "the built-in UDPv4 transport would use every interface";
    EXPECT_TRUE(t.udp);
    EXPECT_EQ(t.udp_allow_list, std::vector<std::string>{"127.0.0.1"});
    EXPECT_EQ(t.shm, std::string(name) == kDdsProfileLoopback);
    const auto& builtin = qos.wire_protocol().builtin;
    // A unicast metatraffic locator and no multicast one: Fast DDS then adds no multicast
    // locator, and discovery goes to the initial peers, all on 127.0.0.1.
    EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
    ASSERT_FALSE(builtin.metatrafficUnicastLocatorList.empty());
    for (const auto& l : builtin.metatrafficUnicastLocatorList) {
      EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
    }
    ASSERT_FALSE(builtin.initialPeersList.empty());
    for (const auto& l : builtin.initialPeersList) {
      EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(l), "127.0.0.1");
    }
    EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  }
}

// A fleet member reads every reading of every device (each filters on its side): the fleet
// test's 300 devices in batches of 10 arrive as 300 datagrams per member every 0.2 s, all at
// once, 0.34 MB (more as the kernel counts it). The OS default (212 992 bytes here) holds less
// than one such burst: a receive thread kept off the CPU for a few milliseconds lost the burst's
// last datagrams (the 3-namespace test's devices unserved for seconds). Every UDP socket asks for
// 4 MiB, several bursts; Linux caps the request at net.core.rmem_max.
TEST(QosProfiles, UdpSocketsHoldSeveralBurstsOfAFleetMembersInput) {
  for (const char* name :
       {kDdsProfileNetwork, kDdsProfileNetworkUdp, kDdsProfileLoopback, kDdsProfileLoopbackUdp}) {
    SCOPED_TRACE(name);
    const fdds::DomainParticipantQos qos = ParticipantQos(name);
    bool udp = false;
    for (const auto& d : qos.transport().user_transports) {
      if (auto descriptor = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) {
        udp = true;
        EXPECT_GE(descriptor->receiveBufferSize, 4u * 1024 * 1024);
      }
    }
    EXPECT_TRUE(udp);
  }
}

// A reading lost on the way is resent when the reader answers the writer's heartbeat: at Fast
// DDS's default period (3 s) one lost datagram left its device without readings for 2 to 3 s,
// more than the fleet test's 1.5 s window (measured there with 0.1 % of the members' datagrams
// dropped on purpose). A heartbeat every tenth of a second bounds the hole near that.
TEST(QosProfiles, ALostReadingIsAskedForAgainWithinATenthOfASecond) {
  namespace xml = eprosima::fastrtps::xmlparser;
  LoadQosProfiles(ShippedFile());
  for (const char* profile : {kProfileImuWriter, kProfileImuBatchWriter}) {
    SCOPED_TRACE(profile);
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(profile, writer),
              xml::XMLP_ret::XML_OK);
    EXPECT_EQ(writer.qos.m_reliability.kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_LE(writer.times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 100000000));
  }
}

// Hot standby: the outputs a second service may also write are EXCLUSIVE on both sides with a
// finite MANUAL_BY_TOPIC lease (AUTOMATIC is kept alive by any live participant in Fast DDS 2.9:
// a killed owner would never be passed over), the readers' lease no shorter than the writers'
// (or they would not match). Status (one instance per service) and the inputs are shared.
TEST(QosProfiles, OwnedOutputsAreExclusiveWithAShortManualLease) {
  namespace xml = eprosima::fastrtps::xmlparser;
  LoadQosProfiles(ShippedFile());
  for (const auto& [writer_profile, reader_profile] :
       {std::pair{kProfilePoseWriter, kProfilePoseReader},
        std::pair{kProfileStateWriter, kProfileStateReader}}) {
    SCOPED_TRACE(writer_profile);
    eprosima::fastrtps::PublisherAttributes writer;
    eprosima::fastrtps::SubscriberAttributes reader;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(writer_profile, writer),
              xml::XMLP_ret::XML_OK);
    ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(reader_profile, reader),
              xml::XMLP_ret::XML_OK);
    EXPECT_EQ(writer.qos.m_ownership.kind, fdds::EXCLUSIVE_OWNERSHIP_QOS);
    EXPECT_EQ(reader.qos.m_ownership.kind, fdds::EXCLUSIVE_OWNERSHIP_QOS);
    EXPECT_EQ(writer.qos.m_liveliness.kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    EXPECT_EQ(reader.qos.m_liveliness.kind, fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS);
    const auto& lease = reader.qos.m_liveliness.lease_duration;
    EXPECT_LE(lease, eprosima::fastrtps::Duration_t(0, 100000000)) << "a failover within 0.1 s";
    EXPECT_LE(writer.qos.m_liveliness.lease_duration, lease);
  }
  for (const char* profile : {kProfileStatusWriter, kProfileImuWriter, kProfileImuBatchWriter}) {
    eprosima::fastrtps::PublisherAttributes writer;
    ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(profile, writer),
              xml::XMLP_ret::XML_OK);
    EXPECT_EQ(writer.qos.m_ownership.kind, fdds::SHARED_OWNERSHIP_QOS) << profile;
  }
  for (const char* profile : {kProfileStatusReader, kProfileImuReader, kProfileImuBatchReader}) {
    eprosima::fastrtps::SubscriberAttributes reader;
    ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(profile, reader),
              xml::XMLP_ret::XML_OK);
    EXPECT_EQ(reader.qos.m_ownership.kind, fdds::SHARED_OWNERSHIP_QOS) << profile;
  }
}

// ROS 2 nodes: sensor data QoS = BEST_EFFORT, VOLATILE, KEEP_LAST 5; default = RELIABLE,
// VOLATILE, KEEP_LAST 10; ownership SHARED. The service's Imu reader must match both, its outputs
// must serve both.
TEST(QosProfiles, Ros2ProfilesMatchWhatRos2NodesUse) {
  namespace xml = eprosima::fastrtps::xmlparser;
  LoadQosProfiles(ShippedFile());
  eprosima::fastrtps::SubscriberAttributes imu_reader;
  ASSERT_EQ(xml::XMLProfileManager::fillSubscriberAttributes(kProfileRos2ImuReader, imu_reader),
            xml::XMLP_ret::XML_OK);
  EXPECT_EQ(imu_reader.qos.m_reliability.kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(imu_reader.qos.m_durability.kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(imu_reader.qos.m_ownership.kind, fdds::SHARED_OWNERSHIP_QOS);
  eprosima::fastrtps::PublisherAttributes imu_writer;
  ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(kProfileRos2ImuWriter, imu_writer),
            xml::XMLP_ret::XML_OK);
  EXPECT_EQ(imu_writer.qos.m_reliability.kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(imu_writer.topic.historyQos.depth, 5);
  eprosima::fastrtps::PublisherAttributes out;
  ASSERT_EQ(xml::XMLProfileManager::fillPublisherAttributes(kProfileRos2OutputWriter, out),
            xml::XMLP_ret::XML_OK);
  EXPECT_EQ(out.qos.m_reliability.kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(out.qos.m_durability.kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(out.qos.m_ownership.kind, fdds::SHARED_OWNERSHIP_QOS);
  EXPECT_EQ(out.topic.historyQos.kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(out.topic.historyQos.depth, 10);
}

TEST(QosProfiles, AnUnknownDdsProfileIsRefusedByName) {
  LoadQosProfiles(ShippedFile());
  try {
    Participant p(0, "no_such_profile", "test");
    FAIL() << "a participant was made";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("imupos_participant_no_such_profile"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace imupos::dds
