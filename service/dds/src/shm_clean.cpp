#include "imupos/dds/shm_clean.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <ctime>
#include <vector>

namespace imupos::dds {
namespace {

constexpr char kLockSuffix[] = "_el";
constexpr std::size_t kLockSuffixLength = 3;

bool EndsWithLockSuffix(const std::string& name) {
  return name.size() > kLockSuffixLength &&
         name.compare(name.size() - kLockSuffixLength, kLockSuffixLength, kLockSuffix) == 0;
}

// "fastrtps_port7411_el": a port; "fastrtps_<16 letters or digits>_el": a segment.
enum class Kind { kNone, kPort, kSegment };

Kind KindOf(const std::string& name) {
  static const std::string kPrefix = "fastrtps_";
  if (name.compare(0, kPrefix.size(), kPrefix) != 0 || !EndsWithLockSuffix(name)) {
    return Kind::kNone;
  }
  const std::string middle =
      name.substr(kPrefix.size(), name.size() - kPrefix.size() - kLockSuffixLength);
  if (middle.compare(0, 4, "port") == 0) {
    const std::string digits = middle.substr(4);
    if (digits.empty() || digits.size() > 5) return Kind::kNone;
    for (char c : digits) {
      if (!std::isdigit(static_cast<unsigned char>(c))) return Kind::kNone;
    }
    return Kind::kPort;
  }
  if (middle.size() != 16) return Kind::kNone;
  for (char c : middle) {
    if (!std::isalnum(static_cast<unsigned char>(c))) return Kind::kNone;
  }
  return Kind::kSegment;
}

// Whether nobody holds the lock file (its owner is gone) and it is older than min_age_s.
bool Abandoned(const std::string& path, double min_age_s) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return false;
  if (std::difftime(std::time(nullptr), st.st_mtime) < min_age_s) return false;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) flock(fd, LOCK_UN);
  close(fd);
  return free;
}

}  // namespace

ShmCleanResult CleanZombieSharedMemory(const std::string& dir, double min_age_s) {
  ShmCleanResult result;
  std::vector<std::string> locks;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      if (KindOf(e->d_name) != Kind::kNone) locks.emplace_back(e->d_name);
    }
    closedir(d);
  }
  for (const std::string& lock : locks) {
    const std::string path = dir + "/" + lock;
    if (!Abandoned(path, min_age_s)) {
      ++result.in_use;
      continue;
    }
    const std::string guarded = lock.substr(0, lock.size() - kLockSuffixLength);
    unlink((dir + "/" + guarded).c_str());
    unlink(path.c_str());
    if (KindOf(lock) == Kind::kPort) {
      unlink((dir + "/sem." + guarded + "_mutex").c_str());
      ++result.ports;
    } else {
      ++result.segments;
    }
  }
  return result;
}

}  // namespace imupos::dds
