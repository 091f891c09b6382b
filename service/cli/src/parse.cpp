#include "imupos/cli/parse.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace imupos::cli {

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt(const std::string& text, long min, long max, long* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || v < min || v > max) return false;
  *value = v;
  return true;
}

bool ParseInt64(const std::string& text, std::int64_t* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return false;
  *value = static_cast<std::int64_t>(v);
  return true;
}

bool ParseUint64(const std::string& text, std::uint64_t* value) {
  if (text.empty() || text[0] < '0' || text[0] > '9') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE) return false;
  *value = static_cast<std::uint64_t>(v);
  return true;
}

bool ParseDomainId(const std::string& text, long* id) {
  return ParseInt(text, 0, kMaxDomainId, id);
}

std::string DomainIdRule() { return "an integer in [0, " + std::to_string(kMaxDomainId) + "]"; }

}  // namespace imupos::cli
