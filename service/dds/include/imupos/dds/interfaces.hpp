// Network exposure (docs/security.md, "Network exposure"): the interfaces a participant's UDP
// may use. A list of IPv4 addresses of this host (service.dds_interfaces, the clients'
// --dds-interfaces; parsed by cli::ParseInterfaceAddresses) becomes the interface allow-list
// (interfaceWhiteList) of the UDPv4 transport of the participant's DDS profile. Fast DDS then
// binds its unicast sockets to those addresses only, joins the discovery multicast group on
// their interfaces only and announces only their locators. Shared memory is not touched.
//
// Set in code rather than in the XML profiles: the addresses belong to a deployment (a host, a
// container), not to the QoS file every deployment shares; one list then serves every profile
// without a copy of each per host, and it is checked here, where Fast DDS would silently drop an
// address no interface has (and, when it drops all of them, send nowhere without an error).
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

namespace imupos::dds {

// The IPv4 addresses of this host's interfaces that are up (getifaddrs), in interface order.
std::vector<std::string> HostIpv4Addresses();

// What keeps `addresses` from being applied to the participant QoS of DDS profile
// `dds_profile`, one line each; empty when it can be. host: the host's addresses
// (HostIpv4Addresses()). The rules: every address is one of the host's; the profile has at least
// one UDPv4 transport of its own (userTransports) and none with an allow-list of its own (the
// loopback profiles keep theirs: their discovery is aimed at 127.0.0.1).
std::vector<std::string> CheckInterfaceAllowList(
    const std::vector<std::string>& addresses, const std::string& dds_profile,
    const eprosima::fastdds::dds::DomainParticipantQos& qos, const std::vector<std::string>& host);

// Gives every UDPv4 transport of qos the allow-list `addresses` (nothing when empty). Each
// descriptor is replaced by a copy: the profile's own are shared with every participant made
// from it. Call after CheckInterfaceAllowList found nothing.
void ApplyInterfaceAllowList(const std::vector<std::string>& addresses,
                             eprosima::fastdds::dds::DomainParticipantQos* qos);

}  // namespace imupos::dds
