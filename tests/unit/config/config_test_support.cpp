#include "config_test_support.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace imupos::config {

void PrintTo(const Config& config, std::ostream* out) { *out << "\n" << ToYaml(config); }

}  // namespace imupos::config

namespace imupos::config::testing {

std::string SectionOf(const std::string& key) { return key.substr(0, key.find('.')); }

std::string YamlFor(const std::string& key, const std::string& value) {
  return SectionOf(key) + ":\n  " + key.substr(key.find('.') + 1) + ": " + value + "\n";
}

bool NeedsOtherKeys(const std::string& key) { return key == "security.enabled"; }

std::string ExactText(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

std::string NonDefaultValue(const KeySpec& spec) {
  std::vector<std::string> candidates;
  switch (spec.type) {
    case ValueType::kReal: {
      const double value = std::stod(spec.default_value);
      candidates = {ExactText(value * 1.5 + 0.25), ExactText(value * 0.5), ExactText(value + 1.0)};
      if (spec.min && spec.max)
        candidates.push_back(ExactText((spec.min->value + spec.max->value) / 2));
      break;
    }
    case ValueType::kInteger: {
      const long long value = std::stoll(spec.default_value);
      candidates = {std::to_string(value + 1), std::to_string(value - 1)};
      break;
    }
    case ValueType::kBool:
      candidates = {spec.default_value == "true" ? "false" : "true"};
      break;
    case ValueType::kChoice:
      candidates = spec.choices;
      break;
    case ValueType::kString:
      candidates = {"\"/opt/imupos/qos \\\"test\\\" #1.xml\"", "other", "127.0.0.1:9465",
                    "\"127.0.0.1, 10.0.0.1\""};
      break;
  }
  for (const std::string& candidate : candidates) {
    const LoadResult result = LoadString(YamlFor(spec.key, candidate));
    if (result.ok && FormatValue(result.config, spec.key) != spec.default_value) return candidate;
  }
  return "";
}

}  // namespace imupos::config::testing
