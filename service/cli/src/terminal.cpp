#include "imupos/cli/terminal.hpp"

#include <unistd.h>

namespace imupos::cli {

bool IsTerminal(std::FILE* stream) { return isatty(fileno(stream)) == 1; }

}  // namespace imupos::cli
