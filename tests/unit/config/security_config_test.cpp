// The security section: off by default, and when enabled every file must be readable at load,
// each failure named by its key, its value and the rule.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "config_test_support.hpp"
#include "imupos/config/config.hpp"

namespace imupos::config {
namespace {

const char* const kFileKeys[] = {"identity_ca",    "identity_certificate", "private_key",
                                 "permissions_ca", "governance",           "permissions"};

class SecurityConfigLoad : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "imupos_security_config_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    ::mkdir(dir_.c_str(), 0700);
    for (const char* key : kFileKeys) std::ofstream(File(key)) << "content of " << key << "\n";
  }

  std::string File(const std::string& key) const { return dir_ + "/" + key + ".pem"; }

  // security: enabled, every file readable, except `key` given as `value` (when key is set).
  std::string Yaml(const std::string& key = "", const std::string& value = "") const {
    std::string yaml = "security:\n  enabled: true\n";
    for (const char* k : kFileKeys) {
      yaml += std::string("  ") + k + ": " + (k == key ? value : File(k)) + "\n";
    }
    return yaml;
  }

  std::string dir_;
};

TEST_F(SecurityConfigLoad, IsOffByDefaultAndThenNeedsNoFile) {
  EXPECT_FALSE(Config{}.security.enabled);
  const LoadResult loaded =
      LoadString("security:\n  enabled: false\n  permissions: /no/such/file.p7s\n");
  ASSERT_TRUE(loaded.ok) << DescribeErrors(loaded);
  EXPECT_EQ(loaded.config.security.permissions, "/no/such/file.p7s");
}

TEST_F(SecurityConfigLoad, DeviceIdsAreBoundByDefaultAndTheBindingCanBeTurnedOff) {
  EXPECT_TRUE(Config{}.security.bind_device_ids);
  const LoadResult on = LoadString(Yaml());
  ASSERT_TRUE(on.ok) << DescribeErrors(on);
  EXPECT_TRUE(on.config.security.bind_device_ids);
  const LoadResult off = LoadString(Yaml() + "  bind_device_ids: false\n");
  ASSERT_TRUE(off.ok) << DescribeErrors(off);
  EXPECT_FALSE(off.config.security.bind_device_ids);
  const LoadResult bad = LoadString(Yaml() + "  bind_device_ids: sometimes\n");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.errors, std::vector<std::string>{
                            "security.bind_device_ids = sometimes: must be true or false"});
}

TEST_F(SecurityConfigLoad, EnabledWithReadableFilesLoadsAndRoundTrips) {
  const LoadResult loaded = LoadString(Yaml());
  ASSERT_TRUE(loaded.ok) << DescribeErrors(loaded);
  EXPECT_TRUE(loaded.config.security.enabled);
  EXPECT_EQ(loaded.config.security.identity_ca, File("identity_ca"));
  EXPECT_EQ(loaded.config.security.identity_certificate, File("identity_certificate"));
  EXPECT_EQ(loaded.config.security.private_key, File("private_key"));
  EXPECT_EQ(loaded.config.security.permissions_ca, File("permissions_ca"));
  EXPECT_EQ(loaded.config.security.governance, File("governance"));
  EXPECT_EQ(loaded.config.security.permissions, File("permissions"));
  // Only the security section differs from the defaults.
  for (const KeySpec& spec : Spec()) {
    if (testing::SectionOf(spec.key) == "security") continue;
    EXPECT_EQ(FormatValue(loaded.config, spec.key), spec.default_value) << spec.key;
  }
  const LoadResult again = LoadString(ToYaml(loaded.config));
  ASSERT_TRUE(again.ok) << DescribeErrors(again);
  EXPECT_EQ(again.config, loaded.config);
}

TEST_F(SecurityConfigLoad, EnabledWithAMissingFileNamesItsKeyValueAndRule) {
  for (const char* key : kFileKeys) {
    SCOPED_TRACE(key);
    const std::string missing = dir_ + "/missing.pem";
    const LoadResult loaded = LoadString(Yaml(key, missing));
    ASSERT_FALSE(loaded.ok);
    ASSERT_EQ(loaded.errors.size(), 1u) << DescribeErrors(loaded);
    EXPECT_EQ(loaded.errors[0], std::string("security.") + key + " = " + missing +
                                    ": must be a readable file when security.enabled is true "
                                    "(No such file or directory)");
  }
}

TEST_F(SecurityConfigLoad, EnabledWithAnEmptyPathOrADirectoryIsRefused) {
  const LoadResult empty = LoadString(Yaml("private_key", "\"\""));
  ASSERT_FALSE(empty.ok);
  ASSERT_EQ(empty.errors.size(), 1u) << DescribeErrors(empty);
  EXPECT_EQ(empty.errors[0],
            "security.private_key = \"\": must name a file when security.enabled is true");

  const LoadResult directory = LoadString(Yaml("governance", dir_));
  ASSERT_FALSE(directory.ok);
  ASSERT_EQ(directory.errors.size(), 1u) << DescribeErrors(directory);
  EXPECT_EQ(directory.errors[0], "security.governance = " + dir_ +
                                     ": must be a readable file when security.enabled is true "
                                     "(not a regular file)");
}

TEST_F(SecurityConfigLoad, EnabledWithoutAnyFileListsEveryKey) {
  const LoadResult loaded = LoadString("security:\n  enabled: true\n");
  ASSERT_FALSE(loaded.ok);
  EXPECT_EQ(loaded.errors.size(), 6u) << DescribeErrors(loaded);
  for (const char* key : kFileKeys) {
    EXPECT_NE(DescribeErrors(loaded).find(std::string("security.") + key + " = \"\": must name"),
              std::string::npos)
        << key << " in:\n"
        << DescribeErrors(loaded);
  }
}

}  // namespace
}  // namespace imupos::config
