// The stop flag of every imupos process: SIGINT and SIGTERM set it (the handler does nothing
// else, so it is async-signal-safe); loops poll StopRequested() and shut down cleanly.
#pragma once

namespace imupos::cli {

void InstallStopHandlers();
bool StopRequested();

}  // namespace imupos::cli
