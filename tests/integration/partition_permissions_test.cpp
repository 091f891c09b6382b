// What Fast DDS 2.9.1's builtin access control enforces about partitions (docs/security.md,
// "Binding a device id to a device identity"): a device whose signed permissions grant
// imupos/imu in partition device/headset-0 only gets a writer in that partition and none in
// another, in no partition, or in a pattern. Keys are made at run time by scripts/security.sh
// (device-0's permissions edited and signed again with --resign), the participant on the tests'
// DDS profile (loopback) and a domain of its own. The writers are made in this process: this
// measures the local check (check_create_datawriter); a remote writer is judged by the same rule
// against the permissions its participant presented (check_remote_datawriter), which a process
// cannot be made to announce differently without changing Fast DDS.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "imupos/dds/participant.hpp"
#include "imupos/dds/security.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "itest_common.hpp"

namespace imupos::itest {
namespace {

namespace fdds = eprosima::fastdds::dds;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A secured participant of one identity with a topic imupos/imu; writers in given partitions.
class SecuredDevice {
 public:
  SecuredDevice(int domain, const dds::SecurityFiles& files) {
    dds::LoadQosProfiles(dds::DefaultQosFile());
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile(
                  dds::ParticipantProfileName(TestDdsProfile()), qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    dds::AddSecurityProperties(files, &qos);
    participant_ = factory->create_participant(domain, qos);
    if (participant_ == nullptr) return;
    fdds::TypeSupport type(new msg::ImuPubSubType());
    type.register_type(participant_);
    topic_ =
        participant_->create_topic(dds::kImuTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  ~SecuredDevice() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool up() const { return participant_ != nullptr && topic_ != nullptr; }

  // Whether a writer of imupos/imu is made in a publisher of that partition ("": none).
  bool WriterIn(const std::string& partition) {
    fdds::PublisherQos qos;
    if (!partition.empty()) qos.partition().push_back(partition.c_str());
    fdds::Publisher* publisher = participant_->create_publisher(qos);
    if (publisher == nullptr) return false;
    return publisher->create_datawriter(topic_, fdds::DATAWRITER_QOS_DEFAULT) != nullptr;
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
};

TEST(PartitionPermissions, ADeviceGrantedOnePartitionGetsNoWriterInAnotherOrInNone) {
  const std::string dir = std::string(IMUPOS_ITEST_WORK_DIR) + "/PartitionPermissions";
  const std::string keys = dir + "/keys";
  const std::string script = std::string(IMUPOS_SOURCE_DIR) + "/scripts/security.sh";
  ASSERT_EQ(std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str()), 0);
  ASSERT_EQ(std::system((script + " --out '" + keys + "' --devices 2 --clients 1 --days 2 > '" +
                         dir + "/keys.log' 2>&1")
                            .c_str()),
            0)
      << ReadFile(dir + "/keys.log");
  // device-0 may publish its topics in partition device/headset-0 only; device-1 is unchanged.
  const std::string permissions = keys + "/device-0/permissions.xml";
  std::string xml = ReadFile(permissions);
  const std::string topics_end = "</topics></publish>";
  const std::size_t at = xml.find(topics_end);
  ASSERT_NE(at, std::string::npos) << xml;
  xml.insert(at + std::string("</topics>").size(),
             "<partitions><partition>device/headset-0</partition></partitions>");
  std::ofstream(permissions) << xml;
  ASSERT_EQ(
      std::system(
          (script + " --out '" + keys + "' --resign > '" + dir + "/resign.log' 2>&1").c_str()),
      0)
      << ReadFile(dir + "/resign.log");
  ASSERT_NE(ReadFile(keys + "/device-0/permissions.p7s").find("device/headset-0"),
            std::string::npos);

  const int domain = PickFreeDomain();
  ASSERT_GE(domain, 0);
  {
    SecuredDevice device(domain, dds::SecurityFilesInDir(keys, "device-0"));
    ASSERT_TRUE(device.up()) << "device-0's participant was not made (permissions refused?)";
    EXPECT_TRUE(device.WriterIn("device/headset-0"));
    EXPECT_FALSE(device.WriterIn("device/headset-1")) << "another device's partition";
    EXPECT_FALSE(device.WriterIn("")) << "no partition (the default one)";
    EXPECT_FALSE(device.WriterIn("device/*")) << "a pattern covering every device";
  }
  {
    // The control: a device whose grant names no partition writes in none, as every device
    // does today, so the refusals above are the partition's.
    SecuredDevice device(domain, dds::SecurityFilesInDir(keys, "device-1"));
    ASSERT_TRUE(device.up());
    EXPECT_TRUE(device.WriterIn(""));
  }
  EXPECT_TRUE(
      WaitUntil([&] { return ShmPortFilesOfDomain(domain).empty(); }, std::chrono::seconds(10)));
}

}  // namespace
}  // namespace imupos::itest
