#include "loopback_guard.hpp"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

namespace imupos::testing {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The kernel prints a __be32 as the hex of the native integer: its bytes in memory are the
// address's bytes in network order.
bool DecodeWord(const std::string& hex, unsigned char out[4]) {
  if (hex.size() != 8 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    return false;
  }
  const auto word = static_cast<std::uint32_t>(std::strtoul(hex.c_str(), nullptr, 16));
  std::memcpy(out, &word, 4);
  return true;
}

bool DecodeIpv4(const std::string& hex, std::string* text) {
  unsigned char b[4];
  if (!DecodeWord(hex, b)) return false;
  char buf[16];
  std::snprintf(buf, sizeof buf, "%u.%u.%u.%u", b[0], b[1], b[2], b[3]);
  *text = buf;
  return true;
}

bool DecodeIpv6(const std::string& hex, std::string* text) {
  if (hex.size() != 32) return false;
  unsigned char b[16];
  for (int w = 0; w < 4; ++w) {
    if (!DecodeWord(hex.substr(static_cast<std::size_t>(w) * 8, 8), b + 4 * w)) return false;
  }
  std::string out;
  char buf[8];
  for (int g = 0; g < 8; ++g) {
    std::snprintf(buf, sizeof buf, "%s%x", g == 0 ? "" : ":", (b[2 * g] << 8) | b[2 * g + 1]);
    out += buf;
  }
  *text = out;
  return true;
}

std::string NetnsOf(const std::string& proc_dir) {
  char buf[64] = {};
  const ssize_t n = readlink((proc_dir + "/ns/net").c_str(), buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}

// A default route in /proc/PID/net/route (destination 00000000).
bool HasDefaultRoute(const std::string& proc_dir) {
  std::istringstream in(ReadFile(proc_dir + "/net/route"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string device;
    std::string destination;
    fields >> device >> destination;
    if (destination == "00000000") return true;
  }
  return false;
}

// /proc/PID/cgroup names a Docker container: ".../docker/<id>" (cgroupfs driver) or
// ".../docker-<id>.scope" (systemd driver).
bool InDockerContainer(const std::string& proc_dir) {
  const std::string cgroup = ReadFile(proc_dir + "/cgroup");
  return cgroup.find("/docker/") != std::string::npos ||
         cgroup.find("/docker-") != std::string::npos;
}

std::set<unsigned long> SocketInodes(const std::string& proc_dir, bool* readable) {
  std::set<unsigned long> inodes;
  DIR* dir = opendir((proc_dir + "/fd").c_str());
  *readable = dir != nullptr;
  if (dir == nullptr) return inodes;
  while (dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    char target[64] = {};
    const std::string link = proc_dir + "/fd/" + e->d_name;
    const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
    if (n <= 0) continue;
    unsigned long inode = 0;
    if (std::sscanf(target, "socket:[%lu]", &inode) == 1) inodes.insert(inode);
  }
  closedir(dir);
  return inodes;
}

}  // namespace

std::vector<UdpSocket> ParseProcNetUdp(const std::string& text, bool ipv6) {
  std::vector<UdpSocket> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid timeout inode
    std::istringstream fields(line);
    std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout;
    unsigned long inode = 0;
    if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
          timeout >> inode)) {
      continue;
    }
    const auto colon = local.rfind(':');
    if (colon == std::string::npos) continue;
    UdpSocket socket;
    socket.ipv6 = ipv6;
    socket.inode = inode;
    socket.port = static_cast<int>(std::strtol(local.c_str() + colon + 1, nullptr, 16));
    const std::string hex = local.substr(0, colon);
    if (!(ipv6 ? DecodeIpv6(hex, &socket.address) : DecodeIpv4(hex, &socket.address))) continue;
    out.push_back(socket);
  }
  return out;
}

std::vector<MulticastGroup> ParseProcNetIgmp(const std::string& text) {
  // A device line ("1\tlo        :     1      V3"), then one indented line per group
  // ("\t\t\t\t010000E0     1 0:00000000\t\t0").
  std::vector<MulticastGroup> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  std::string device;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] != '\t' && line[0] != ' ') {
      std::istringstream fields(line);
      std::string index;
      fields >> index >> device;
      if (!device.empty() && device.back() == ':') device.pop_back();
      continue;
    }
    std::istringstream fields(line);
    std::string hex;
    fields >> hex;
    MulticastGroup group;
    group.device = device;
    if (!device.empty() && DecodeIpv4(hex, &group.group)) out.push_back(group);
  }
  return out;
}

bool operator==(const MulticastGroup& a, const MulticastGroup& b) {
  return a.device == b.device && a.group == b.group;
}
bool operator<(const MulticastGroup& a, const MulticastGroup& b) {
  return std::tie(a.device, a.group) < std::tie(b.device, b.group);
}

bool IsLoopbackAddress(const std::string& address) {
  if (address.rfind("127.", 0) == 0) return true;
  // IPv6, in the eight-group form ParseProcNetUdp writes: ::1, or ::ffff:127.x.y.z.
  std::vector<std::string> groups;
  std::istringstream in(address);
  for (std::string g; std::getline(in, g, ':');) groups.push_back(g);
  if (groups.size() != 8) return false;
  for (int i = 0; i < 5; ++i) {
    if (groups[static_cast<std::size_t>(i)] != "0") return false;
  }
  if (groups[5] == "0" && groups[6] == "0") return groups[7] == "1";
  return groups[5] == "ffff" && (std::strtoul(groups[6].c_str(), nullptr, 16) >> 8) == 0x7f;
}

std::vector<MulticastGroup> OffLoopbackGroups(const std::vector<MulticastGroup>& groups) {
  std::vector<MulticastGroup> out;
  for (const MulticastGroup& g : groups) {
    // 224.0.0.0/24 is the local network control block (all-hosts, the snooping bridges'
    // 224.0.0.106, ...): joined by the kernel, never forwarded beyond the link, never DDS's.
    if (g.device != "lo" && g.group.rfind("224.0.0.", 0) != 0) out.push_back(g);
  }
  std::sort(out.begin(), out.end());
  return out;
}

ProcessReport InspectProcess(pid_t pid, bool strict) {
  ProcessReport report;
  report.pid = pid;
  const std::string dir = "/proc/" + std::to_string(pid);
  report.name = ReadFile(dir + "/comm");
  if (!report.name.empty() && report.name.back() == '\n') report.name.pop_back();
  const std::set<unsigned long> inodes = SocketInodes(dir, &report.readable);
  if (!report.readable) return report;
  report.own_netns = NetnsOf(dir) != NetnsOf("/proc/self");
  report.netns_has_route_off_host = HasDefaultRoute(dir);
  report.in_docker_container = report.own_netns && InDockerContainer(dir);
  const bool contained = report.own_netns &&
                         (!report.netns_has_route_off_host || report.in_docker_container) &&
                         !strict;
  for (const bool ipv6 : {false, true}) {
    for (const UdpSocket& s :
         ParseProcNetUdp(ReadFile(dir + (ipv6 ? "/net/udp6" : "/net/udp")), ipv6)) {
      if (inodes.count(s.inode) == 0) continue;
      ++report.udp_sockets;
      if (contained || IsLoopbackAddress(s.address)) continue;
      report.violations.push_back(report.name + " (pid " + std::to_string(pid) + "): UDP" +
                                  (ipv6 ? "v6" : "v4") + " socket bound to " + s.address + ":" +
                                  std::to_string(s.port));
    }
  }
  return report;
}

std::vector<UdpSocket> UdpSocketsOf(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  bool readable = false;
  const std::set<unsigned long> inodes = SocketInodes(dir, &readable);
  std::vector<UdpSocket> held;
  for (const bool ipv6 : {false, true}) {
    for (const UdpSocket& s :
         ParseProcNetUdp(ReadFile(dir + (ipv6 ? "/net/udp6" : "/net/udp")), ipv6)) {
      if (inodes.count(s.inode) != 0) held.push_back(s);
    }
  }
  return held;
}

std::vector<MulticastGroup> OffLoopbackGroupsOf(pid_t pid) {
  return OffLoopbackGroups(
      ParseProcNetIgmp(ReadFile("/proc/" + std::to_string(pid) + "/net/igmp")));
}

std::vector<pid_t> ProcessesNamed(const std::vector<std::string>& prefixes) {
  std::vector<pid_t> out;
  DIR* dir = opendir("/proc");
  if (dir == nullptr) return out;
  while (dirent* e = readdir(dir)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (pid <= 0 || *end != '\0') continue;
    std::string name = ReadFile(std::string("/proc/") + e->d_name + "/comm");
    for (const std::string& prefix : prefixes) {
      if (name.rfind(prefix, 0) == 0) {
        out.push_back(static_cast<pid_t>(pid));
        break;
      }
    }
  }
  closedir(dir);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace imupos::testing
