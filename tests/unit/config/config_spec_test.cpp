// The key table: one entry per struct member, defaults from Config{}, every key bound.
#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <set>
#include <string>

#include "config_test_support.hpp"
#include "imupos/config/config.hpp"

namespace imupos::config {
namespace {

using testing::MemberCount;
using testing::NonDefaultValue;
using testing::SectionOf;
using testing::YamlFor;

std::map<std::string, std::size_t> KeysPerSection() {
  std::map<std::string, std::size_t> counts;
  for (const KeySpec& spec : Spec()) ++counts[SectionOf(spec.key)];
  return counts;
}

TEST(ConfigSpec, HasOneKeyPerStructMember) {
  // A member added to a settings struct without a key fails here.
  static_assert(MemberCount<Config>() == 7,
                "Config holds estimator, service, ros2, security, health, metrics and fleet");
  static_assert(MemberCount<core::EstimatorConfig>() == 8, "a new estimator section needs keys");
  const std::map<std::string, std::size_t> expected = {
      {"gate", MemberCount<core::GateConfig>()},
      {"stillness", MemberCount<core::StillnessConfig>()},
      {"alignment", MemberCount<core::AlignmentConfig>()},
      {"bias", MemberCount<core::BiasConfig>()},
      {"attitude", MemberCount<core::AttitudeConfig>()},
      {"integration", MemberCount<core::IntegrationConfig>()},
      {"uncertainty", MemberCount<core::UncertaintyConfig>()},
      {"mount", MemberCount<core::MountConfig>()},
      {"service", MemberCount<ServiceConfig>()},
      {"ros2", MemberCount<Ros2Config>()},
      {"security", MemberCount<SecurityConfig>()},
      {"health", MemberCount<HealthConfig>()},
      {"metrics", MemberCount<MetricsConfig>()},
      {"fleet", MemberCount<FleetConfig>()},
  };
  EXPECT_EQ(KeysPerSection(), expected);
}

TEST(ConfigSpec, KeysAreUniqueAndGroupedBySection) {
  std::set<std::string> keys;
  std::set<std::string> finished_sections;
  std::string section;
  for (const KeySpec& spec : Spec()) {
    EXPECT_TRUE(keys.insert(spec.key).second) << spec.key << " declared twice";
    EXPECT_EQ(spec.key.find('.'), spec.key.rfind('.')) << spec.key << ": want section.name";
    if (SectionOf(spec.key) != section) {
      if (!section.empty()) finished_sections.insert(section);
      section = SectionOf(spec.key);
      EXPECT_EQ(finished_sections.count(section), 0u) << section << " is split in the table";
    }
  }
}

TEST(ConfigSpec, EveryKeyHasSentenceRangeAndDefault) {
  for (const KeySpec& spec : Spec()) {
    SCOPED_TRACE(spec.key);
    EXPECT_FALSE(spec.text.empty());
    EXPECT_EQ(spec.text.back(), '.') << "the text is a sentence";
    EXPECT_FALSE(spec.range.empty());
    EXPECT_FALSE(spec.default_value.empty());
    if (spec.type == ValueType::kReal || spec.type == ValueType::kInteger) {
      EXPECT_TRUE(spec.min || spec.max) << "a number needs a range";
    }
    if (spec.type == ValueType::kChoice) {
      EXPECT_GE(spec.choices.size(), 2u);
    }
    // Units are in the names (conventions.hpp): the unit must agree with the suffix.
    const auto ends_with = [&](const std::string& suffix) {
      return spec.key.size() > suffix.size() &&
             spec.key.compare(spec.key.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (ends_with("_m_s2")) {
      EXPECT_EQ(spec.unit, "m/s^2");
    } else if (ends_with("_rad_s")) {
      EXPECT_EQ(spec.unit, "rad/s");
    } else if (ends_with("_m_s")) {
      EXPECT_EQ(spec.unit, "m/s");
    } else if (ends_with("_hz")) {
      EXPECT_EQ(spec.unit, "Hz");
    } else if (ends_with("_s")) {
      EXPECT_EQ(spec.unit, "s");
    }
  }
}

TEST(ConfigSpec, DefaultsComeFromDefaultConstructedConfig) {
  const Config defaults{};
  for (const KeySpec& spec : Spec()) {
    EXPECT_EQ(FormatValue(defaults, spec.key), spec.default_value) << spec.key;
  }
  EXPECT_EQ(Spec().front().key, "gate.accel_range_m_s2");
  EXPECT_EQ(Spec().front().default_value, "156.9064");  // 16 g, declared in the core struct
}

TEST(ConfigSpec, DefaultsAreWithinTheirOwnRanges) {
  // Every default written out explicitly (dotted, one key a line) must load.
  std::string dotted;
  for (const KeySpec& spec : Spec()) dotted += spec.key + ": " + spec.default_value + "\n";
  const LoadResult loaded = LoadString(dotted);
  ASSERT_TRUE(loaded.ok) << DescribeErrors(loaded);
  EXPECT_EQ(loaded.config, Config{});
}

TEST(ConfigSpec, EveryKeyIsBoundToItsOwnMember) {
  // Setting one key through YAML changes the struct, and that key only.
  for (const KeySpec& spec : Spec()) {
    SCOPED_TRACE(spec.key);
    if (testing::NeedsOtherKeys(spec.key)) continue;
    const std::string value = NonDefaultValue(spec);
    ASSERT_FALSE(value.empty()) << "no valid value other than the default";
    const LoadResult result = LoadString(YamlFor(spec.key, value));
    ASSERT_TRUE(result.ok) << DescribeErrors(result);
    EXPECT_NE(result.config, Config{});
    const std::optional<std::string> stored = FormatValue(result.config, spec.key);
    ASSERT_TRUE(stored.has_value());
    EXPECT_NE(*stored, spec.default_value);
    if (spec.type == ValueType::kReal) {
      EXPECT_EQ(std::stod(*stored), std::stod(value));
    } else if (spec.type != ValueType::kString) {
      EXPECT_EQ(*stored, value);
    }
    for (const KeySpec& other : Spec()) {
      if (other.key == spec.key) continue;
      EXPECT_EQ(FormatValue(result.config, other.key), other.default_value)
          << "setting " << spec.key << " changed " << other.key;
    }
  }
}

TEST(ConfigSpec, NamesTheMembersTheyBind) {
  // A few keys checked against the struct members themselves, by hand.
  const LoadResult result = LoadString(
      "stillness:\n  detector: paper\n  t_stop_max_s: 2.5\n  min_still_s: 0.2\n"
      "bias:\n  rest_window: 77\n"
      "attitude:\n  learn_motion_tilt_drift: false\n"
      "service:\n  log_level: debug\n  qos_profile_file: /etc/qos.xml\n  domain_id: 7\n");
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  const Config& config = result.config;
  EXPECT_EQ(config.estimator.stillness.detector, core::DetectorKind::kPaper);
  EXPECT_EQ(config.estimator.stillness.t_stop_max_s, 2.5);
  EXPECT_EQ(config.estimator.stillness.min_still_s, 0.2);
  EXPECT_EQ(config.estimator.bias.rest_window, 77);
  EXPECT_FALSE(config.estimator.attitude.learn_motion_tilt_drift);
  EXPECT_EQ(config.service.log_level, "debug");
  EXPECT_EQ(config.service.qos_profile_file, "/etc/qos.xml");
  EXPECT_EQ(config.service.domain_id, 7);
}

TEST(ConfigSpec, ConfigsDifferingInOneKeyAreNotEqual) {
  Config a;
  Config b;
  EXPECT_EQ(a, b);
  b.estimator.gate.max_gap_s = 0.2;
  EXPECT_NE(a, b);
  b = a;
  b.service.qos_profile_file = "x";
  EXPECT_NE(a, b);
}

TEST(ConfigSpec, FormatValueOfUnknownKeyIsEmpty) {
  EXPECT_FALSE(FormatValue(Config{}, "stillness.nope").has_value());
  EXPECT_FALSE(FormatValue(Config{}, "stillness").has_value());
}

TEST(ConfigSpec, AnOldNameIsNoKeyOfItsOwn) {
  // bias.median_window is still read (as bias.rest_window), but the table, the shipped file
  // and ToYaml know the new name only.
  bool has_new = false;
  for (const KeySpec& spec : Spec()) {
    EXPECT_NE(spec.key, "bias.median_window");
    has_new = has_new || spec.key == "bias.rest_window";
  }
  EXPECT_TRUE(has_new);
  EXPECT_EQ(FormatValue(Config{}, "bias.median_window"), std::nullopt);
  EXPECT_EQ(ToYaml(Config{}).find("median_window"), std::string::npos);
}

}  // namespace
}  // namespace imupos::config
