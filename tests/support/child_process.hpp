// Child processes for the tests and benchmarks that run imupos programs: they cannot outlive the
// process that started them, inherit none of its descriptors (its DDS sockets stay its own), and
// are always stopped. Plus a poll that waits on an event with a bound.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <string>
#include <vector>

namespace imupos::testing {

// A child process whose stdout and stderr go to log_path. argv[0] is a path or a program on
// PATH. It gets SIGTERM if the parent dies (PR_SET_PDEATHSIG); descriptors above 2 are closed
// before exec; the destructor stops it (SIGTERM, then SIGKILL after 5 s).
class ChildProcess {
 public:
  // env: extra NAME=VALUE entries for the child's environment.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
               const std::vector<std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void Signal(int sig);
  // Waits for the exit; returns the exit code, 128 + signal when killed, -1 on timeout.
  int Wait(std::chrono::milliseconds timeout);
  // sig, then waits up to timeout, then SIGKILL. Returns the exit code (128 + signal if killed).
  int Stop(int sig = SIGTERM, std::chrono::milliseconds timeout = std::chrono::seconds(5));
  std::string Log() const;  // what it printed so far
  const std::string& log_path() const { return log_path_; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
  std::string log_path_;
};

// Polls pred every 20 ms until it holds or timeout passes; returns pred(). The timeout is a
// bound on a wait for an event, never a measurement.
bool WaitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

}  // namespace imupos::testing
