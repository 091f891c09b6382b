// Small pieces shared by the imupos command-line clients (imupos-headset, imupos-listen): strict
// number parsing for the command line, a stop flag set by SIGINT/SIGTERM, and terminal detection.
// Nothing here touches DDS; the clients use imupos::dds for that.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "imupos/io/parse.hpp"
#include "imupos/io/stop_signal.hpp"

namespace imupos::clients {

// The strict command-line parsers every imupos tool shares.
using io::ParseDouble;
using io::ParseInt;
using io::ParseUint64;

// DDS domain ids accepted on the command line: 232 is the largest whose RTPS ports
// (7400 + 250 * id + offsets) fit in 16 bits.
constexpr long kMaxDomainId = 232;

// SIGINT and SIGTERM set a flag (the handler does nothing else); StopRequested() reads it.
using io::InstallStopHandlers;
using io::StopRequested;

// True when the stream is a terminal (progress bars and in-place tables only then).
bool IsTerminal(std::FILE* stream);

}  // namespace imupos::clients
