// The DDS interface allow-list's text (service.dds_interfaces, --dds-interfaces): IPv4 unicast
// addresses, comma-separated; each refusal names the entry and what is wrong with it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "imupos/cli/parse.hpp"

namespace imupos::cli {
namespace {

TEST(InterfaceAddresses, AListOfAddressesIsTakenInOrderWithoutTheSpaces) {
  std::vector<std::string> addresses;
  EXPECT_EQ(ParseInterfaceAddresses(" 192.168.1.20 ,127.0.0.1,10.0.0.255 ", &addresses), "");
  EXPECT_EQ(addresses, (std::vector<std::string>{"192.168.1.20", "127.0.0.1", "10.0.0.255"}));
}

TEST(InterfaceAddresses, EmptyTextIsTheEmptyList) {
  std::vector<std::string> addresses = {"left over"};
  EXPECT_EQ(ParseInterfaceAddresses("", &addresses), "");
  EXPECT_TRUE(addresses.empty());
  addresses = {"left over"};
  EXPECT_EQ(ParseInterfaceAddresses("  ", &addresses), "");
  EXPECT_TRUE(addresses.empty());
}

TEST(InterfaceAddresses, EveryBadEntryIsRefusedNamingItAndLeavesTheListAlone) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"10.0.0.300", "'10.0.0.300' is not an IPv4 address a.b.c.d"},
      {"10.0.0", "'10.0.0' is not an IPv4 address a.b.c.d"},
      {"10.0.0.1.2", "'10.0.0.1.2' is not an IPv4 address a.b.c.d"},
      {"10.0.0.01", "'10.0.0.01' is not an IPv4 address a.b.c.d"},
      {"eth0", "'eth0' is not an IPv4 address a.b.c.d"},
      {"127.0.0.1 10.0.0.1", "'127.0.0.1 10.0.0.1' is not an IPv4 address a.b.c.d"},
      {"fe80::1", "'fe80::1' is not an IPv4 address a.b.c.d"},
      {"127.0.0.1,0.0.0.0", "'0.0.0.0' is every interface, not one"},
      {"239.255.0.1", "'239.255.0.1' is a multicast address"},
      {"224.0.0.1", "'224.0.0.1' is a multicast address"},
      {"255.255.255.255", "'255.255.255.255' is the broadcast address"},
      {"127.0.0.1, 127.0.0.1", "'127.0.0.1' is given twice"},
      {"127.0.0.1,,10.0.0.1", "an empty entry (two commas, or one at an end)"},
      {"127.0.0.1,", "an empty entry (two commas, or one at an end)"},
  };
  for (const auto& [text, expected] : cases) {
    std::vector<std::string> addresses = {"unchanged"};
    EXPECT_EQ(ParseInterfaceAddresses(text, &addresses), expected) << text;
    EXPECT_EQ(addresses, std::vector<std::string>{"unchanged"}) << text;
  }
}

TEST(InterfaceAddresses, TheRuleSaysWhatIsAsked) {
  EXPECT_NE(InterfaceAddressesRule().find("IPv4 addresses of this host's interfaces"),
            std::string::npos);
}

TEST(InterfaceAddresses, AProblemNamesTheRuleAndTheEntryAndAValidListHasNone) {
  EXPECT_EQ(InterfaceAddressesProblem("127.0.0.1, 10.0.0.2"), "");
  EXPECT_EQ(InterfaceAddressesProblem(""), "");
  EXPECT_EQ(InterfaceAddressesProblem("10.0.0.300"),
            InterfaceAddressesRule() + ": '10.0.0.300' is not an IPv4 address a.b.c.d");
}

}  // namespace
}  // namespace imupos::cli
