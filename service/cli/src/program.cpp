#include "imupos/cli/program.hpp"

#include <cstdio>
#include <exception>

#include "imupos/cli/stop_signal.hpp"

namespace imupos::cli {
namespace {

int Report(const Program& program, const char* message, int exit_code) {
  std::fprintf(stderr, "%s: %s\n", program.name, message);
  return exit_code;
}

int ReportUsage(const Program& program, const char* message) {
  std::fprintf(stderr, "%s: %s\n(%s --help for usage)\n", program.name, message, program.name);
  return kExitUsage;
}

}  // namespace

bool IsHelp(const std::string& arg) { return arg == "--help" || arg == "-h"; }

int RunProgram(const Program& program, int argc, char** argv,
               const std::function<Parsed(int argc, char** argv)>& parse,
               const std::function<int()>& run) {
  try {
    if (parse(argc, argv) == Parsed::kHelp) {
      std::fputs(program.usage, stdout);
      return kExitOk;
    }
    if (program.stops_on_signal) InstallStopHandlers();
    return run();
  } catch (const UsageError& e) {
    return ReportUsage(program, e.what());
  } catch (const Failure& e) {
    return Report(program, e.what(), e.exit_code());
  } catch (const std::exception& e) {
    return Report(program, e.what(), kExitFailure);
  }
}

}  // namespace imupos::cli
