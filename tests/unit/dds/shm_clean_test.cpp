// Shared-memory files of killed Fast DDS processes: removed at service start when nobody holds
// their lock and they are old enough; held or fresh ones, and other files, are left alone.
#include "imupos/dds/shm_clean.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

namespace imupos::dds {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& path, std::time_t age_s) {
  std::ofstream(path) << "x";
  const std::time_t t = std::time(nullptr) - age_s;
  const timespec times[2] = {{t, 0}, {t, 0}};
  utimensat(AT_FDCWD, path.c_str(), times, 0);
}

TEST(ShmClean, RemovesTheFilesOfKilledProcessesAndKeepsLiveAndFreshOnes) {
  const fs::path dir = fs::path(::testing::TempDir()) / "imupos_shm_clean";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A killed process's port (segment, lock, mutex) and segment (segment, lock).
  Touch(dir / "fastrtps_port7411", 60);
  Touch(dir / "fastrtps_port7411_el", 60);
  Touch(dir / "sem.fastrtps_port7411_mutex", 60);
  Touch(dir / "fastrtps_0123456789abcdef", 60);
  Touch(dir / "fastrtps_0123456789abcdef_el", 60);
  // A live process's port: its lock is held.
  Touch(dir / "fastrtps_port7413", 60);
  Touch(dir / "fastrtps_port7413_el", 60);
  const int held = open((dir / "fastrtps_port7413_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(flock(held, LOCK_EX | LOCK_NB), 0);
  // A process starting now: its lock file is a second old and not locked yet.
  Touch(dir / "fastrtps_port7415", 0);
  Touch(dir / "fastrtps_port7415_el", 0);
  // Not Fast DDS's.
  Touch(dir / "other_el", 60);

  const ShmCleanResult r = CleanZombieSharedMemory(dir.string(), 5.0);
  EXPECT_EQ(r.ports, 1);
  EXPECT_EQ(r.segments, 1);
  EXPECT_EQ(r.in_use, 2);
  for (const char* gone :
       {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
        "fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  }
  for (const char* kept : {"fastrtps_port7413", "fastrtps_port7413_el", "fastrtps_port7415",
                           "fastrtps_port7415_el", "other_el"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }
  close(held);
  fs::remove_all(dir);
}

TEST(ShmClean, AMissingDirectoryIsNothingToClean) {
  const ShmCleanResult r = CleanZombieSharedMemory("/nonexistent/imupos", 5.0);
  EXPECT_EQ(r.ports + r.segments + r.in_use, 0);
}

}  // namespace
}  // namespace imupos::dds
