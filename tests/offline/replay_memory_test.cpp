// imupos-replay streams: it reads a row, steps the estimator and writes the trajectory row, so
// its peak memory is the same for a recording of 5 MB and of 50 MB. Measured through the real
// program: the child's peak resident set (ru_maxrss of wait4, the kernel's high-water mark),
// which depends on what the program holds, not on how fast the machine is.
//
// Run by hand on another build of the tool to see its figures:
//   build/tests/offline/imupos_offline_tests PATH/TO/imupos-replay
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define IMUPOS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IMUPOS_ASAN 1
#endif
#endif

namespace {

std::string g_replay;  // the imupos-replay under test (the first argument)

constexpr std::uint64_t kSmallBytes = 5'000'000;
constexpr std::uint64_t kLargeBytes = 50'000'000;
// Peak resident set the replay of the large file may have, and what it may grow by from the
// small file (ten times shorter) to the large one. The streaming replay peaks at about 5 MiB for
// both; the replay that held every row peaked at 45 MiB and 400 MiB (docs/usage.md, "Replaying a
// recording").
constexpr long kMaxPeakKb = 64 * 1024;
constexpr long kMaxGrowthKb = 4 * 1024;

// Writes an IMU.csv of short valid rows until it has at least `bytes`: 1 kHz, a quantised sensor
// at rest (each cell one of three values, from a fixed-seed generator) turning about z for 1 s in
// every 10 s, so that rests begin and end. Returns the number of rows.
std::uint64_t WriteRecording(const std::string& path, std::uint64_t bytes) {
  std::ofstream out(path, std::ios::binary);
  out << "t_s,ax,ay,az,gx,gy,gz\n";
  static const char* const kAccel[] = {"-0.01", "0", "0.01"};
  static const char* const kUp[] = {"9.79", "9.8", "9.81"};
  static const char* const kGyro[] = {"-0.001", "0", "0.001"};
  static const char* const kTurn[] = {"0.499", "0.5", "0.501"};
  std::uint64_t state = 1;
  auto pick = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::size_t>((state >> 33) % 3);
  };
  std::uint64_t written = 0, rows = 0;
  char line[128];
  while (written < bytes) {
    const bool turning = rows % 10000 >= 9000;
    const int n = std::snprintf(line, sizeof line, "%llu.%03llu,%s,%s,%s,%s,%s,%s\n",
                                static_cast<unsigned long long>(rows / 1000),
                                static_cast<unsigned long long>(rows % 1000), kAccel[pick()],
                                kAccel[pick()], kUp[pick()], kGyro[pick()], kGyro[pick()],
                                turning ? kTurn[pick()] : kGyro[pick()]);
    out.write(line, n);
    written += static_cast<std::uint64_t>(n);
    ++rows;
  }
  out.close();
  EXPECT_TRUE(out) << path << ": write failed";
  return rows;
}

struct Replayed {
  int status = -1;          // as wait4 gives it
  long peak_kb = 0;         // ru_maxrss of the child
  std::uint64_t lines = 0;  // lines of TRAJ.csv (written to a pipe, not to the disk)
  std::string summary;      // stderr
};

// Runs imupos-replay --input IMU.csv --output /dev/stdout, its stdout a pipe this process counts
// the lines of. The child's ru_maxrss includes what this process had resident when it forked
// (exec keeps the high-water mark), so this process holds no file: it writes and counts through
// small buffers.
Replayed RunReplay(const std::string& input, const std::string& stderr_path) {
  Replayed r;
  int out[2];
  if (pipe(out) != 0) {
    ADD_FAILURE() << "pipe: " << std::strerror(errno);
    return r;
  }
  std::vector<std::string> args = {g_replay, "--input", input, "--output", "/dev/stdout"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err < 0 || dup2(out[1], 1) < 0 || dup2(err, 2) < 0) _exit(126);
    close(out[0]);
    close(out[1]);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out[1]);
  if (pid < 0) {
    close(out[0]);
    ADD_FAILURE() << "fork: " << std::strerror(errno);
    return r;
  }
  char buf[1 << 16];
  for (ssize_t n; (n = read(out[0], buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (ssize_t i = 0; i < n; ++i) r.lines += buf[i] == '\n';
  }
  close(out[0]);
  rusage usage{};
  while (wait4(pid, &r.status, 0, &usage) < 0 && errno == EINTR) {
  }
  r.peak_kb = usage.ru_maxrss;  // kilobytes on Linux
  std::ifstream err(stderr_path);
  r.summary.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  return r;
}

// One replay: exit 0, every row read, accepted and written. Returns the peak in kB.
long ReplayPeakKb(const std::string& dir, const std::string& name, std::uint64_t bytes) {
  const std::string input = dir + "/" + name + ".csv";
  const std::uint64_t rows = WriteRecording(input, bytes);
  const Replayed r = RunReplay(input, dir + "/" + name + ".err");
  std::filesystem::remove(input);
  EXPECT_TRUE(WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0)
      << name << ": status " << r.status << "\n"
      << r.summary;
  EXPECT_NE(r.summary.find("  samples read      " + std::to_string(rows) + "\n"), std::string::npos)
      << name << ": " << r.summary;
  EXPECT_NE(r.summary.find("  accepted          " + std::to_string(rows) + "\n"), std::string::npos)
      << name << ": " << r.summary;
  EXPECT_EQ(r.lines, rows + 1) << name << ": TRAJ.csv lines (header and one per sample)";
  std::cout << name << ": " << bytes / 1000000 << " MB, " << rows << " rows: peak RSS "
            << static_cast<double>(r.peak_kb) / 1024.0 << " MiB\n";
  return r.peak_kb;
}

TEST(Replay, MemoryStaysBoundedWhateverTheFileSize) {
#ifdef IMUPOS_ASAN
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are no measure of the tool's";
#endif
  ASSERT_FALSE(g_replay.empty()) << "usage: imupos_offline_tests PATH/TO/imupos-replay";
  std::string pattern = ::testing::TempDir() + "/imupos_replay_memory_XXXXXX";
  ASSERT_NE(mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
  const std::string dir = pattern;
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } cleanup{dir};

  const long small_kb = ReplayPeakKb(dir, "small", kSmallBytes);
  const long large_kb = ReplayPeakKb(dir, "large", kLargeBytes);
  EXPECT_LT(large_kb, kMaxPeakKb) << "peak RSS of the 50 MB replay, kB";
  EXPECT_LT(large_kb - small_kb, kMaxGrowthKb)
      << "growth of the peak RSS from the 5 MB to the 50 MB replay, kB";
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_replay = argv[1];
  return RUN_ALL_TESTS();
}
