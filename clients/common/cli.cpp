#include "cli.hpp"

#include <unistd.h>

namespace imupos::clients {

bool IsTerminal(std::FILE* stream) { return isatty(fileno(stream)) == 1; }

}  // namespace imupos::clients
