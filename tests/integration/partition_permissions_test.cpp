// What Fast DDS 2.9.1 enforces and matches about partitions (docs/security.md, "Binding a device
// id to a device identity"). Secured: the permissions scripts/security.sh makes grant device-0
// imupos/imu in partition device/headset-0 only, so its participant gets a writer in that
// partition and none in another, in no partition, or in a pattern; the service's grant lets it
// read in no partition and in device/*. Unsecured: how a reader in partitions {"", "device/*"}
// (the service's inputs) matches writers in none, in device/x and elsewhere. Keys are made at
// run time, the participants on the tests' DDS profile (loopback) and a domain of their own. The
// writers are made in this process: this measures the local check (check_create_datawriter); a
// remote writer is judged by the same rule against the permissions its participant presented
// (check_remote_datawriter), which a process cannot be made to announce differently without
// changing Fast DDS.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "imupos/dds/participant.hpp"
#include "imupos/dds/partitions.hpp"
#include "imupos/dds/security.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "itest_common.hpp"

namespace imupos::itest {
namespace {

namespace fdds = eprosima::fastdds::dds;

// A participant (secured, or open with default files) with a topic imupos/imu; writers and
// readers in given partitions.
class Device {
 public:
  Device(int domain, const dds::SecurityFiles& files) {
    dds::LoadQosProfiles(dds::DefaultQosFile());
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile(
                  dds::ParticipantProfileName(TestDdsProfile()), qos),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    if (files.enabled) dds::AddSecurityProperties(files, &qos);
    participant_ = factory->create_participant(domain, qos);
    if (participant_ == nullptr) return;
    fdds::TypeSupport type(new msg::ImuPubSubType());
    type.register_type(participant_);
    topic_ =
        participant_->create_topic(dds::kImuTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  }
  ~Device() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  bool up() const { return participant_ != nullptr && topic_ != nullptr; }

  // A writer of imupos/imu in a publisher of that partition ("": none); nullptr when refused.
  fdds::DataWriter* Writer(const std::string& partition) {
    fdds::PublisherQos qos;
    if (!partition.empty()) qos.partition().push_back(partition.c_str());
    fdds::Publisher* publisher = participant_->create_publisher(qos);
    if (publisher == nullptr) return nullptr;
    return publisher->create_datawriter(topic_, fdds::DATAWRITER_QOS_DEFAULT);
  }
  bool WriterIn(const std::string& partition) { return Writer(partition) != nullptr; }

  // A reader of imupos/imu in a subscriber of these partitions; nullptr when refused.
  fdds::DataReader* Reader(const std::vector<std::string>& partitions) {
    fdds::SubscriberQos qos;
    for (const std::string& p : partitions) qos.partition().push_back(p.c_str());
    fdds::Subscriber* subscriber = participant_->create_subscriber(qos);
    if (subscriber == nullptr) return nullptr;
    return subscriber->create_datareader(topic_, fdds::DATAREADER_QOS_DEFAULT);
  }

 private:
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
};

int MatchedReaders(fdds::DataWriter* writer) {
  fdds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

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
  // scripts/security.sh binds device-I to headset-I: its grant names partition device/headset-I.
  ASSERT_NE(ReadFile(keys + "/device-0/permissions.p7s")
                .find("<partitions><partition>device/headset-0</partition></partitions>"),
            std::string::npos);
  EXPECT_EQ(ReadFile(keys + "/device-0/device_ids"), "headset-0\n");

  const int domain = PickFreeDomain();
  ASSERT_GE(domain, 0);
  {
    Device device(domain, dds::SecurityFilesInDir(keys, "device-0"));
    ASSERT_TRUE(device.up()) << "device-0's participant was not made (permissions refused?)";
    EXPECT_TRUE(device.WriterIn("device/headset-0"));
    EXPECT_FALSE(device.WriterIn("device/headset-1")) << "another device's partition";
    EXPECT_FALSE(device.WriterIn("")) << "no partition (the default one)";
    EXPECT_FALSE(device.WriterIn("device/*")) << "a pattern covering every device";
  }
  {
    // The control: the probe, whose grant names no partition, writes in none, as the
    // benchmarks do, so the refusals above are the partition's.
    Device probe(domain, dds::SecurityFilesInDir(keys, "probe"));
    ASSERT_TRUE(probe.up());
    EXPECT_TRUE(probe.WriterIn(""));
    EXPECT_FALSE(probe.WriterIn("device/headset-0"));
  }
  {
    // The service reads the inputs where the devices and the probe write them.
    Device service(domain, dds::SecurityFilesInDir(keys, "service"));
    ASSERT_TRUE(service.up());
    EXPECT_NE(service.Reader(dds::InputPartitions()), nullptr);
    EXPECT_EQ(service.Reader({"elsewhere"}), nullptr) << "a partition its grant does not name";
  }
  std::string shm_left;
  EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain, std::chrono::seconds(10), &shm_left)) << shm_left;
}

// Unsecured, one participant (matching is local and immediate): the service's input reader in
// {"", "device/*"} matches a writer in no partition (through "") and one in device/headset-0
// (through the pattern), not one in another partition; a reader in no partition (a service of
// before) matches only the writer in none.
TEST(PartitionPermissions, AnInputReaderInNoneAndDeviceStarMatchesWritersInNoneAndInADevicesOwn) {
  const int domain = PickFreeDomain();
  ASSERT_GE(domain, 0);
  {
    Device p(domain, dds::SecurityFiles{});
    ASSERT_TRUE(p.up());
    fdds::DataWriter* none = p.Writer("");
    fdds::DataWriter* own = p.Writer(dds::DevicePartition("headset-0"));
    fdds::DataWriter* other = p.Writer("elsewhere/headset-0");
    ASSERT_TRUE(none != nullptr && own != nullptr && other != nullptr);
    ASSERT_NE(p.Reader(dds::InputPartitions()), nullptr);
    EXPECT_TRUE(WaitUntil([&] { return MatchedReaders(none) == 1 && MatchedReaders(own) == 1; },
                          std::chrono::seconds(10)));
    EXPECT_EQ(MatchedReaders(other), 0);
    ASSERT_NE(p.Reader({}), nullptr);
    EXPECT_TRUE(WaitUntil([&] { return MatchedReaders(none) == 2; }, std::chrono::seconds(10)));
    EXPECT_EQ(MatchedReaders(own), 1);
    EXPECT_EQ(MatchedReaders(other), 0);
  }
  std::string shm_left;
  EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain, std::chrono::seconds(10), &shm_left)) << shm_left;
}

}  // namespace
}  // namespace imupos::itest
