// DDS Security's files (imupos/dds/security.hpp): the layout of scripts/security.sh, the
// participant properties of the three builtin plugins, and the checks that name a bad file
// before Fast DDS sees it. The keys are made at test time by scripts/security.sh (openssl).
#include "imupos/dds/security.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace imupos::dds {
namespace {

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// One set of keys for the whole suite: scripts/security.sh takes a second.
class SecurityFilesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new std::string(::testing::TempDir() + "imupos_dds_security_" + std::to_string(::getpid()));
    const std::string command = "rm -rf '" + *dir_ + "' && " + IMUPOS_SOURCE_DIR +
                                "/scripts/security.sh --out '" + *dir_ +
                                "' --devices 1 --days 2 > /dev/null";
    made_ = std::system(command.c_str()) == 0;
  }
  static void TearDownTestSuite() {
    std::system(("rm -rf '" + *dir_ + "'").c_str());
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(made_) << "scripts/security.sh failed"; }

  static std::string* dir_;
  static bool made_;
};
std::string* SecurityFilesTest::dir_ = nullptr;
bool SecurityFilesTest::made_ = false;

TEST(SecurityFiles, InDirFollowsTheLayoutOfTheScript) {
  const SecurityFiles f = SecurityFilesInDir("/k", "device-0");
  EXPECT_TRUE(f.enabled);
  EXPECT_EQ(f.identity_ca, "/k/identity_ca.pem");
  EXPECT_EQ(f.permissions_ca, "/k/permissions_ca.pem");
  EXPECT_EQ(f.governance, "/k/governance.p7s");
  EXPECT_EQ(f.identity_certificate, "/k/device-0/cert.pem");
  EXPECT_EQ(f.private_key, "/k/device-0/key.pem");
  EXPECT_EQ(f.permissions, "/k/device-0/permissions.p7s");
}

TEST(SecurityFiles, PropertiesNameTheThreeBuiltinPluginsAndEveryFileAsAnAbsoluteUri) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  AddSecurityProperties(SecurityFilesInDir("/k", "service"), &qos);
  std::map<std::string, std::string> p;
  // The dds.sec.* ones: a default QoS has properties of its own (fastdds.physical_data.*).
  for (const auto& property : qos.properties().properties()) {
    if (property.name().rfind("dds.sec.", 0) == 0) p[property.name()] = property.value();
  }
  const std::map<std::string, std::string> expected = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "file:///k/identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "file:///k/service/cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "file:///k/service/key.pem"},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", "file:///k/permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", "file:///k/governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions",
       "file:///k/service/permissions.p7s"},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  EXPECT_EQ(p, expected);
}

TEST(SecurityFiles, NotEnabledAddsNothingAndChecksNothing) {
  SecurityFiles f = SecurityFilesInDir("/no/such/dir", "x");
  f.enabled = false;
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const std::size_t before = qos.properties().properties().size();
  AddSecurityProperties(f, &qos);
  EXPECT_EQ(qos.properties().properties().size(), before);
  EXPECT_TRUE(CheckSecurityFiles(f).empty());
  EXPECT_TRUE(VerifySecurityFiles(f).empty());
}

TEST(SecurityFiles, ARelativePathBecomesAnAbsoluteUri) {
  const std::string uri = FileUri("keys/ca.pem");
  EXPECT_EQ(uri.rfind("file:///", 0), 0u) << uri;
  EXPECT_EQ(uri.substr(uri.size() - 12), "/keys/ca.pem") << uri;
}

TEST(SecurityFiles, AMissingOrEmptyFileIsNamed) {
  SecurityFiles f = SecurityFilesInDir("/no/such/dir", "device-0");
  f.governance.clear();
  const std::string problems = Joined(CheckSecurityFiles(f));
  EXPECT_NE(problems.find("governance: no file given"), std::string::npos) << problems;
  EXPECT_NE(problems.find("private_key /no/such/dir/device-0/key.pem: cannot be read: No such "
                          "file or directory"),
            std::string::npos)
      << problems;
  EXPECT_EQ(CheckSecurityFiles(f).size(), 6u) << problems;
}

TEST_F(SecurityFilesTest, TheScriptsFilesPassEveryCheck) {
  for (const char* identity : {"service", "device-0", "client-0", "operator", "probe"}) {
    const SecurityFiles f = SecurityFilesInDir(*dir_, identity);
    EXPECT_EQ(Joined(CheckSecurityFiles(f)), "") << identity;
    EXPECT_EQ(Joined(VerifySecurityFiles(f)), "") << identity;
  }
}

TEST_F(SecurityFilesTest, ATamperedPermissionsDocumentIsNamed) {
  SecurityFiles f = SecurityFilesInDir(*dir_, "client-0");
  std::ifstream in(f.permissions);
  std::stringstream text;
  text << in.rdbuf();
  std::string signed_text = text.str();
  const auto at = signed_text.find("<subscribe>");
  ASSERT_NE(at, std::string::npos);
  signed_text.replace(at, 11, "<publish>  ");  // the same length: only the signature tells
  f.permissions = *dir_ + "/tampered.p7s";
  std::ofstream(f.permissions) << signed_text;
  const std::vector<std::string> problems = VerifySecurityFiles(f);
  ASSERT_EQ(problems.size(), 1u) << Joined(problems);
  EXPECT_EQ(problems[0].rfind("permissions " + f.permissions +
                                  ": its signature does not verify against the permissions CA",
                              0),
            0u)
      << problems[0];
}

TEST_F(SecurityFilesTest, AnotherIdentitysKeyAndADocumentSignedByTheWrongCaAreNamed) {
  SecurityFiles f = SecurityFilesInDir(*dir_, "device-0");
  f.private_key = *dir_ + "/client-0/key.pem";
  f.governance = *dir_ + "/identity_ca.pem";  // not S/MIME at all
  f.permissions_ca = *dir_ + "/identity_ca.pem";
  const std::string problems = Joined(VerifySecurityFiles(f));
  EXPECT_NE(problems.find("private_key " + f.private_key +
                          ": is not the key of "
                          "identity_certificate"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("governance " + f.governance + ": is not an S/MIME signed document"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("permissions " + f.permissions + ": its signature does not verify"),
            std::string::npos)
      << problems;
}

// A governance signed by the right CA that asks for RTPS protection: Fast DDS 2.9.1 would take
// it and abort later, under load, when a protected message fills its buffer.
TEST_F(SecurityFilesTest, AGovernanceAskingForRtpsProtectionIsRefusedNamingTheKindAndTheRule) {
  SecurityFiles f = SecurityFilesInDir(*dir_, "service");
  std::ifstream in(*dir_ + "/governance.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string none = "<rtps_protection_kind>NONE</rtps_protection_kind>";
  const auto at = xml.find(none);
  ASSERT_NE(at, std::string::npos) << "scripts/security.sh asks for RTPS protection";
  for (const char* kind : {"ENCRYPT", "SIGN"}) {
    SCOPED_TRACE(kind);
    std::string asking = xml;
    asking.replace(at, none.size(),
                   std::string("<rtps_protection_kind> ") + kind + " </rtps_protection_kind>");
    const std::string xml_path = *dir_ + "/governance_rtps.xml";
    std::ofstream(xml_path) << asking;
    f.governance = *dir_ + "/governance_rtps_" + kind + ".p7s";
    const std::string sign =
        "openssl smime -sign -text -in '" + xml_path + "' -out '" + f.governance + "' -signer '" +
        *dir_ + "/permissions_ca.pem' -inkey '" + *dir_ + "/ca/permissions_ca.key.pem'";
    ASSERT_EQ(std::system(sign.c_str()), 0) << sign;
    const std::vector<std::string> problems = VerifySecurityFiles(f);
    ASSERT_EQ(problems.size(), 1u) << Joined(problems);
    EXPECT_EQ(problems[0].rfind("governance " + f.governance + ": rtps_protection_kind " + kind +
                                    ": must be NONE: Fast DDS 2.9.1 aborts",
                                0),
              0u)
        << problems[0];
  }
}

TEST_F(SecurityFilesTest, ACertificateOfAnotherCaIsNamed) {
  SecurityFiles f = SecurityFilesInDir(*dir_, "device-0");
  f.identity_ca = *dir_ + "/permissions_ca.pem";
  const std::string problems = Joined(VerifySecurityFiles(f));
  EXPECT_NE(problems.find("identity_certificate " + f.identity_certificate +
                          ": does not verify against identity_ca " + f.identity_ca),
            std::string::npos)
      << problems;
}

}  // namespace
}  // namespace imupos::dds
