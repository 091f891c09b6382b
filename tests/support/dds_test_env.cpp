#include "dds_test_env.hpp"

#include <dirent.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace imupos::testing {

std::string TestDdsProfile() {
  const char* env = std::getenv("IMUPOS_DDS_PROFILE");
  return env != nullptr && *env != '\0' ? env : "loopback";
}

int FirstPortOfDomain(int domain_id) { return 7400 + 250 * domain_id; }

std::vector<std::string> ShmPortFilesOfDomain(int domain_id) {
  std::vector<std::string> out;
  const int first = FirstPortOfDomain(domain_id);
  DIR* dir = opendir("/dev/shm");
  if (dir == nullptr) return out;
  const std::string tag = "fastrtps_port";
  while (dirent* e = readdir(dir)) {
    const std::string name = e->d_name;
    const auto pos = name.find(tag);  // also the "sem." locks
    if (pos == std::string::npos) continue;
    const int port = std::atoi(name.c_str() + pos + tag.size());
    if (port >= first && port < first + 250) out.push_back("/dev/shm/" + name);
  }
  closedir(dir);
  return out;
}

namespace {

// Whether any UDP socket of this network namespace is bound to a port in [first, last].
bool UdpPortInRangeBound(int first, int last) {
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot;
      std::string local;
      fields >> slot >> local;
      const auto colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      const long port = std::strtol(local.c_str() + colon + 1, nullptr, 16);
      if (port >= first && port <= last) return true;
    }
  }
  return false;
}

}  // namespace

bool DomainInUse(int domain_id) {
  const int first = FirstPortOfDomain(domain_id);
  return !ShmPortFilesOfDomain(domain_id).empty() || UdpPortInRangeBound(first, first + 249);
}

int PickFreeDomain() {
  static std::set<int> handed_out;
  static std::mt19937 rng(
      static_cast<unsigned>(getpid()) ^
      static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::uniform_int_distribution<int> pick(20, 230);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const int d = pick(rng);
    if (handed_out.count(d) != 0 || DomainInUse(d)) continue;
    handed_out.insert(d);
    return d;
  }
  return -1;
}

}  // namespace imupos::testing
