// RunProgram, the main of every imupos program: each way out maps to its exit code and message.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "imupos/cli/program.hpp"

namespace imupos::cli {
namespace {

const Program kTool{"imupos-tool", "usage: imupos-tool [--flag]\n"};

struct Outcome {
  int code = -1;
  std::string out, err;
  bool ran = false;
};

// Runs RunProgram on args with the given parse and run steps, capturing stdout and stderr.
Outcome Call(std::vector<std::string> args, const std::function<Parsed(int, char**)>& parse,
             const std::function<int()>& run) {
  std::vector<char*> argv;
  args.insert(args.begin(), "imupos-tool");
  for (auto& a : args) argv.push_back(a.data());
  Outcome o;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  o.code = RunProgram(kTool, static_cast<int>(argv.size()), argv.data(), parse, [&] {
    o.ran = true;
    return run();
  });
  o.out = testing::internal::GetCapturedStdout();
  o.err = testing::internal::GetCapturedStderr();
  return o;
}

Parsed HelpOrRun(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (IsHelp(argv[i])) return Parsed::kHelp;
    if (std::string(argv[i]) != "--flag") {
      throw UsageError(std::string("unknown argument '") + argv[i] + "'");
    }
  }
  return Parsed::kRun;
}

TEST(RunProgram, HelpPrintsTheUsageOnStdoutAndDoesNotRun) {
  for (const char* help : {"--help", "-h"}) {
    const Outcome o = Call({"--flag", help}, HelpOrRun, [] { return 7; });
    EXPECT_EQ(o.code, kExitOk);
    EXPECT_FALSE(o.ran);
    EXPECT_EQ(o.out, kTool.usage);
    EXPECT_EQ(o.err, "");
  }
}

TEST(RunProgram, ReturnsWhatTheRunStepReturns) {
  const Outcome o = Call({"--flag"}, HelpOrRun, [] { return 4; });
  EXPECT_TRUE(o.ran);
  EXPECT_EQ(o.code, 4);
  EXPECT_EQ(o.err, "");
}

TEST(RunProgram, UsageErrorExitsTwoAndPointsToHelp) {
  const Outcome o = Call({"--bogus"}, HelpOrRun, [] { return 0; });
  EXPECT_FALSE(o.ran);
  EXPECT_EQ(o.code, kExitUsage);
  EXPECT_EQ(o.err, "imupos-tool: unknown argument '--bogus'\n(imupos-tool --help for usage)\n");
  // Also when the run step finds the bad command line.
  const Outcome late =
      Call({}, HelpOrRun, []() -> int { throw UsageError("--a and --b exclude each other"); });
  EXPECT_EQ(late.code, kExitUsage);
  EXPECT_EQ(late.err,
            "imupos-tool: --a and --b exclude each other\n(imupos-tool --help for usage)\n");
}

TEST(RunProgram, FailureExitsWithItsCode) {
  const Outcome o =
      Call({}, HelpOrRun, []() -> int { throw Failure(3, "DDS set-up failed: no participant"); });
  EXPECT_EQ(o.code, 3);
  EXPECT_EQ(o.err, "imupos-tool: DDS set-up failed: no participant\n");
}

TEST(RunProgram, AnyOtherExceptionExitsOne) {
  const Outcome o = Call({}, HelpOrRun, []() -> int { throw std::runtime_error("x.csv: gone"); });
  EXPECT_EQ(o.code, kExitFailure);
  EXPECT_EQ(o.err, "imupos-tool: x.csv: gone\n");
}

}  // namespace
}  // namespace imupos::cli
