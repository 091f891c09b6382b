// Process helpers for the benchmarks that run imupos-service (or the bare relay) as its own
// process: start and stop children, pick a DDS domain nobody on this host uses, read a process's
// CPU time and resident memory from /proc, and check that no shared-memory files are left.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "dds_test_env.hpp"

namespace imupos::bench {

// Child processes and bounded waits: the tests' own (tests/support).
using Child = testing::ChildProcess;
using testing::WaitUntil;

// The DDS profile and a free domain of a benchmark: the tests' own (tests/support), so that a
// benchmark's traffic stays on this host too.
using testing::PickFreeDomain;
using testing::TestDdsProfile;
// Fast DDS shared-memory port files of a domain (tests/support's ShmPortFilesOfDomain).
inline std::vector<std::string> ShmFilesOfDomain(int domain_id) {
  return testing::ShmPortFilesOfDomain(domain_id);
}

// Fast DDS shared-memory files (/dev/shm/fastrtps_*, segments and ports) that no live process
// maps (from every readable /proc/PID/maps): left behind by a participant that did not clean up.
// Compare a snapshot taken before a benchmark with one after it: other suites on the host may
// leave their own.
std::vector<std::string> UnmappedFastDdsShmFiles();
// Of those, the ones not in `before` (a sorted earlier UnmappedFastDdsShmFiles()): files left
// since then by this benchmark or by anything else on the host. Names each on stderr.
std::size_t NewUnmappedShmFiles(const std::vector<std::string>& before);

// utime + stime of a process, seconds (from /proc/PID/stat). Negative when unreadable.
double ProcCpuSeconds(pid_t pid);
// Resident set size, bytes (VmRSS of /proc/PID/status). Negative when unreadable.
double ProcRssBytes(pid_t pid);

// "nproc=2 cpu=AMD EPYC load1=0.52"-style facts about the machine, for the reports.
int OnlineCpus();
std::string CpuModel();
double LoadAverage1();

std::int64_t SteadyNowNs();

}  // namespace imupos::bench
