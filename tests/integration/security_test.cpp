// DDS Security through real processes (docs/security.md): imupos-service with its security
// section, imupos-headset and imupos-listen with --security-dir/--identity, and this process's
// collector with an identity of its own. Each test makes its keys at run time with
// scripts/security.sh into its work directory (never committed), on a domain of its own and the
// tests' DDS profile (loopback). Handshakes take time under load: every wait is on an event.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "imupos/dds/security.hpp"
#include "itest_common.hpp"

namespace imupos::itest {
namespace {

using std::chrono::seconds;

// A handshake under a busy machine: generous, and only ever the bound of a wait on an event.
constexpr auto kMatchBound = seconds(60);

bool FileExistsAt(const std::string& path) { return std::ifstream(path).good(); }

class SecurityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::string(IMUPOS_ITEST_WORK_DIR) + "/" + info->name();
    keys_ = dir_ + "/keys";
    ASSERT_EQ(std::system(("rm -rf '" + dir_ + "' && mkdir -p '" + dir_ + "'").c_str()), 0);
    MakeKeys(keys_);
    domain_ = PickFreeDomain();
    ASSERT_GE(domain_, 0);
  }

  void TearDown() override {
    collector_.reset();
    clients_.clear();
    if (service_ && service_->running()) {
      EXPECT_EQ(service_->Stop(), 0) << service_->Log();
    }
    if (HasFailure() && service_) {
      const std::string log = service_->Log();
      std::cerr << "--- service log, last part ---\n"
                << log.substr(log.size() > 6000 ? log.size() - 6000 : 0) << "\n";
    }
    service_.reset();
    std::string shm_left;
    EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain_, seconds(5), &shm_left))
        << "shared-memory ports of domain " << domain_ << " left open: " << shm_left;
  }

  // scripts/security.sh into dir: `devices` devices, one pose client, the service, an operator.
  static void MakeKeys(const std::string& dir, int devices = 1) {
    const std::string command = std::string(IMUPOS_SOURCE_DIR) + "/scripts/security.sh --out '" +
                                dir + "' --devices " + std::to_string(devices) +
                                " --clients 1 --days 2 > '" + dir + ".log' 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0)
        << "scripts/security.sh failed: see " << dir << ".log";
  }

  // The configuration of a secured service whose permissions are `permissions` (default: the
  // service's own); secured false: an open one.
  std::string WriteServiceConfig(const std::string& permissions = "", bool secured = true) {
    const std::string path = dir_ + "/service.yaml";
    const std::string me = keys_ + "/service/";
    std::ofstream(path) << "service:\n  domain_id: " << domain_
                        << "\n  dds_profile: " << TestDdsProfile()
                        << "\n  status_period_s: 0.2\n  stale_after_s: 1.0\n"
                        << "  release_after_s: 3600\n"
                        << "security:\n  enabled: " << (secured ? "true" : "false")
                        << "\n  identity_ca: " << keys_
                        << "/identity_ca.pem\n  identity_certificate: " << me
                        << "cert.pem\n  private_key: " << me
                        << "key.pem\n  permissions_ca: " << keys_
                        << "/permissions_ca.pem\n  governance: " << keys_
                        << "/governance.p7s\n  permissions: "
                        << (permissions.empty() ? me + "permissions.p7s" : permissions) << "\n";
    return path;
  }

  // Starts the secured service and a collector with the pose client's identity, and waits for
  // the first status to reach the collector (authentication done both ways). secured false: an
  // open service and collector (the keys unused).
  void StartSecuredService(bool secured = true) {
    service_id_ = "itest-sec-" + std::to_string(getpid());
    service_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{IMUPOS_SERVICE_EXE, "--config", WriteServiceConfig("", secured),
                                 "--service-id", service_id_},
        dir_ + "/service.log");
    collector_ = std::make_unique<Collector>(
        domain_, true, service_id_,
        secured ? dds::SecurityFilesInDir(keys_, "client-0") : dds::SecurityFiles{});
    ASSERT_TRUE(
        WaitUntil([&] { return collector_->HasStatus() || !service_->running(); }, kMatchBound));
    ASSERT_TRUE(service_->running()) << service_->Log();
  }

  // The DDS options of a client: the domain, the tests' profile, and --security-dir keys
  // --identity identity (none when identity is empty: an open participant).
  std::vector<std::string> DdsArgs(const std::string& identity,
                                   const std::string& keys = "") const {
    std::vector<std::string> args = {"--domain", std::to_string(domain_), "--dds-profile",
                                     TestDdsProfile()};
    if (!identity.empty()) {
      args.insert(args.end(),
                  {"--security-dir", keys.empty() ? keys_ : keys, "--identity", identity});
    }
    return args;
  }

  // imupos-headset sending the 1 m forward-and-back move of device `device` at 10x real time in
  // batches of 10, waiting up to wait_s for the service's reader; extra: more of its options.
  // It waits when its history is full: the tests count every reading, and a service kept off
  // the CPU under load must not make the headset overwrite readings not yet delivered.
  ChildProcess& StartHeadset(const std::string& device, const std::vector<std::string>& dds,
                             const std::string& wait_s,
                             const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {IMUPOS_HEADSET_EXE,
                                     "--scenario",
                                     "forward_back_1m",
                                     "--device-id",
                                     device,
                                     "--speed",
                                     "10",
                                     "--batch",
                                     "10",
                                     "--wait",
                                     wait_s,
                                     "--ack-wait",
                                     "60",
                                     "--wait-when-full"};
    argv.insert(argv.end(), dds.begin(), dds.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return StartClient(argv, "headset-" + device);
  }

  ChildProcess& StartClient(const std::vector<std::string>& argv, const std::string& name) {
    clients_.push_back(std::make_unique<ChildProcess>(
        argv, dir_ + "/" + name + std::to_string(clients_.size()) + ".log"));
    return *clients_.back();
  }

  // Waits until the service has handled the device's last reading (it is stale: silent for
  // service.stale_after_s) and this process has the pose of that reading (reliable, in order:
  // no pose of the device arrives after it). False when the bound passes first.
  bool WaitUntilServed(const std::string& device) {
    return WaitUntil(
        [&] {
          const msg::DeviceStatus d = collector_->DeviceStatus(device);
          if (d.device_id().to_string() != device || !d.stale()) return false;
          const std::vector<msg::Pose> poses = collector_->Poses(device);
          return !poses.empty() && poses.back().t_ns() == d.last_t_ns() &&
                 d.poses_published() == d.accepted();
        },
        kMatchBound);
  }

  // Whether the last status lists the device.
  bool StatusHas(const std::string& device) const {
    return collector_->DeviceStatus(device).device_id().to_string() == device;
  }

  std::string dir_;
  std::string keys_;
  int domain_ = -1;
  std::string service_id_;
  std::unique_ptr<ChildProcess> service_;
  std::unique_ptr<Collector> collector_;
  std::vector<std::unique_ptr<ChildProcess>> clients_;
};

TEST_F(SecurityTest, SecuredServiceHeadsetAndListenerExchangePoses) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  const std::string status = dir_ + "/listen.tsv";
  std::vector<std::string> listen = {IMUPOS_LISTEN_EXE, "--status", status, "--period", "1"};
  const std::vector<std::string> listen_dds = DdsArgs("client-0");
  listen.insert(listen.end(), listen_dds.begin(), listen_dds.end());
  ChildProcess& listener = StartClient(listen, "listen");
  ChildProcess& headset = StartHeadset("headset-0", DdsArgs("device-0"), "60");
  ASSERT_EQ(headset.Wait(std::chrono::seconds(120)), 0) << headset.Log();
  EXPECT_NE(headset.Log().find(", acknowledged"), std::string::npos) << headset.Log();

  // Every reading sent reached the service (decrypted and handed to the estimator, or counted
  // as dropped by its queue under load), and its poses reached both secured subscribers.
  ASSERT_TRUE(WaitUntilServed("headset-0"));
  const msg::DeviceStatus d = collector_->DeviceStatus("headset-0");
  EXPECT_EQ(d.received() + d.queue_dropped(), 17001u);
  EXPECT_GT(d.accepted(), 0u);
  EXPECT_GT(collector_->PoseCount("headset-0"), 0u);
  listener.Signal(SIGINT);
  ASSERT_EQ(listener.Wait(seconds(30)), 0) << listener.Log();
  const std::string tsv = ReadFile(status);
  EXPECT_NE(StatusValue(tsv, "statuses_received"), "0") << tsv;
  const std::string poses = StatusValue(tsv, "listen.poses.headset-0");
  ASSERT_FALSE(poses.empty()) << tsv;
  EXPECT_GT(std::stoull(poses), 0u) << tsv;
}

TEST_F(SecurityTest, AParticipantWithoutAValidIdentityMatchesNothing) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  // Valid-looking keys of another CA: authentication fails against this deployment's.
  const std::string stranger_keys = dir_ + "/stranger";
  ASSERT_NO_FATAL_FAILURE(MakeKeys(stranger_keys));

  // Subscribers: an open listener and one with the stranger's pose client identity.
  const std::string open_status = dir_ + "/open.tsv";
  const std::string stranger_status = dir_ + "/stranger.tsv";
  std::vector<std::string> open_listen = {IMUPOS_LISTEN_EXE, "--status", open_status};
  std::vector<std::string> stranger_listen = {IMUPOS_LISTEN_EXE, "--status", stranger_status};
  const std::vector<std::string> open_dds = DdsArgs("");
  const std::vector<std::string> stranger_dds = DdsArgs("client-0", stranger_keys);
  open_listen.insert(open_listen.end(), open_dds.begin(), open_dds.end());
  stranger_listen.insert(stranger_listen.end(), stranger_dds.begin(), stranger_dds.end());
  ChildProcess& open_listener = StartClient(open_listen, "listen-open");
  ChildProcess& stranger_listener = StartClient(stranger_listen, "listen-stranger");

  // Publishers: an open headset and the stranger's device; neither's writer finds a reader.
  ChildProcess& open_headset = StartHeadset("open-0", DdsArgs(""), "10");
  // In its identity's own partition: the writer is made, only authentication fails.
  ChildProcess& stranger_headset = StartHeadset("stranger-0", DdsArgs("device-0", stranger_keys),
                                                "10", {"--partition", "device/headset-0"});
  EXPECT_EQ(open_headset.Wait(seconds(60)), 1) << open_headset.Log();
  EXPECT_NE(open_headset.Log().find("no reader"), std::string::npos) << open_headset.Log();
  EXPECT_EQ(stranger_headset.Wait(seconds(60)), 1) << stranger_headset.Log();

  // A secured device's readings flow meanwhile: the strangers are not missing them by chance.
  ChildProcess& headset = StartHeadset("headset-0", DdsArgs("device-0"), "60");
  ASSERT_EQ(headset.Wait(seconds(120)), 0) << headset.Log();
  ASSERT_TRUE(WaitUntil([&] { return collector_->PoseCount("headset-0") > 0; }, kMatchBound));
  ASSERT_TRUE(WaitUntil([&] { return StatusHas("headset-0"); }, kMatchBound));
  EXPECT_FALSE(StatusHas("open-0"));
  EXPECT_FALSE(StatusHas("stranger-0"));
  EXPECT_EQ(collector_->LastStatus().devices_created(), 1u);

  for (ChildProcess* listener : {&open_listener, &stranger_listener}) {
    listener->Signal(SIGINT);
    EXPECT_EQ(listener->Wait(seconds(30)), 0) << listener->Log();
  }
  for (const std::string& path : {open_status, stranger_status}) {
    const std::string tsv = ReadFile(path);
    SCOPED_TRACE(path + ":\n" + tsv);
    EXPECT_EQ(StatusValue(tsv, "statuses_received"), "0");
    EXPECT_EQ(StatusValue(tsv, "listen.poses.headset-0"), "");
  }
}

TEST_F(SecurityTest, AReadOnlyPoseClientCannotPublishReadings) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  ChildProcess& device = StartHeadset("headset-0", DdsArgs("device-0"), "60");
  ASSERT_EQ(device.Wait(seconds(120)), 0) << device.Log();
  ASSERT_TRUE(WaitUntilServed("headset-0"));
  const std::size_t poses = collector_->PoseCount("headset-0");
  const msg::DeviceStatus before = collector_->DeviceStatus("headset-0");

  // The pose client's identity (client-0: reads pose, bias, stillness and status only) trying
  // to publish readings, for the same device and for a new one.
  ChildProcess& same = StartHeadset("headset-0", DdsArgs("client-0"), "10");
  ChildProcess& other = StartHeadset("intruder-0", DdsArgs("client-0"), "10");
  for (ChildProcess* p : {&same, &other}) {
    const int code = p->Wait(seconds(60));
    // Access control refuses its writer: either at creation (3, DDS set-up failed) or it
    // never matches the service's reader (1).
    EXPECT_TRUE(code == 1 || code == 3) << code << "\n" << p->Log();
    EXPECT_EQ(p->Log().find(", acknowledged"), std::string::npos) << p->Log();
  }

  // Several statuses later the service's counts and outputs are those of before.
  const std::uint64_t statuses = collector_->StatusCount();
  ASSERT_TRUE(WaitUntil([&] { return collector_->StatusCount() >= statuses + 5; }, kMatchBound));
  const msg::DeviceStatus after = collector_->DeviceStatus("headset-0");
  EXPECT_EQ(after.received(), before.received());
  EXPECT_EQ(after.accepted(), before.accepted());
  EXPECT_EQ(after.writer_changes(), before.writer_changes());
  EXPECT_EQ(after.foreign_readings(), 0u);
  EXPECT_EQ(after.poses_published(), before.poses_published());
  EXPECT_EQ(collector_->PoseCount("headset-0"), poses);
  EXPECT_FALSE(StatusHas("intruder-0"));
  EXPECT_EQ(collector_->LastStatus().devices_created(), 1u);
  EXPECT_EQ(collector_->LastStatus().samples_refused(), 0u);
}

TEST_F(SecurityTest, ARevokedDeviceMatchesNothingOnceTheOthersHaveTheNewFiles) {
  // Two devices; device-1 is lost with everything it carried (a copy of the directory as it
  // was), then revoked: a new permissions CA signs what remains.
  ASSERT_EQ(std::system(("rm -rf '" + keys_ + "'").c_str()), 0);
  ASSERT_NO_FATAL_FAILURE(MakeKeys(keys_, 2));
  const std::string lost = dir_ + "/lost";
  ASSERT_EQ(std::system(("cp -a '" + keys_ + "' '" + lost + "'").c_str()), 0);
  ASSERT_EQ(std::system((std::string(IMUPOS_SOURCE_DIR) + "/scripts/security.sh --out '" + keys_ +
                         "' --revoke device-1 > '" + dir_ + "/revoke.log' 2>&1")
                            .c_str()),
            0);
  EXPECT_FALSE(FileExistsAt(keys_ + "/device-1/cert.pem"));

  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  // The lost headset, with its still valid certificate and its old permissions: no match.
  ChildProcess& stolen = StartHeadset("headset-1", DdsArgs("device-1", lost), "10");
  EXPECT_EQ(stolen.Wait(seconds(60)), 1) << stolen.Log();
  EXPECT_NE(stolen.Log().find("no reader"), std::string::npos) << stolen.Log();
  // The remaining device, with the re-signed files: served.
  ChildProcess& kept = StartHeadset("headset-0", DdsArgs("device-0"), "60");
  ASSERT_EQ(kept.Wait(seconds(120)), 0) << kept.Log();
  ASSERT_TRUE(WaitUntilServed("headset-0"));
  EXPECT_FALSE(StatusHas("headset-1"));
  EXPECT_EQ(collector_->LastStatus().devices_created(), 1u);
}

TEST_F(SecurityTest, ATamperedPermissionsFileStopsStartupNamingTheFile) {
  // The service's signed permissions with one topic renamed in the signed text.
  const std::string tampered = dir_ + "/tampered_permissions.p7s";
  std::string text = ReadFile(keys_ + "/service/permissions.p7s");
  const std::string::size_type at = text.find("imupos/pose");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "imupos/posX");
  std::ofstream(tampered) << text;

  ChildProcess service({IMUPOS_SERVICE_EXE, "--config", WriteServiceConfig(tampered)},
                       dir_ + "/service.log");
  EXPECT_EQ(service.Wait(seconds(30)), 3);
  const std::string log = service.Log();
  EXPECT_NE(log.find("permissions " + tampered + ": its signature does not verify"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("running on domain"), std::string::npos) << log;

  // A file that is missing is a configuration error, named by its key.
  const std::string missing = dir_ + "/no_such_permissions.p7s";
  ChildProcess absent({IMUPOS_SERVICE_EXE, "--config", WriteServiceConfig(missing)},
                      dir_ + "/service_missing.log");
  EXPECT_EQ(absent.Wait(seconds(30)), 2);
  EXPECT_NE(absent.Log().find("security.permissions = " + missing +
                              ": must be a readable file when security.enabled is true"),
            std::string::npos)
      << absent.Log();
}

// The readings of the forward-and-back move StartHeadset sends (17 s at 1 kHz).
constexpr std::uint64_t kMoveReadings = 17001;

TEST_F(SecurityTest,
       ADeviceIdentityWritingItsOwnIdGetsPosesAndAnotherDevicesIdIsRefusedAndCounted) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  // device-0 (bound to headset-0 by scripts/security.sh) writing its own id, in its partition.
  ChildProcess& own = StartHeadset("headset-0", DdsArgs("device-0"), "60");
  ASSERT_EQ(own.Wait(seconds(120)), 0) << own.Log();
  ASSERT_TRUE(WaitUntilServed("headset-0"));
  const msg::DeviceStatus before = collector_->DeviceStatus("headset-0");
  EXPECT_EQ(before.received() + before.queue_dropped(), kMoveReadings);
  EXPECT_GT(collector_->PoseCount("headset-0"), 0u);
  const std::size_t poses = collector_->PoseCount("headset-0");

  // The same identity writing headset-1's id from its own partition (the only one it may write
  // in): access control lets the writer through, the service refuses every reading.
  ChildProcess& other =
      StartHeadset("headset-1", DdsArgs("device-0"), "60", {"--partition", "device/headset-0"});
  ASSERT_EQ(other.Wait(seconds(120)), 0) << other.Log();
  ASSERT_TRUE(WaitUntil(
      [&] { return collector_->LastStatus().readings_refused_not_partition() >= kMoveReadings; },
      kMatchBound))
      << collector_->LastStatus().readings_refused_not_partition();
  const msg::ServiceStatus s = collector_->LastStatus();
  EXPECT_EQ(s.readings_refused_not_partition(), kMoveReadings);
  EXPECT_EQ(s.readings_refused_unknown_writer(), 0u);
  EXPECT_FALSE(StatusHas("headset-1"));
  EXPECT_EQ(collector_->PoseCount("headset-1"), 0u);
  EXPECT_EQ(s.devices_created(), 1u);
  // headset-0's state is what its own readings made it.
  const msg::DeviceStatus after = collector_->DeviceStatus("headset-0");
  EXPECT_EQ(after.received(), before.received());
  EXPECT_EQ(after.accepted(), before.accepted());
  EXPECT_EQ(after.foreign_readings(), 0u);
  EXPECT_EQ(collector_->PoseCount("headset-0"), poses);
  EXPECT_NE(service_->Log().find("device ids bound to their writers' partitions"),
            std::string::npos);
  EXPECT_NE(service_->Log().find("device id binding: "), std::string::npos) << "warned";
}

TEST_F(SecurityTest, AHeadsetInAPartitionItsIdentityWasNotGrantedGetsNoWriter) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService());
  // device-0 writing headset-1 in headset-1's partition, and in no partition: its own
  // participant's access control refuses the writer (exit 3, DDS set-up failed).
  ChildProcess& other = StartHeadset("headset-1", DdsArgs("device-0"), "10");
  ChildProcess& none = StartHeadset("headset-2", DdsArgs("device-0"), "10", {"--partition", ""});
  for (ChildProcess* p : {&other, &none}) {
    EXPECT_EQ(p->Wait(seconds(60)), 3) << p->Log();
    EXPECT_NE(p->Log().find("not granted"), std::string::npos) << p->Log();
  }
  // Several statuses later the service has seen nothing of either.
  const std::uint64_t statuses = collector_->StatusCount();
  ASSERT_TRUE(WaitUntil([&] { return collector_->StatusCount() >= statuses + 5; }, kMatchBound));
  EXPECT_FALSE(StatusHas("headset-1"));
  EXPECT_FALSE(StatusHas("headset-2"));
  EXPECT_EQ(collector_->LastStatus().devices_created(), 0u);
  EXPECT_EQ(collector_->LastStatus().readings_refused_not_partition(), 0u);
}

TEST_F(SecurityTest, WithoutSecurityReadingsInADevicesPartitionOrInNoneAreServedAlike) {
  ASSERT_NO_FATAL_FAILURE(StartSecuredService(false));
  // Open headsets: one in its own partition (the default), one in none, one writing headset-2
  // from headset-0's partition: without DDS Security partitions prove nothing, nothing is bound.
  ChildProcess& own = StartHeadset("headset-0", DdsArgs(""), "60");
  ChildProcess& none = StartHeadset("headset-1", DdsArgs(""), "60", {"--partition", ""});
  ChildProcess& other =
      StartHeadset("headset-2", DdsArgs(""), "60", {"--partition", "device/headset-0"});
  for (ChildProcess* p : {&own, &none, &other}) ASSERT_EQ(p->Wait(seconds(120)), 0) << p->Log();
  for (const char* device : {"headset-0", "headset-1", "headset-2"}) {
    SCOPED_TRACE(device);
    ASSERT_TRUE(WaitUntilServed(device));
    const msg::DeviceStatus d = collector_->DeviceStatus(device);
    EXPECT_EQ(d.received() + d.queue_dropped(), kMoveReadings);
    EXPECT_GT(collector_->PoseCount(device), 0u);
  }
  EXPECT_EQ(collector_->LastStatus().readings_refused_not_partition(), 0u);
  EXPECT_EQ(service_->Log().find("device ids bound"), std::string::npos);
}

}  // namespace
}  // namespace imupos::itest
