#include "dds_test_env.hpp"

#include <dirent.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "child_process.hpp"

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

// The orphans among a domain's files (OrphanShmPortFilesOfDomain).
std::vector<std::string> OrphansAmong(const std::vector<std::string>& files) {
  const auto has = [&files](const std::string& path) {
    return std::find(files.begin(), files.end(), path) != files.end();
  };
  const std::string port_prefix = "/dev/shm/fastrtps_port";
  std::vector<std::string> out;
  for (const std::string& f : files) {
    if (f.compare(0, port_prefix.size(), port_prefix) != 0) continue;
    const std::string digits = f.substr(port_prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    if (has(f + "_el")) continue;
    out.push_back(f);
    const std::string mutex = "/dev/shm/sem.fastrtps_port" + digits + "_mutex";
    if (has(mutex)) out.push_back(mutex);
  }
  return out;
}

}  // namespace

std::vector<std::string> OrphanShmPortFilesOfDomain(int domain_id) {
  return OrphansAmong(ShmPortFilesOfDomain(domain_id));
}

bool ShmOfDomainCleanAfterStop(int domain_id, std::chrono::milliseconds bound, std::string* left) {
  const auto owned_left = [domain_id] {
    const std::vector<std::string> files = ShmPortFilesOfDomain(domain_id);
    return files.size() != OrphansAmong(files).size();
  };
  left->clear();
  if (!WaitUntil([&] { return !owned_left(); }, bound)) {
    for (const std::string& f : ShmPortFilesOfDomain(domain_id)) *left += f + " ";
    return false;
  }
  int removed = 0;
  for (const std::string& f : OrphanShmPortFilesOfDomain(domain_id)) {
    if (std::remove(f.c_str()) == 0 && f.find("/sem.") == std::string::npos) ++removed;
  }
  if (removed > 0) {
    std::printf(
        "domain %d: %d orphan shared-memory port(s), re-created by a sender after their "
        "owners left, removed\n",
        domain_id, removed);
  }
  return true;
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
