// Strict number parsing for the command lines of every imupos tool: the whole text must be the
// number, finite and in range; false otherwise (the value is then left untouched). CSV cells use
// their own reader (csv.hpp), which must pass NaN and infinity through to the estimator.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// A DDS interface allow-list (service.dds_interfaces, the clients' --dds-interfaces;
// docs/security.md, "Network exposure"): IPv4 addresses in dotted decimal, comma-separated, white
// space around each ignored ("192.168.1.20, 127.0.0.1"). Each must be a unicast address an
// interface can hold: not 0.0.0.0 (every interface: the opposite of a list), not multicast
// (224.0.0.0/4), not 255.255.255.255, and none twice. Empty (or white space) text is the empty
// list. On success returns empty and sets *addresses; otherwise returns what is wrong, naming the
// entry ("'10.0.0.300' is not an IPv4 address a.b.c.d"), and leaves *addresses untouched. Whether
// the host has each address is the DDS layer's check, when the participant is made.
std::string ParseInterfaceAddresses(const std::string& text, std::vector<std::string>* addresses);
// The rule, for messages and the key table: "IPv4 addresses of this host, comma-separated ...".
std::string InterfaceAddressesRule();
// What is wrong with `text` as an interface allow-list, with the rule ("IPv4 addresses ...: 'x'
// is not ..."); empty when it is a valid list. For the option validators of every program.
std::string InterfaceAddressesProblem(const std::string& text);

}  // namespace imupos::cli
