// Strict number parsing for the command lines of every imupos tool: the whole text must be the
// number, finite and in range; false otherwise (the value is then left untouched). CSV cells use
// their own reader (csv.hpp), which must pass NaN and infinity through to the estimator.
#pragma once

#include <cstdint>
#include <string>

namespace imupos::cli {

bool ParseDouble(const std::string& text, double* value);
bool ParseInt(const std::string& text, long min, long max, long* value);
bool ParseInt64(const std::string& text, std::int64_t* value);
bool ParseUint64(const std::string& text, std::uint64_t* value);

// The largest DDS domain id: the largest whose RTPS ports (7400 + 250 * id + offsets below 250)
// fit in 16 bits. Every program's --domain and service.domain_id are bounded by it.
constexpr long kMaxDomainId = 232;
// A DDS domain id, an integer in [0, kMaxDomainId].
bool ParseDomainId(const std::string& text, long* id);
// What ParseDomainId asks for, for messages: "an integer in [0, 232]".
std::string DomainIdRule();

}  // namespace imupos::cli
