#include "imupos/cli/parse.hpp"

#include <algorithm>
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

namespace {

std::string Trim(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// Dotted decimal a.b.c.d, each 0-255 without a leading zero (010 is octal to inet_aton and
// decimal to a reader: refused rather than guessed). The address as a 32-bit number.
bool ParseIpv4(const std::string& text, std::uint32_t* address) {
  std::uint32_t value = 0;
  int parts = 0;
  std::size_t i = 0;
  while (parts < 4) {
    std::size_t end = i;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    const std::size_t digits = end - i;
    if (digits == 0 || digits > 3 || (digits > 1 && text[i] == '0')) return false;
    const int part = std::stoi(text.substr(i, digits));
    if (part > 255) return false;
    value = (value << 8) | static_cast<std::uint32_t>(part);
    ++parts;
    i = end;
    if (parts < 4) {
      if (i >= text.size() || text[i] != '.') return false;
      ++i;
    }
  }
  if (i != text.size()) return false;
  *address = value;
  return true;
}

}  // namespace

std::string ParseInterfaceAddresses(const std::string& text, std::vector<std::string>* addresses) {
  std::vector<std::string> parsed;
  if (Trim(text).empty()) {
    *addresses = parsed;
    return {};
  }
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string entry =
        Trim(text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    std::uint32_t address = 0;
    if (entry.empty()) return "an empty entry (two commas, or one at an end)";
    if (!ParseIpv4(entry, &address)) return "'" + entry + "' is not an IPv4 address a.b.c.d";
    if (address == 0) return "'" + entry + "' is every interface, not one";
    if ((address >> 28) == 0xE) return "'" + entry + "' is a multicast address";
    if (address == 0xFFFFFFFFu) return "'" + entry + "' is the broadcast address";
    if (std::find(parsed.begin(), parsed.end(), entry) != parsed.end()) {
      return "'" + entry + "' is given twice";
    }
    parsed.push_back(entry);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  *addresses = parsed;
  return {};
}

std::string InterfaceAddressesRule() {
  return "IPv4 addresses of this host's interfaces (a.b.c.d, not 0.0.0.0, multicast or "
         "broadcast), comma-separated, or empty";
}

std::string InterfaceAddressesProblem(const std::string& text) {
  std::vector<std::string> addresses;
  const std::string broken = ParseInterfaceAddresses(text, &addresses);
  return broken.empty() ? broken : InterfaceAddressesRule() + ": " + broken;
}

}  // namespace imupos::cli
