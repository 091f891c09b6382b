// Loading: defaults underneath, every problem listed at once in the form "key = value: rule".
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "config_test_support.hpp"
#include "imupos/config/config.hpp"

namespace imupos::config {
namespace {

using Errors = std::vector<std::string>;

Errors ErrorsOf(const std::string& yaml) { return LoadString(yaml).errors; }

std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigLoad, EmptyTextGivesDefaults) {
  for (const char* text : {"", "\n", "# only a comment\n", "---\n", "~\n"}) {
    const LoadResult result = LoadString(text);
    EXPECT_TRUE(result.ok) << '"' << text << "\": " << DescribeErrors(result);
    EXPECT_EQ(result.config, Config{});
  }
}

TEST(ConfigLoad, KeysNotGivenKeepTheirDefaults) {
  const LoadResult result = LoadString("stillness:\n  t_stop_max_s: 2.5\n");
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  Config expected;
  expected.estimator.stillness.t_stop_max_s = 2.5;
  EXPECT_EQ(result.config, expected);
}

TEST(ConfigLoad, AcceptsSectionWithEveryKeyCommentedOut) {
  const LoadResult result = LoadString("stillness:\n  # t_stop_max_s: 2.5\nbias:\n");
  EXPECT_TRUE(result.ok) << DescribeErrors(result);
  EXPECT_EQ(result.config, Config{});
}

TEST(ConfigLoad, AcceptsDottedKeysAtTopLevel) {
  const LoadResult result = LoadString("stillness.t_stop_max_s: 2.5\nservice.domain_id: 3\n");
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  EXPECT_EQ(result.config.estimator.stillness.t_stop_max_s, 2.5);
  EXPECT_EQ(result.config.service.domain_id, 3);
}

TEST(ConfigLoad, RejectsUnknownKeyAtAnyLevel) {
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_maxx: 1\n"),
            Errors{"stillness.t_stop_maxx: unknown key"});
  EXPECT_EQ(ErrorsOf("stilness:\n  t_stop_max_s: 1\n"), Errors{"stilness: unknown key"});
  EXPECT_EQ(ErrorsOf("stillness.t_stop_maxx: 1\n"), Errors{"stillness.t_stop_maxx: unknown key"});
  EXPECT_EQ(ErrorsOf("t_stop_max_s: 1\n"), Errors{"t_stop_max_s: unknown key"});
  // Nested deeper than a key: the key's value is not a number.
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s:\n    x: 1\n"),
            Errors{"stillness.t_stop_max_s = {x: 1}: must be a number"});
}

TEST(ConfigLoad, RejectsWrongType) {
  EXPECT_EQ(ErrorsOf("bias:\n  rest_window: abc\n"),
            Errors{"bias.rest_window = abc: must be an integer"});
  EXPECT_EQ(ErrorsOf("bias:\n  rest_window: 10.5\n"),
            Errors{"bias.rest_window = 10.5: must be an integer"});
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: one\n"),
            Errors{"stillness.t_stop_max_s = one: must be a number"});
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s:\n"),
            Errors{"stillness.t_stop_max_s = (no value): must be a number"});
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: [1, 2]\n"),
            Errors{"stillness.t_stop_max_s = [1, 2]: must be a number"});
  EXPECT_EQ(ErrorsOf("attitude:\n  learn_motion_tilt_drift: yes\n"),
            Errors{"attitude.learn_motion_tilt_drift = yes: must be true or false"});
  EXPECT_EQ(ErrorsOf("stillness:\n  detector: Paper\n"),
            Errors{"stillness.detector = Paper: must be one of statistical | paper"});
  EXPECT_EQ(ErrorsOf("attitude:\n  motion_tilt_model: scale\n"),
            Errors{"attitude.motion_tilt_model = scale: must be one of drift | gyro_errors"});
  EXPECT_EQ(ErrorsOf("attitude:\n  tilt_drift_prior_rad_s: 0\n"),
            Errors{"attitude.tilt_drift_prior_rad_s = 0: must be in [1e-06, 1] rad/s"});
  EXPECT_EQ(ErrorsOf("service:\n  log_level: verbose\n"),
            Errors{"service.log_level = verbose: must be one of error | warn | info | debug"});
  EXPECT_EQ(ErrorsOf("service:\n  qos_profile_file: [a]\n"),
            Errors{"service.qos_profile_file = [a]: must be text"});
  EXPECT_EQ(ErrorsOf("stillness: 3\n"), Errors{"stillness = 3: must be a mapping of keys"});
}

TEST(ConfigLoad, ALineStartingWithACommaIsRefusedNotAHang) {
  // yaml-cpp 0.7's LoadAll never ended on it: every program's --config hung and ate gigabytes
  // (found by fuzzing).
  for (const char* text : {",\n", "stillness:\n  window_s: 0.1\n,\n", ",\nstillness: {}\n"}) {
    const LoadResult r = LoadString(text);
    EXPECT_FALSE(r.ok) << text;
    ASSERT_EQ(r.errors.size(), 1u) << text;
  }
  EXPECT_EQ(ErrorsOf(",\n"), Errors{"holds more than one YAML document ('---', or a line starting "
                                    "with ','); a configuration is one"});
}

TEST(ConfigLoad, WindowsBeyondTheDeviceMemoryBudgetAreRefusedNamingTheKeys) {
  // bias.rest_window 1000000 once cost 73 MB per estimator, stillness.window_s 1000 584 MB, and
  // 1e6 s aborted the service with bad_alloc on its first reading.
  const Errors big_rest = ErrorsOf("bias:\n  rest_window: 1000000\n");
  ASSERT_EQ(big_rest.size(), 1u);
  EXPECT_NE(big_rest[0].find("bias.rest_window = 1000000"), std::string::npos) << big_rest[0];
  EXPECT_NE(big_rest[0].find("more than service.device_memory_mb (2.0 MiB)"), std::string::npos)
      << big_rest[0];
  const Errors long_window = ErrorsOf("stillness:\n  window_s: 10\n");
  ASSERT_EQ(long_window.size(), 1u);
  EXPECT_NE(long_window[0].find("stillness.window_s = 10.0"), std::string::npos) << long_window[0];
  EXPECT_EQ(ErrorsOf("stillness:\n  window_s: 1000000\n"),
            Errors{"stillness.window_s = 1000000: must be in [0.001, 10] s"});
  // With the budget raised the same windows load.
  EXPECT_TRUE(LoadString("stillness:\n  window_s: 10\nservice:\n  device_memory_mb: 16\n").ok);
  // The defaults and the paper detector's fit the default budget.
  EXPECT_TRUE(LoadString("").ok);
  EXPECT_TRUE(LoadString("stillness:\n  detector: paper\n").ok);
  // The paper detector's history is sized by its step, and the message names that key.
  const Errors long_step = ErrorsOf("stillness:\n  detector: paper\n  step_s: 5\n");
  ASSERT_EQ(long_step.size(), 1u);
  EXPECT_EQ(long_step[0].find("stillness.step_s = 5.0, bias.rest_window = 4096"), 0u)
      << long_step[0];
}

TEST(ConfigLoad, EveryDurationIsBoundedSoNoCastToNanosecondsOverflows) {
  // 1e300 s was inside the ranges: the device was released and re-created 171 times in 8.5 s.
  for (const char* key : {"stale_after_s", "release_after_s", "status_period_s"}) {
    const Errors e = ErrorsOf(std::string("service:\n  ") + key + ": 1e300\n");
    ASSERT_FALSE(e.empty()) << key;
    EXPECT_NE(e[0].find(std::string("service.") + key + " = 1e300: must be in ["),
              std::string::npos)
        << e[0];
  }
  for (const KeySpec& spec : Spec()) {
    if (spec.unit != "s") continue;
    ASSERT_TRUE(spec.max.has_value()) << spec.key << " has no upper bound";
    EXPECT_LE(spec.max->value, 1e6) << spec.key;  // int64 ns holds 9.2e9 s
  }
  EXPECT_EQ(ErrorsOf("service:\n  pose_rate_hz: 1e-300\n"),
            Errors{"service.pose_rate_hz = 1e-300: must be 0 or in [0.01, 4000] Hz"});
  EXPECT_TRUE(LoadString("service:\n  pose_rate_hz: 0\n").ok);
  // A sensor range below |g| would reject every sample at rest, without a word.
  EXPECT_EQ(ErrorsOf("gate:\n  accel_range_m_s2: 1e-300\n"),
            Errors{"gate.accel_range_m_s2 = 1e-300: must be in [10, 10000] m/s^2"});
}

TEST(ConfigLoad, RejectsQuotedNumbersAndBooleans) {
  EXPECT_EQ(ErrorsOf("stillness:\n  threshold: \"3\"\n"),
            Errors{"stillness.threshold = \"3\": must be a number"});
  EXPECT_EQ(ErrorsOf("integration:\n  dedrift_at_stop: 'true'\n"),
            Errors{"integration.dedrift_at_stop = \"true\": must be true or false"});
  // A quoted name is still a name.
  EXPECT_TRUE(LoadString("stillness:\n  detector: \"paper\"\n").ok);
}

TEST(ConfigLoad, RejectsNonFiniteNumbers) {
  for (const char* value : {".inf", "-.inf", ".nan", "1e999"}) {
    EXPECT_EQ(ErrorsOf(std::string("stillness:\n  threshold: ") + value + "\n"),
              Errors{std::string("stillness.threshold = ") + value + ": must be a finite number"});
  }
}

TEST(ConfigLoad, AcceptsYamlNumberForms) {
  const LoadResult result = LoadString(
      "stillness:\n  threshold: +2.5e0\n  a_dot_max_m_s2: .5\n  t_stop_max_s: 2\n"
      "bias:\n  rest_window: +12\n");
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  EXPECT_EQ(result.config.estimator.stillness.threshold, 2.5);
  EXPECT_EQ(result.config.estimator.stillness.a_dot_max_m_s2, 0.5);
  EXPECT_EQ(result.config.estimator.stillness.t_stop_max_s, 2.0);
  EXPECT_EQ(result.config.estimator.bias.rest_window, 12);
}

TEST(ConfigLoad, ReportsOutOfRangeAsKeyValueRuleAndUnit) {
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: -1\n"),
            Errors{"stillness.t_stop_max_s = -1: must be in [0.001, 3600] s"});
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: 0\n"),
            Errors{"stillness.t_stop_max_s = 0: must be in [0.001, 3600] s"});
  EXPECT_EQ(ErrorsOf("attitude:\n  relevel_time_constant_s: -0.5\n"),
            Errors{"attitude.relevel_time_constant_s = -0.5: must be in [0, 3600] s"});
  EXPECT_EQ(ErrorsOf("bias:\n  rest_window: 0\n"),
            Errors{"bias.rest_window = 0: must be in [1, 1000000] samples"});
  EXPECT_EQ(ErrorsOf("bias:\n  rest_window: 99999999999999999999\n"),
            Errors{"bias.rest_window = 99999999999999999999: must be in [1, 1000000] samples"});
  EXPECT_EQ(ErrorsOf("service:\n  domain_id: 233\n"),
            Errors{"service.domain_id = 233: must be in [0, 232]"});
  EXPECT_EQ(ErrorsOf("stillness:\n  a_dot_max_m_s2: -1.5e-3\n"),
            Errors{"stillness.a_dot_max_m_s2 = -1.5e-3: must be > 0 m/s^2"});
  // The bounds themselves, where inclusive.
  EXPECT_TRUE(LoadString("service:\n  domain_id: 232\n  max_devices: 1\n").ok);
  EXPECT_TRUE(LoadString("attitude:\n  relevel_time_constant_s: 0\n").ok);
}

TEST(ConfigLoad, ChecksReleaseIsNotBeforeStale) {
  EXPECT_EQ(ErrorsOf("service:\n  release_after_s: 1\n"),
            Errors{"service.release_after_s = 1: must be >= service.stale_after_s (2.0 s)"});
  EXPECT_EQ(ErrorsOf("service:\n  stale_after_s: 40\n"),
            Errors{"service.release_after_s = 30.0: must be >= service.stale_after_s (40 s)"});
  EXPECT_TRUE(LoadString("service:\n  stale_after_s: 5\n  release_after_s: 5\n").ok);
  // When either key is already wrong, only that is reported.
  EXPECT_EQ(ErrorsOf("service:\n  stale_after_s: 40\n  release_after_s: -1\n"),
            Errors{"service.release_after_s = -1: must be in [0.01, 604800] s"});
}

TEST(ConfigLoad, ListsEveryProblemAtOnce) {
  const LoadResult result = LoadString(
      "stillness:\n"
      "  t_stop_max_s: -1\n"
      "  t_stop_maxx: 2\n"
      "  detector: fast\n"
      "bias:\n"
      "  rest_window: abc\n"
      "gate:\n"
      "  max_gap_s: 0.05\n"  // valid: not reported
      "service:\n"
      "  release_after_s: 1\n"
      "extra: 1\n");
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.errors,
            (Errors{"stillness.t_stop_max_s = -1: must be in [0.001, 3600] s",
                    "stillness.t_stop_maxx: unknown key",
                    "stillness.detector = fast: must be one of statistical | paper",
                    "bias.rest_window = abc: must be an integer", "extra: unknown key",
                    "service.release_after_s = 1: must be >= service.stale_after_s (2.0 s)"}));
}

TEST(ConfigLoad, FailedLoadReturnsDefaults) {
  const LoadResult result = LoadString("gate:\n  max_gap_s: 0.05\n  nope: 1\n");
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.config, Config{}) << "a half-loaded configuration must not be usable";
}

TEST(ConfigLoad, RejectsKeyGivenTwice) {
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: 1\n  t_stop_max_s: 2\n"),
            Errors{"stillness.t_stop_max_s: given more than once"});
  EXPECT_EQ(ErrorsOf("stillness:\n  t_stop_max_s: 1\nstillness.t_stop_max_s: 2\n"),
            Errors{"stillness.t_stop_max_s: given more than once"});
}

using Notices = std::vector<std::string>;

TEST(ConfigLoad, ARenamedKeyIsReadUnderItsOldNameWithANotice) {
  const LoadResult result = LoadString("bias:\n  median_window: 512\n");
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  EXPECT_EQ(result.config.estimator.bias.rest_window, 512);
  EXPECT_EQ(result.config, LoadString("bias:\n  rest_window: 512\n").config);
  EXPECT_EQ(result.notices,
            Notices{"bias.median_window is renamed bias.rest_window; use the new name"});
  const LoadResult dotted = LoadString("bias.median_window: 512\n");
  EXPECT_EQ(dotted.config, result.config);
  EXPECT_EQ(dotted.notices, result.notices);
  // Under the new name, or not at all: nothing to say.
  EXPECT_EQ(LoadString("bias:\n  rest_window: 512\n").notices, Notices{});
  EXPECT_EQ(LoadString("").notices, Notices{});
}

TEST(ConfigLoad, ProblemsOfARenamedKeyNameItAsWritten) {
  EXPECT_EQ(ErrorsOf("bias:\n  median_window: abc\n"),
            Errors{"bias.median_window = abc: must be an integer"});
  EXPECT_EQ(ErrorsOf("bias:\n  median_window: 0\n"),
            Errors{"bias.median_window = 0: must be in [1, 1000000] samples"});
  EXPECT_EQ(ErrorsOf("bias:\n  median_window: 1\n  median_window: 2\n"),
            Errors{"bias.median_window: given more than once"});
  // The notice comes with the errors: the rename is worth knowing while fixing them.
  EXPECT_EQ(LoadString("bias:\n  median_window: 0\n").notices.size(), 1u);
}

TEST(ConfigLoad, ARenamedKeyUnderBothNamesIsAnErrorNamingBoth) {
  EXPECT_EQ(ErrorsOf("bias:\n  median_window: 512\n  rest_window: 1024\n"),
            Errors{"bias.median_window and bias.rest_window: the same key (bias.median_window is "
                   "its old name); give only bias.rest_window"});
  EXPECT_EQ(ErrorsOf("bias:\n  rest_window: 1024\nbias.median_window: 512\n"),
            Errors{"bias.rest_window and bias.median_window: the same key (bias.median_window is "
                   "its old name); give only bias.rest_window"});
  EXPECT_FALSE(LoadString("bias:\n  median_window: 512\n  rest_window: 512\n").ok);
}

TEST(ConfigLoad, ReportsSyntaxErrorWithLineAndColumn) {
  const Errors errors = ErrorsOf("gate:\n  max_gap_s: 0.1\n  accel_range_m_s2: [1, 2\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("line 4, column 1: YAML syntax error: ", 0), 0u) << errors[0];

  const Errors tab = ErrorsOf("gate:\n  max_gap_s: 0.1\n bad: : x\n");
  ASSERT_EQ(tab.size(), 1u);
  EXPECT_EQ(tab[0].rfind("line 3, column ", 0), 0u) << tab[0];
  EXPECT_NE(tab[0].find("YAML syntax error"), std::string::npos) << tab[0];
}

TEST(ConfigLoad, RejectsRootThatIsNotAMapping) {
  EXPECT_EQ(ErrorsOf("- a\n- b\n"),
            Errors{"line 1, column 1: must be a mapping of sections, not [a, b]"});
  EXPECT_EQ(ErrorsOf("a: 1\n---\nb: 2\n"),
            Errors{"holds more than one YAML document ('---', or a line starting with ','); a "
                   "configuration is one"});
}

TEST(ConfigLoad, ReadsFile) {
  const std::string path =
      WriteTempFile("imupos_config_test_read.yaml", "bias:\n  rest_window: 5\n");
  const LoadResult result = LoadFile(path);
  ASSERT_TRUE(result.ok) << DescribeErrors(result);
  EXPECT_EQ(result.config.estimator.bias.rest_window, 5);
  std::remove(path.c_str());
}

TEST(ConfigLoad, ReportsMissingFileWithPath) {
  const std::string path = ::testing::TempDir() + "imupos_no_such_dir/imupos.yaml";
  const LoadResult result = LoadFile(path);
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.errors,
            Errors{"cannot read config file " + path + ": No such file or directory"});
}

TEST(ConfigLoad, ReportsUnreadableFileWithPath) {
  const std::string path = ::testing::TempDir();  // a directory opens but cannot be read
  const LoadResult result = LoadFile(path);
  EXPECT_FALSE(result.ok);
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(result.errors[0].rfind("cannot read config file " + path + ": ", 0), 0u)
      << result.errors[0];
}

TEST(ConfigLoad, PrefixesSyntaxErrorInFileWithPath) {
  const std::string path = WriteTempFile("imupos_config_test_syntax.yaml", "gate: [\n");
  const LoadResult result = LoadFile(path);
  ASSERT_EQ(result.errors.size(), 1u);
  EXPECT_EQ(result.errors[0].rfind(path + ": line ", 0), 0u) << result.errors[0];
  std::remove(path.c_str());
}

TEST(ConfigLoad, StringKeyTakesAnyTextOrNothing) {
  const LoadResult quoted = LoadString("service:\n  qos_profile_file: \"a \\\"b\\\" #c.xml\"\n");
  ASSERT_TRUE(quoted.ok) << DescribeErrors(quoted);
  EXPECT_EQ(quoted.config.service.qos_profile_file, "a \"b\" #c.xml");
  const LoadResult empty = LoadString("service:\n  qos_profile_file:\n");
  ASSERT_TRUE(empty.ok) << DescribeErrors(empty);
  EXPECT_EQ(empty.config.service.qos_profile_file, "");
}

TEST(ConfigLoad, DdsInterfacesTakeIpv4AddressesAndRefuseAnythingElseNamingKeyValueAndRule) {
  const LoadResult loaded = LoadString("service:\n  dds_interfaces: 192.168.1.20, 127.0.0.1\n");
  ASSERT_TRUE(loaded.ok) << DescribeErrors(loaded);
  EXPECT_EQ(DdsInterfaces(loaded.config.service),
            (std::vector<std::string>{"192.168.1.20", "127.0.0.1"}));
  EXPECT_TRUE(DdsInterfaces(Config{}.service).empty()) << "the default is no allow-list";
  const std::string rule =
      ": must be IPv4 addresses of this host's interfaces (a.b.c.d, not 0.0.0.0, multicast or "
      "broadcast), comma-separated, or empty: ";
  EXPECT_EQ(
      ErrorsOf("service:\n  dds_interfaces: eth0\n"),
      Errors{"service.dds_interfaces = eth0" + rule + "'eth0' is not an IPv4 address a.b.c.d"});
  EXPECT_EQ(ErrorsOf("service:\n  dds_interfaces: 10.0.0.1, 0.0.0.0\n"),
            Errors{"service.dds_interfaces = 10.0.0.1, 0.0.0.0" + rule +
                   "'0.0.0.0' is every interface, not one"});
  EXPECT_EQ(ErrorsOf("service:\n  dds_interfaces: 239.255.0.1\n"),
            Errors{"service.dds_interfaces = 239.255.0.1" + rule +
                   "'239.255.0.1' is a multicast address"});
}

TEST(ConfigErrors, DescribeWritesOneErrorPerLine) {
  const LoadResult result = LoadString("a: 1\nb: 2\n");
  EXPECT_EQ(DescribeErrors(result), "a: unknown key\nb: unknown key\n");
  EXPECT_EQ(DescribeErrors(LoadString("")), "");
}

}  // namespace
}  // namespace imupos::config
