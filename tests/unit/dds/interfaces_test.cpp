// The interface allow-list of a participant (interfaces.hpp): applied to the UDPv4 transports of
// the shipped network profiles only, on copies of their descriptors, and refused, naming what is
// wrong, for an address this host does not have or a profile it cannot apply to. No DDS traffic.
#include <gtest/gtest.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <algorithm>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <string>
#include <vector>

#include "imupos/dds/interfaces.hpp"
#include "imupos/dds/participant.hpp"

namespace imupos::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::types::ReturnCode_t;

fdds::DomainParticipantQos ParticipantQos(const std::string& dds_profile) {
  LoadQosProfiles(std::string(IMUPOS_SOURCE_DIR) + "/config/imupos_qos.xml");
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                ParticipantProfileName(dds_profile), qos),
            ReturnCode_t::RETCODE_OK);
  return qos;
}

// The allow-lists of qos's UDPv4 transports, one per transport; and whether it has shared memory.
std::vector<std::vector<std::string>> UdpAllowLists(const fdds::DomainParticipantQos& qos) {
  std::vector<std::vector<std::string>> lists;
  for (const auto& d : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(d)) {
      lists.push_back(udp->interfaceWhiteList);
    }
  }
  return lists;
}
bool HasShm(const fdds::DomainParticipantQos& qos) {
  for (const auto& d : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(d)) return true;
  }
  return false;
}

bool Mentions(const std::vector<std::string>& problems, const std::string& text) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& p) { return p.find(text) != std::string::npos; });
}

TEST(InterfaceAllowList, HostAddressesIncludeLoopback) {
  const std::vector<std::string> host = HostIpv4Addresses();
  EXPECT_NE(std::find(host.begin(), host.end(), "127.0.0.1"), host.end());
}

TEST(InterfaceAllowList, NetworkProfilesTakeItOnUdpAndKeepSharedMemory) {
  const std::vector<std::string> host = {"127.0.0.1", "10.1.2.3"};
  const std::vector<std::string> list = {"10.1.2.3", "127.0.0.1"};
  for (const char* name : {kDdsProfileNetwork, kDdsProfileNetworkUdp}) {
    SCOPED_TRACE(name);
    fdds::DomainParticipantQos qos = ParticipantQos(name);
    EXPECT_TRUE(CheckInterfaceAllowList(list, name, qos, host).empty());
    ApplyInterfaceAllowList(list, &qos);
    EXPECT_EQ(UdpAllowLists(qos), std::vector<std::vector<std::string>>{list});
    EXPECT_EQ(HasShm(qos), std::string(name) == kDdsProfileNetwork);
    // The profile itself is unchanged: the next participant made from it starts from scratch.
    EXPECT_EQ(UdpAllowLists(ParticipantQos(name)),
              std::vector<std::vector<std::string>>{std::vector<std::string>{}});
  }
}

TEST(InterfaceAllowList, AnEmptyListChangesNothing) {
  fdds::DomainParticipantQos qos = ParticipantQos(kDdsProfileNetwork);
  EXPECT_TRUE(CheckInterfaceAllowList({}, kDdsProfileNetwork, qos, {}).empty());
  const auto before = qos.transport().user_transports;
  ApplyInterfaceAllowList({}, &qos);
  EXPECT_EQ(qos.transport().user_transports, before);
}

TEST(InterfaceAllowList, AnAddressThisHostDoesNotHaveIsNamedWithTheHostsOwn) {
  const fdds::DomainParticipantQos qos = ParticipantQos(kDdsProfileNetworkUdp);
  const std::vector<std::string> problems = CheckInterfaceAllowList(
      {"127.0.0.1", "10.9.9.9"}, kDdsProfileNetworkUdp, qos, {"127.0.0.1", "192.168.7.2"});
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(Mentions(problems, "10.9.9.9 is not an address of an interface of this host"));
  EXPECT_TRUE(Mentions(problems, "127.0.0.1, 192.168.7.2"));
}

TEST(InterfaceAllowList, LoopbackProfilesKeepTheirOwnAndRefuseAnother) {
  for (const char* name : {kDdsProfileLoopback, kDdsProfileLoopbackUdp}) {
    SCOPED_TRACE(name);
    const std::vector<std::string> problems =
        CheckInterfaceAllowList({"127.0.0.1"}, name, ParticipantQos(name), {"127.0.0.1"});
    EXPECT_TRUE(Mentions(problems, std::string("DDS profile ") + name +
                                       " already restricts its UDPv4 transport to 127.0.0.1"));
  }
}

TEST(InterfaceAllowList, AProfileWithoutAUdpTransportOfItsOwnIsRefused) {
  fdds::DomainParticipantQos qos;  // Fast DDS's defaults: the built-in transports only
  const std::vector<std::string> problems =
      CheckInterfaceAllowList({"127.0.0.1"}, "mine", qos, {"127.0.0.1"});
  EXPECT_TRUE(Mentions(problems, "DDS profile mine has no UDPv4 transport of its own"));
}

TEST(InterfaceAllowList, TheParticipantRefusesAnAddressNotOnThisHostBeforeFastDdsIsAsked) {
  LoadQosProfiles(std::string(IMUPOS_SOURCE_DIR) + "/config/imupos_qos.xml");
  // 192.0.2.0/24 is TEST-NET-1: documentation only; 192.0.2.77 is on no interface here (the
  // check below would otherwise prove nothing).
  const std::vector<std::string> host = HostIpv4Addresses();
  ASSERT_EQ(std::find(host.begin(), host.end(), "192.0.2.77"), host.end());
  try {
    Participant participant(0, kDdsProfileNetworkUdp, "imupos-interfaces-test", {}, {"192.0.2.77"});
    FAIL() << "a participant was made on an address this host does not have";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("DDS interfaces: 192.0.2.77 is not an address of an "
                                         "interface of this host"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace imupos::dds
