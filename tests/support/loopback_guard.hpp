// The loopback guard: does a process keep its network traffic on this host? Read from /proc
// only: the process's UDP sockets (its fds matched against /proc/PID/net/udp and udp6, which show
// the process's own network namespace) and the IPv4 multicast groups of its namespace
// (/proc/PID/net/igmp). Used by the guard tests of the DDS tiers (tests/support/CMakeLists.txt)
// and by imupos-loopback-guard, their command-line front end.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace imupos::testing {

// One row of /proc/net/udp or udp6: the local address as text (dotted IPv4, or IPv6 in eight
// hex groups), the port and the socket's inode.
struct UdpSocket {
  std::string address;
  int port = 0;
  bool ipv6 = false;
  unsigned long inode = 0;
};
std::vector<UdpSocket> ParseProcNetUdp(const std::string& text, bool ipv6);

// One membership of /proc/net/igmp: the device and the group (dotted IPv4).
struct MulticastGroup {
  std::string device;
  std::string group;
};
std::vector<MulticastGroup> ParseProcNetIgmp(const std::string& text);
bool operator==(const MulticastGroup& a, const MulticastGroup& b);
bool operator<(const MulticastGroup& a, const MulticastGroup& b);

// 127.0.0.0/8, ::1 and ::ffff:127.0.0.0/104.
bool IsLoopbackAddress(const std::string& address);

// The groups of a membership list that leave the host: on any device but lo, less the local
// network control block 224.0.0.0/24 (all hosts, a snooping bridge's all-snoopers...), which the
// kernel itself joins and which is never forwarded beyond the link.
std::vector<MulticastGroup> OffLoopbackGroups(const std::vector<MulticastGroup>& groups);

// What the guard found about one process.
struct ProcessReport {
  pid_t pid = 0;
  std::string name;                       // /proc/PID/comm
  bool readable = false;                  // the process existed and its fds could be read
  bool own_netns = false;                 // in a network namespace other than the guard's
  bool netns_has_route_off_host = false;  // that namespace has a default route
  bool in_docker_container = false;       // its cgroup is a Docker container's
  std::size_t udp_sockets = 0;
  // "imupos-service (pid 123): UDP socket bound to 0.0.0.0:7400", one per socket off loopback.
  std::vector<std::string> violations;
};

// Inspects one process. A process in a network namespace of its own with no default route (a
// namespace a test made, holding lo and perhaps veth pairs of its own) is contained: its sockets
// cannot reach beyond the namespace, and none is a violation unless strict is set. So is one in a
// Docker container (its own namespace, on a container bridge: the docker-engine tier's compose
// network, made by that test, which checks itself that nothing was routed off the host).
ProcessReport InspectProcess(pid_t pid, bool strict = false);

// The UDP sockets (v4 and v6) a process holds, as its namespace's /proc/PID/net/udp{,6} lists
// them; empty when it cannot be read.
std::vector<UdpSocket> UdpSocketsOf(pid_t pid);

// The IPv4 multicast groups of the network namespace of pid (OffLoopbackGroups applied).
std::vector<MulticastGroup> OffLoopbackGroupsOf(pid_t pid);

// The pids of this host's processes whose name (comm) starts with one of the prefixes.
std::vector<pid_t> ProcessesNamed(const std::vector<std::string>& prefixes);

}  // namespace imupos::testing
