// Terminal detection for the programs' progress bars and live tables.
#pragma once

#include <cstdio>

namespace imupos::cli {

// True when the stream is a terminal (progress bars and in-place tables only then).
bool IsTerminal(std::FILE* stream);

}  // namespace imupos::cli
