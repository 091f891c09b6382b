#include "imupos/runtime/log.hpp"

#include <gtest/gtest.h>

#include <string>

namespace imupos::runtime {
namespace {

TEST(Log, ADeviceIdWithANewlineCannotForgeALine) {
  const std::string id = "hs1\n2026-12-17T00:00:00.000Z error imupos-service: forged";
  const std::string escaped = EscapeControlCharacters(id);
  EXPECT_EQ(escaped.find('\n'), std::string::npos);
  EXPECT_EQ(escaped, "hs1\\n2026-12-17T00:00:00.000Z error imupos-service: forged");
}

TEST(Log, EscapesEveryControlCharacterAndKeepsTheRest) {
  EXPECT_EQ(EscapeControlCharacters(std::string("a\rb\tc\x1b[31md\x7f", 12)),
            "a\\rb\\tc\\x1b[31md\\x7f");
  EXPECT_EQ(EscapeControlCharacters(std::string("x\0y", 3)), "x\\x00y");
  EXPECT_EQ(EscapeControlCharacters("Ger\xc3\xa4t 7"), "Ger\xc3\xa4t 7");  // UTF-8 kept
  EXPECT_EQ(EscapeControlCharacters(""), "");
}

}  // namespace
}  // namespace imupos::runtime
