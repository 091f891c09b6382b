// The shipped config/imupos.yaml is the documentation of the keys: it must load, hold every
// default, every key of the spec and no other, and document each key with its spec.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "imupos/config/config.hpp"

#ifndef IMUPOS_SHIPPED_CONFIG
#error "IMUPOS_SHIPPED_CONFIG must name config/imupos.yaml"
#endif

namespace imupos::config {
namespace {

// A key of the shipped file with its value and the comment block just above it.
struct DocumentedKey {
  std::string value;
  std::string comment;  // the comment lines above the key joined by single spaces
};

std::string Trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// Reads the file's layout: "section:" at column 0, "  key: value" below it, comments above keys.
std::map<std::string, DocumentedKey> ReadShippedKeys() {
  std::ifstream in(IMUPOS_SHIPPED_CONFIG);
  EXPECT_TRUE(in.good()) << IMUPOS_SHIPPED_CONFIG;
  std::map<std::string, DocumentedKey> keys;
  std::string section;
  std::string comment;
  for (std::string line; std::getline(in, line);) {
    const std::string trimmed = Trim(line);
    if (trimmed.empty()) {
      comment.clear();
    } else if (trimmed[0] == '#') {
      const std::string text = Trim(trimmed.substr(1));
      comment += (comment.empty() ? "" : " ") + text;
    } else if (line[0] != ' ') {
      section = trimmed.substr(0, trimmed.find(':'));
      comment.clear();
    } else {
      const std::string name = trimmed.substr(0, trimmed.find(':'));
      const std::string key = section + "." + name;
      EXPECT_EQ(keys.count(key), 0u) << key << " twice in the shipped file";
      keys[key] = {Trim(trimmed.substr(trimmed.find(':') + 1)), comment};
      comment.clear();
    }
  }
  return keys;
}

TEST(ShippedConfig, LoadsWithoutErrorsAndEqualsDefaults) {
  const LoadResult result = LoadFile(IMUPOS_SHIPPED_CONFIG);
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  const Config defaults{};
  for (const KeySpec& spec : Spec()) {
    EXPECT_EQ(FormatValue(result.config, spec.key), FormatValue(defaults, spec.key)) << spec.key;
  }
  EXPECT_EQ(result.config, defaults);
}

TEST(ShippedConfig, HasEverySpecKeyAndNoOther) {
  const std::map<std::string, DocumentedKey> shipped = ReadShippedKeys();
  for (const KeySpec& spec : Spec()) {
    EXPECT_EQ(shipped.count(spec.key), 1u) << spec.key << " is missing from the shipped file";
  }
  for (const auto& [key, documented] : shipped) {
    bool in_spec = false;
    for (const KeySpec& spec : Spec()) in_spec = in_spec || spec.key == key;
    EXPECT_TRUE(in_spec) << key << " is in the shipped file but not in the spec";
  }
}

TEST(ShippedConfig, WritesEachDefaultAsTheSpecDoes) {
  const std::map<std::string, DocumentedKey> shipped = ReadShippedKeys();
  for (const KeySpec& spec : Spec()) {
    const auto found = shipped.find(spec.key);
    if (found == shipped.end()) continue;  // reported by HasEverySpecKeyAndNoOther
    EXPECT_EQ(found->second.value, spec.default_value) << spec.key;
  }
}

TEST(ShippedConfig, DocumentsEveryKeyWithItsSentenceUnitAndRange) {
  const std::map<std::string, DocumentedKey> shipped = ReadShippedKeys();
  for (const KeySpec& spec : Spec()) {
    const auto found = shipped.find(spec.key);
    if (found == shipped.end()) continue;
    const std::string& comment = found->second.comment;
    SCOPED_TRACE(spec.key + ": # " + comment);
    EXPECT_EQ(comment.rfind(spec.text, 0), 0u) << "the comment starts with the spec's sentence";
    const std::string rule =
        (spec.unit.empty() ? "" : "Unit: " + spec.unit + ". ") + "Range: " + spec.range + ".";
    EXPECT_GE(comment.size(), rule.size());
    EXPECT_EQ(comment.compare(comment.size() - rule.size(), rule.size(), rule), 0)
        << "the comment ends with: " << rule;
  }
}

}  // namespace
}  // namespace imupos::config
