#include "proc.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

namespace imupos::bench {

std::vector<std::string> UnmappedFastDdsShmFiles() {
  std::set<std::string> mapped;
  if (DIR* proc = opendir("/proc")) {
    while (dirent* e = readdir(proc)) {
      if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
      std::ifstream maps(std::string("/proc/") + e->d_name + "/maps");
      std::string line;
      while (std::getline(maps, line)) {
        const auto pos = line.find("/dev/shm/");
        if (pos != std::string::npos) mapped.insert(line.substr(pos));
      }
    }
    closedir(proc);
  }
  std::vector<std::string> out;
  if (DIR* dir = opendir("/dev/shm")) {
    while (dirent* e = readdir(dir)) {
      const std::string name = e->d_name;
      // Segments and port queues; their _el lock files and sem. mutexes go with them.
      if (name.rfind("fastrtps_", 0) != 0 || name.size() < 3 ||
          name.compare(name.size() - 3, 3, "_el") == 0) {
        continue;
      }
      const std::string path = "/dev/shm/" + name;
      if (mapped.count(path) == 0) out.push_back(path);
    }
    closedir(dir);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t NewUnmappedShmFiles(const std::vector<std::string>& before) {
  const auto after = UnmappedFastDdsShmFiles();
  std::vector<std::string> added;
  std::set_difference(after.begin(), after.end(), before.begin(), before.end(),
                      std::back_inserter(added));
  for (const auto& f : added) std::fprintf(stderr, "left in /dev/shm: %s\n", f.c_str());
  return added.size();
}

double ProcCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1.0;
  // The command name (field 2) may hold spaces: fields are counted after its closing ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return -1.0;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double ProcRssBytes(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) {
      return std::atof(line.c_str() + 6) * 1024.0;  // kB
    }
  }
  return -1.0;
}

int OnlineCpus() { return static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)); }

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

double LoadAverage1() {
  double load = -1.0;
  if (getloadavg(&load, 1) != 1) return -1.0;
  return load;
}

std::int64_t SteadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace imupos::bench
