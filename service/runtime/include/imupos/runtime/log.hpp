// Service logging: one line per message on stderr, "LEVEL imupos-service: text", filtered by
// service.log_level. Thread-safe (one fprintf per line). Not for the per-sample path.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace imupos::runtime {

enum class LogLevel : int { kError = 0, kWarn = 1, kInfo = 2, kDebug = 3 };

// "error" | "warn" | "info" | "debug"; nullopt for anything else.
std::optional<LogLevel> ParseLogLevel(const std::string& text);
const char* ToString(LogLevel level);

// The process-wide threshold (messages above it are dropped). Default kInfo.
void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
bool LogEnabled(LogLevel level);

// The text with every control character (a newline, a carriage return, an escape sequence's
// ESC...) written as \n, \r, \t or \xNN: whatever a device id or a file name holds, one message
// stays one line and cannot forge another or recolour a terminal.
std::string EscapeControlCharacters(const std::string& text);
// The same into out[0..capacity) (NUL-terminated, cut to fit), without allocating: Log runs on
// the worker, which allocates nothing per sample.
void EscapeControlCharacters(const char* text, char* out, std::size_t capacity);

// printf-style, control characters escaped; a line longer than 1 KiB is cut.
void Log(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

// Routes Fast DDS's own log (warnings and errors) to stderr instead of stdout.
void RouteFastDdsLogToStderr(LogLevel level);

}  // namespace imupos::runtime
