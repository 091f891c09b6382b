#include "imupos/dds/interfaces.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <algorithm>
#include <memory>

namespace imupos::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

std::vector<std::string> HostIpv4Addresses() {
  std::vector<std::string> addresses;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return addresses;
  for (const ifaddrs* entry = list; entry != nullptr; entry = entry->ifa_next) {
    if (entry->ifa_addr == nullptr || entry->ifa_addr->sa_family != AF_INET) continue;
    if ((entry->ifa_flags & IFF_UP) == 0) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(entry->ifa_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) == nullptr) continue;
    if (std::find(addresses.begin(), addresses.end(), text) == addresses.end()) {
      addresses.emplace_back(text);
    }
  }
  freeifaddrs(list);
  return addresses;
}

namespace {

std::string Joined(const std::vector<std::string>& items) {
  std::string joined;
  for (const std::string& item : items) joined += (joined.empty() ? "" : ", ") + item;
  return joined.empty() ? "none" : joined;
}

}  // namespace

std::vector<std::string> CheckInterfaceAllowList(const std::vector<std::string>& addresses,
                                                 const std::string& dds_profile,
                                                 const fdds::DomainParticipantQos& qos,
                                                 const std::vector<std::string>& host) {
  std::vector<std::string> problems;
  if (addresses.empty()) return problems;
  for (const std::string& address : addresses) {
    if (std::find(host.begin(), host.end(), address) == host.end()) {
      problems.push_back(
          address + " is not an address of an interface of this host (up: " + Joined(host) + ")");
    }
  }
  int udp = 0;
  for (const auto& descriptor : qos.transport().user_transports) {
    const auto* v4 = dynamic_cast<const UDPv4TransportDescriptor*>(descriptor.get());
    if (v4 == nullptr) continue;
    ++udp;
    if (!v4->interfaceWhiteList.empty()) {
      problems.push_back("DDS profile " + dds_profile +
                         " already restricts its UDPv4 transport to " +
                         Joined(v4->interfaceWhiteList) +
                         ": an interface list applies to a profile without one of its own "
                         "(network, network_udp)");
    }
  }
  if (udp == 0) {
    problems.push_back("DDS profile " + dds_profile +
                       " has no UDPv4 transport of its own (userTransports) to restrict");
  }
  return problems;
}

void ApplyInterfaceAllowList(const std::vector<std::string>& addresses,
                             fdds::DomainParticipantQos* qos) {
  if (addresses.empty()) return;
  for (auto& descriptor : qos->transport().user_transports) {
    const auto* v4 = dynamic_cast<const UDPv4TransportDescriptor*>(descriptor.get());
    if (v4 == nullptr) continue;
    auto restricted = std::make_shared<UDPv4TransportDescriptor>(*v4);
    restricted->interfaceWhiteList = addresses;
    descriptor = restricted;
  }
}

}  // namespace imupos::dds
