// Shared-memory files that a killed Fast DDS process left behind. Fast DDS's SHM transport keeps
// each port and each segment in /dev/shm with a lock file ("..._el") that its owner holds locked
// for as long as it lives; a killed process (SIGKILL, a crash) leaves them unlocked, and they stay
// until someone removes them (16 of 18 files after a killed service). The service removes such
// zombies at start, as `fastdds shm clean` would: a lock file that nobody holds and that is older
// than min_age_s (a process that is starting locks its files within microseconds of making them),
// with the files it guards.
#pragma once

#include <string>

namespace imupos::dds {

struct ShmCleanResult {
  int ports = 0;     // zombie ports removed (segment, lock and mutex files)
  int segments = 0;  // zombie segments removed (segment and lock files)
  int in_use = 0;    // lock files held by a live process: left alone
};

// Scans dir ("/dev/shm" on Linux) for Fast DDS's port and segment lock files. Never throws; a
// file that cannot be examined is left alone.
ShmCleanResult CleanZombieSharedMemory(const std::string& dir = "/dev/shm", double min_age_s = 5.0);

}  // namespace imupos::dds
