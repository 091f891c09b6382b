#include "imupos/runtime/log.hpp"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <string>

namespace imupos::runtime {
namespace {
std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};
}  // namespace

std::optional<LogLevel> ParseLogLevel(const std::string& text) {
  if (text == "error") return LogLevel::kError;
  if (text == "warn") return LogLevel::kWarn;
  if (text == "info") return LogLevel::kInfo;
  if (text == "debug") return LogLevel::kDebug;
  return std::nullopt;
}

const char* ToString(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return "error";
    case LogLevel::kWarn:
      return "warn";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kDebug:
      return "debug";
  }
  return "?";
}

void SetLogLevel(LogLevel level) { g_level.store(static_cast<int>(level)); }
LogLevel GetLogLevel() { return static_cast<LogLevel>(g_level.load()); }
bool LogEnabled(LogLevel level) { return static_cast<int>(level) <= g_level.load(); }

void EscapeControlCharacters(const char* text, char* out, std::size_t capacity) {
  if (capacity == 0) return;
  std::size_t n = 0;
  for (const char* p = text; *p != '\0'; ++p) {
    const auto u = static_cast<unsigned char>(*p);
    char escaped[5] = {*p, '\0'};
    if (u < 0x20 || u == 0x7f) {
      if (*p == '\n') {
        std::memcpy(escaped, "\\n", 3);
      } else if (*p == '\r') {
        std::memcpy(escaped, "\\r", 3);
      } else if (*p == '\t') {
        std::memcpy(escaped, "\\t", 3);
      } else {
        std::snprintf(escaped, sizeof escaped, "\\x%02x", u);
      }
    }
    const std::size_t len = std::strlen(escaped);
    if (n + len + 1 > capacity) break;
    std::memcpy(out + n, escaped, len);
    n += len;
  }
  out[n] = '\0';
}

std::string EscapeControlCharacters(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const char one[2] = {c, '\0'};
    char escaped[5];
    if (c == '\0') {
      out += "\\x00";
      continue;
    }
    EscapeControlCharacters(one, escaped, sizeof escaped);
    out += escaped;
  }
  return out;
}

void Log(LogLevel level, const char* format, ...) {
  if (!LogEnabled(level)) return;
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  tm utc{};
  gmtime_r(&now.tv_sec, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%S", &utc);
  char line[4 * sizeof(text)];
  EscapeControlCharacters(text, line, sizeof line);
  std::fprintf(stderr, "%s.%03ldZ %-5s imupos-service: %s\n", stamp, now.tv_nsec / 1000000L,
               ToString(level), line);
}

void RouteFastDdsLogToStderr(LogLevel level) {
  using eprosima::fastdds::dds::Log;
  Log::ClearConsumers();
  auto consumer = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
  consumer->stderr_threshold(Log::Kind::Warning);
  Log::RegisterConsumer(std::move(consumer));
  Log::SetVerbosity(level == LogLevel::kError ? Log::Kind::Error : Log::Kind::Warning);
}

}  // namespace imupos::runtime
