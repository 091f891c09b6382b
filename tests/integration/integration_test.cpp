// Topic-level integration tests: imupos-service runs as its own process, the IMU publishers
// (imupos-itest-pub) in others, and this process subscribes to the outputs. Each test uses its
// own DDS domain, stops every process it started, and checks that the service shut down cleanly
// (exit code 0, no shared-memory file of its own left behind).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "imupos/config/config.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/dds/ros2_convert.hpp"
#include "imupos/dds/shm_clean.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/ros2/ros2_msgsPubSubTypes.h"
#include "imupos/runtime/state_store.hpp"
#include "itest_common.hpp"
#include "loopback_guard.hpp"

namespace imupos::itest {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

// IMUPOS_ITEST_DOMAIN_BASE set: domain base + offset of the test (fixed, for debugging with
// other tools); else a free domain drawn at random.
int Domain(int offset) {
  const char* env = std::getenv("IMUPOS_ITEST_DOMAIN_BASE");
  return env != nullptr ? std::atoi(env) + offset : PickFreeDomain();
}

class ServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::string(IMUPOS_ITEST_WORK_DIR) + "/" + info->name();
    std::system(("rm -rf '" + dir_ + "' && mkdir -p '" + dir_ + "'").c_str());
  }

  void TearDown() override {
    collectors_.clear();
    publishers_.clear();
    if (service_ && service_->running()) StopServiceAndCheckClean();
    service_.reset();
    if (HasFailure() && !service_log_.empty()) {
      std::cerr << "--- service log (" << dir_ << "/service.log), last part ---\n"
                << service_log_.substr(service_log_.size() > 6000 ? service_log_.size() - 6000 : 0)
                << "\n";
    }
    for (const auto& f : service_shm_) {
      EXPECT_TRUE(WaitUntil([&] { return !FileExists(f); }, seconds(5))) << f << " left behind";
    }
    if (domain_ >= 0) {
      std::string shm_left;
      EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain_, seconds(5), &shm_left))
          << "shared-memory ports of domain " << domain_ << " left open: " << shm_left;
    }
  }

  // Writes the configuration, starts the service, and waits until its first status arrives.
  void StartService(int domain_offset, const std::string& service_lines = "",
                    const std::string& other_sections = "",
                    const std::vector<std::string>& env = {},
                    const std::string& status_period_s = "0.2") {
    domain_ = Domain(domain_offset);
    config_path_ = dir_ + "/config.yaml";
    std::ofstream(config_path_) << "service:\n  domain_id: " << domain_
                                << "\n  dds_profile: " << service_dds_profile_
                                << "\n  status_period_s: " << status_period_s
                                << "\n  log_level: info\n"
                                << service_lines << other_sections;
    const config::LoadResult loaded = config::LoadFile(config_path_);
    ASSERT_TRUE(loaded.ok) << config::DescribeErrors(loaded);
    config_ = loaded.config;
    // A status key of its own: a stray service on the domain could not pass for this one.
    service_id_ = "itest-" + std::to_string(getpid()) + "-" + std::to_string(++services_started_);
    const std::vector<std::string> argv = {IMUPOS_SERVICE_EXE, "--config", config_path_,
                                           "--service-id", service_id_};
    service_ = std::make_unique<ChildProcess>(argv, dir_ + "/service.log", env);
    collectors_.push_back(std::make_unique<Collector>(domain_, true, service_id_));
    ASSERT_TRUE(
        WaitUntil([&] { return collector().HasStatus() || !service_->running(); }, seconds(15)));
    ASSERT_TRUE(service_->running()) << service_->Log();
  }

  // Starts the service again on the same domain with the same configuration (after it was
  // stopped or killed), with a status key of its own; the collectors start over with it.
  void RestartService() {
    collectors_.clear();
    service_id_ = "itest-" + std::to_string(getpid()) + "-" + std::to_string(++services_started_);
    const std::vector<std::string> argv = {IMUPOS_SERVICE_EXE, "--config", config_path_,
                                           "--service-id", service_id_};
    service_ = std::make_unique<ChildProcess>(
        argv, dir_ + "/service" + std::to_string(services_started_) + ".log");
    collectors_.push_back(std::make_unique<Collector>(domain_, true, service_id_));
    ASSERT_TRUE(
        WaitUntil([&] { return collector().HasStatus() || !service_->running(); }, seconds(15)));
    ASSERT_TRUE(service_->running()) << service_->Log();
  }

  Collector& collector() { return *collectors_.front(); }

  // The service's DDS profile (StartService): the tests' own unless a test needs another.
  std::string service_dds_profile_ = TestDdsProfile();

  ChildProcess& StartPublisher(const std::vector<StreamSpec>& streams,
                               const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv = {IMUPOS_ITEST_PUB_EXE, "--domain", std::to_string(domain_)};
    for (const auto& s : streams) {
      argv.push_back("--stream");
      argv.push_back(Encode(s));
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    const std::string log = dir_ + "/pub" + std::to_string(publishers_.size()) + ".log";
    publishers_.push_back(std::make_unique<ChildProcess>(argv, log));
    return *publishers_.back();
  }

  void RunPublisher(const std::vector<StreamSpec>& streams,
                    const std::vector<std::string>& extra = {}) {
    ChildProcess& p = StartPublisher(streams, extra);
    const int code = p.Wait(seconds(60));
    ASSERT_EQ(code, 0) << p.Log();
  }

  // Waits until the service has handed every reading of a device to its estimator.
  void WaitProcessed(const std::string& device, std::uint64_t received) {
    ASSERT_TRUE(WaitUntil([&] { return collector().DeviceStatus(device).received() >= received; },
                          seconds(30)))
        << device << ": received " << collector().DeviceStatus(device).received() << " of "
        << received << " (" << collector().StatusCount() << " statuses of " << service_id_
        << ", the last with " << collector().LastStatus().devices().size() << " devices)";
  }

  // The outputs of a device on the topics equal what the same estimator computes offline: every
  // pose (a reliable stream), bit for bit. Bias and stillness are state (keep last 1 per device):
  // a subscriber that stalls may see an update superseded by the next, so every one received
  // must be the expected one of its seq, in order, and the last must be the current one.
  void ExpectOutputs(const std::string& device, const Expected& e, Collector* c = nullptr) {
    Collector& col = c != nullptr ? *c : collector();
    auto last_seq = [](const auto& v) { return v.empty() ? ~0ull : v.back().source_seq(); };
    ASSERT_TRUE(WaitUntil(
        [&] {
          return col.PoseCount(device) >= e.poses.size() &&
                 last_seq(col.Biases(device)) == last_seq(e.biases) &&
                 last_seq(col.Stillness(device)) == last_seq(e.stillness);
        },
        seconds(20)))
        << device << ": poses " << col.PoseCount(device) << "/" << e.poses.size() << ", biases "
        << col.Biases(device).size() << "/" << e.biases.size() << ", stillness "
        << col.Stillness(device).size() << "/" << e.stillness.size();
    const auto poses = col.Poses(device);
    ASSERT_EQ(poses.size(), e.poses.size()) << device;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      ASSERT_EQ(Diff(poses[i], e.poses[i]), "") << device << " pose " << i;
    }
    ASSERT_NO_FATAL_FAILURE(ExpectInOrderSubset(device, col.Biases(device), e.biases, "bias"));
    ASSERT_NO_FATAL_FAILURE(
        ExpectInOrderSubset(device, col.Stillness(device), e.stillness, "stillness"));
  }

  // Each received message equals the expected one with its source_seq, in the expected order.
  template <class T>
  void ExpectInOrderSubset(const std::string& device, const std::vector<T>& received,
                           const std::vector<T>& expected, const char* what) {
    std::size_t j = 0;
    for (const auto& m : received) {
      while (j < expected.size() && expected[j].source_seq() != m.source_seq()) ++j;
      ASSERT_LT(j, expected.size()) << device << " " << what << " seq " << m.source_seq()
                                    << " not expected (or out of order)";
      ASSERT_EQ(Diff(m, expected[j]), "") << device << " " << what << " seq " << m.source_seq();
    }
  }

  // Under a burst: every output received equals the expected one of its seq (the service's
  // writers overwrite what a slow subscriber has not taken yet: they never block), and the
  // last bias and stillness are the current ones.
  void ExpectReceivedSubset(const std::string& device, const Expected& e) {
    ASSERT_FALSE(e.biases.empty());
    ASSERT_TRUE(WaitUntil(
        [&] {
          const auto b = collector().Biases(device);
          const auto st = collector().Stillness(device);
          return !b.empty() && !st.empty() &&
                 b.back().source_seq() == e.biases.back().source_seq() &&
                 st.back().source_seq() == e.stillness.back().source_seq();
        },
        seconds(20)))
        << device << ": the last bias and stillness never arrived";
    const auto poses = collector().Poses(device);
    ASSERT_NO_FATAL_FAILURE(ExpectInOrderSubset(device, poses, e.poses, "pose"));
    ASSERT_NO_FATAL_FAILURE(
        ExpectInOrderSubset(device, collector().Biases(device), e.biases, "bias"));
    ASSERT_NO_FATAL_FAILURE(
        ExpectInOrderSubset(device, collector().Stillness(device), e.stillness, "stillness"));
    std::cout << device << ": " << poses.size() << "/" << e.poses.size() << " poses received\n";
  }

  void ExpectCounters(const std::string& device, const core::SampleCounters& c) {
    const msg::DeviceStatus s = collector().DeviceStatus(device);
    using V = core::SampleVerdict;
    auto rej = [&](V v) { return c.rejected[static_cast<std::size_t>(v)]; };
    EXPECT_EQ(s.received(), c.received) << device;
    EXPECT_EQ(s.accepted(), c.accepted) << device;
    EXPECT_EQ(s.rejected_non_finite(), rej(V::kNonFinite)) << device;
    EXPECT_EQ(s.rejected_out_of_range(), rej(V::kOutOfRange)) << device;
    EXPECT_EQ(s.rejected_time_backwards(), rej(V::kTimeBackwards)) << device;
    EXPECT_EQ(s.rejected_duplicate(), rej(V::kDuplicate)) << device;
    EXPECT_EQ(s.time_gaps(), c.gaps) << device;
  }

  // SIGTERM (or SIGINT); the service must exit 0 and remove its shared-memory segment.
  void StopServiceAndCheckClean(int sig = SIGTERM) {
    // Its own segment and those of the peers it received from (all of this test): each must be
    // gone once every process of the test has stopped (checked in TearDown).
    for (const auto& f : MappedShmFiles(service_->pid())) {
      if (f.find("fastrtps_port") == std::string::npos) service_shm_.push_back(f);
    }
    EXPECT_FALSE(service_shm_.empty()) << "the service maps no shared-memory segment?";
    service_->Signal(sig);
    const int code = service_->Wait(seconds(10));
    service_log_ = service_->Log();
    EXPECT_EQ(code, 0) << "imupos-service did not stop cleanly";
    EXPECT_NE(service_log_.find("stopped cleanly"), std::string::npos);
  }

  std::string dir_;
  std::string config_path_;
  config::Config config_;
  int domain_ = -1;
  std::unique_ptr<ChildProcess> service_;
  std::vector<std::unique_ptr<ChildProcess>> publishers_;
  std::vector<std::unique_ptr<Collector>> collectors_;
  std::string service_log_;
  std::vector<std::string> service_shm_;
  std::string service_id_;
  int services_started_ = 0;
};

StreamSpec Device(const std::string& id, std::uint64_t seed, double roll_deg = 0.0,
                  double pitch_deg = 0.0) {
  StreamSpec s;
  s.device_id = id;
  s.seed = seed;
  s.roll_deg = roll_deg;
  s.pitch_deg = pitch_deg;
  return s;
}

// The clean-up check every DDS test ends with: a port whose listener's lock is gone is an orphan a
// sender re-created (removed, not a failure); a port whose lock stays is one a process left open.
// Made-up files of a free domain: no participant is involved.
TEST(ShmCleanCheck, AnOrphanPortIsRemovedAndAPortWithItsLockLeftIsALeak) {
  const int domain = PickFreeDomain();
  ASSERT_GE(domain, 0);
  const std::string orphan = std::to_string(testing::FirstPortOfDomain(domain) + 11);
  const std::string owned = std::to_string(testing::FirstPortOfDomain(domain) + 13);
  const auto touch = [](const std::string& name) {
    std::ofstream("/dev/shm/" + name) << "x";
    return "/dev/shm/" + name;
  };
  const std::string orphan_port = touch("fastrtps_port" + orphan);
  const std::string orphan_mutex = touch("sem.fastrtps_port" + orphan + "_mutex");
  const std::vector<std::string> owned_files = {touch("fastrtps_port" + owned),
                                                touch("fastrtps_port" + owned + "_el"),
                                                touch("sem.fastrtps_port" + owned + "_mutex")};
  std::vector<std::string> orphans = testing::OrphanShmPortFilesOfDomain(domain);
  std::sort(orphans.begin(), orphans.end());
  EXPECT_EQ(orphans, (std::vector<std::string>{orphan_port, orphan_mutex}));

  std::string left;
  EXPECT_FALSE(ShmOfDomainCleanAfterStop(domain, std::chrono::milliseconds(100), &left));
  EXPECT_NE(left.find(owned_files[1]), std::string::npos) << left;
  EXPECT_TRUE(FileExists(orphan_port)) << "nothing is removed while a port is still owned";

  for (const std::string& f : owned_files) std::remove(f.c_str());
  EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain, std::chrono::milliseconds(100), &left)) << left;
  EXPECT_TRUE(ShmPortFilesOfDomain(domain).empty());
}

// 1. One simulated device: pose, bias and stillness on the topics equal the offline estimate, and
// the poses equal imupos-replay's TRAJ.csv, bit for bit.
TEST_F(ServiceTest, SingleDeviceMatchesOfflineReplay) {
  ASSERT_NO_FATAL_FAILURE(StartService(1));
  const StreamSpec spec = Device("solo", 11, 1.5, -2.0);
  const auto readings = BuildStream(spec);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("solo", readings.size()));
  const Expected e = ComputeExpected("solo", readings, config_);
  ASSERT_FALSE(e.biases.empty());
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("solo", e));
  ExpectCounters("solo", e.counters);
  const msg::DeviceStatus s = collector().DeviceStatus("solo");
  EXPECT_EQ(s.seq_gaps(), 0u);
  EXPECT_EQ(s.seq_missing(), 0u);
  EXPECT_EQ(s.poses_published(), e.poses.size());

#ifdef IMUPOS_REPLAY_EXE
  // The same readings through the offline tool.
  const std::string imu_csv = dir_ + "/IMU.csv";
  const std::string traj_csv = dir_ + "/TRAJ.csv";
  {
    std::ofstream out(imu_csv);
    csv::WriteImuCsvHeader(out);
    for (const auto& r : readings) csv::WriteImuCsvRow(out, r.sample);
  }
  std::vector<core::ImuSample> back;
  std::string error;
  ASSERT_TRUE(csv::ReadImuCsv(imu_csv, &back, &error)) << error;
  ASSERT_EQ(back.size(), readings.size());
  ChildProcess replay(
      {IMUPOS_REPLAY_EXE, "--config", config_path_, "--input", imu_csv, "--output", traj_csv},
      dir_ + "/replay.log");
  ASSERT_EQ(replay.Wait(seconds(60)), 0) << replay.Log();
  std::vector<csv::TrajRow> rows;
  ASSERT_TRUE(csv::ReadTrajCsv(traj_csv, &rows, &error)) << error;
  const auto poses = collector().Poses("solo");
  ASSERT_EQ(rows.size(), poses.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const msg::Pose& p = poses[i];
    const csv::TrajRow& r = rows[i];
    ASSERT_EQ(r.t_s, core::NsToS(p.t_ns())) << i;
    ASSERT_EQ(r.p_nav_m.x(), p.p_nav_m().x()) << i;
    ASSERT_EQ(r.p_nav_m.y(), p.p_nav_m().y()) << i;
    ASSERT_EQ(r.p_nav_m.z(), p.p_nav_m().z()) << i;
    ASSERT_EQ(r.v_nav_m_s.x(), p.v_nav_m_s().x()) << i;
    ASSERT_EQ(r.v_nav_m_s.y(), p.v_nav_m_s().y()) << i;
    ASSERT_EQ(r.v_nav_m_s.z(), p.v_nav_m_s().z()) << i;
    ASSERT_EQ(r.q_nav_body.w(), p.q_nav_body().w()) << i;
    ASSERT_EQ(r.q_nav_body.x(), p.q_nav_body().x()) << i;
    ASSERT_EQ(r.q_nav_body.y(), p.q_nav_body().y()) << i;
    ASSERT_EQ(r.q_nav_body.z(), p.q_nav_body().z()) << i;
    ASSERT_EQ(r.still, p.still()) << i;
  }
  std::cout << "replay: " << rows.size() << " TRAJ rows equal the pose topic bit for bit\n";
#endif
  StopServiceAndCheckClean();
}

// 2. Twenty devices at once (ten on imupos/imu, ten batched on imupos/imu_batch, from two
// publisher processes): each estimated on its own, exactly as offline, and near the truth.
TEST_F(ServiceTest, TwentyDevicesEstimatedIndependently) {
  // Poses at 50 Hz per device (1000/s in all) keep this subscriber's load modest on a busy host;
  // the decimation rule is part of what is checked exactly.
  ASSERT_NO_FATAL_FAILURE(StartService(2, "  pose_rate_hz: 50\n"));
  std::vector<StreamSpec> single;
  std::vector<StreamSpec> batched;
  for (int i = 0; i < 20; ++i) {
    StreamSpec s = Device("dev" + std::to_string(i), 100 + i, 0.5 * (i % 5), -0.4 * (i % 3));
    (i < 10 ? single : batched).push_back(s);
  }
  ChildProcess& a = StartPublisher(single, {"--pace", "2"});
  ChildProcess& b = StartPublisher(batched, {"--pace", "2", "--batch", "8"});
  ASSERT_EQ(a.Wait(seconds(60)), 0) << a.Log();
  ASSERT_EQ(b.Wait(seconds(60)), 0) << b.Log();
  double worst_m = 0.0;
  for (const auto* group : {&single, &batched}) {
    for (const auto& spec : *group) {
      const auto readings = BuildStream(spec);
      ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, readings.size()));
      const Expected e = ComputeExpected(spec.device_id, readings, config_);
      ASSERT_NO_FATAL_FAILURE(ExpectOutputs(spec.device_id, e));
      ExpectCounters(spec.device_id, e.counters);
      const auto poses = collector().Poses(spec.device_id);
      const Eigen::Vector3d p(poses.back().p_nav_m().x(), poses.back().p_nav_m().y(),
                              poses.back().p_nav_m().z());
      const double error_m = (p - FinalTruePosition(spec)).norm();
      worst_m = std::max(worst_m, error_m);
      EXPECT_LT(error_m, 0.25) << spec.device_id << " final position error";
    }
  }
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.devices_active(), 20u);
  EXPECT_EQ(status.devices_refused(), 0u);
  EXPECT_EQ(status.seq_missing_total(), 0u);
  std::cout << "20 devices: worst final position error " << worst_m << " m over 1 m moves\n";
  StopServiceAndCheckClean();
}

// The mount (IMU to the body it is on) through the service: the poses on the topic are the
// body's, double for double what the estimator computes with the same configuration, and away
// from the IMU's by the lever arm.
TEST_F(ServiceTest, AMountedBodysPoseIsPublishedAsTheEstimatorComputesIt) {
  ASSERT_NO_FATAL_FAILURE(
      StartService(24, "", "mount:\n  yaw_deg: 90.0\n  lever_x_m: 0.1\n  lever_z_m: -0.05\n"));
  const StreamSpec spec = Device("head", 21, 2.0, -1.0);
  const auto readings = BuildStream(spec);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "8"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("head", readings.size()));
  const Expected e = ComputeExpected("head", readings, config_);
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("head", e));
  config::Config imu_only = config_;
  imu_only.estimator.mount = core::MountConfig{};
  const Expected imu = ComputeExpected("head", readings, imu_only);
  ASSERT_EQ(imu.poses.size(), e.poses.size());
  const msg::Pose& body = e.poses.back();
  const msg::Pose& sensor = imu.poses.back();
  ASSERT_TRUE(body.valid());
  const double dx = body.p_nav_m().x() - sensor.p_nav_m().x();
  const double dy = body.p_nav_m().y() - sensor.p_nav_m().y();
  const double dz = body.p_nav_m().z() - sensor.p_nav_m().z();
  EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), std::hypot(0.1, 0.05), 1e-9)
      << "the lever arm, turned by the attitude";
  StopServiceAndCheckClean();
}

// 3. A subscriber that joins late receives the current bias and stillness of every device.
TEST_F(ServiceTest, LateJoinerGetsCurrentBiasAndStillness) {
  // Decimated poses (50 Hz from 200 Hz readings): the rule is checked exactly too.
  ASSERT_NO_FATAL_FAILURE(StartService(3, "  pose_rate_hz: 50\n"));
  std::vector<StreamSpec> specs;
  for (int i = 0; i < 8; ++i) specs.push_back(Device("late" + std::to_string(i), 300 + i, i, 0));
  ASSERT_NO_FATAL_FAILURE(RunPublisher(specs, {"--pace", "4"}));
  std::vector<Expected> expected;
  for (const auto& spec : specs) {
    const auto readings = BuildStream(spec);
    ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, readings.size()));
    expected.push_back(ComputeExpected(spec.device_id, readings, config_));
    ASSERT_FALSE(expected.back().biases.empty());
    ASSERT_NO_FATAL_FAILURE(ExpectOutputs(spec.device_id, expected.back()));
  }
  // Joins after everything was published.
  collectors_.push_back(std::make_unique<Collector>(domain_, /*poses=*/false, service_id_));
  Collector& late = *collectors_.back();
  ASSERT_TRUE(WaitUntil(
      [&] { return late.BiasDevices() == specs.size() && late.StillnessDevices() == specs.size(); },
      seconds(15)))
      << late.BiasDevices() << " biases, " << late.StillnessDevices() << " stillness";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto biases = late.Biases(specs[i].device_id);
    const auto stillness = late.Stillness(specs[i].device_id);
    ASSERT_EQ(biases.size(), 1u) << "keep last 1: only the current bias";
    ASSERT_EQ(stillness.size(), 1u);
    EXPECT_EQ(Diff(biases[0], expected[i].biases.back()), "") << specs[i].device_id;
    EXPECT_EQ(Diff(stillness[0], expected[i].stillness.back()), "") << specs[i].device_id;
  }
  ASSERT_TRUE(WaitUntil([&] { return late.HasStatus(); }, seconds(5)));
  StopServiceAndCheckClean();
}

// 4. Bad samples on one device are rejected and counted; the other devices are untouched.
TEST_F(ServiceTest, BadSamplesRejectedCountedAndIsolated) {
  ASSERT_NO_FATAL_FAILURE(StartService(4));
  StreamSpec bad = Device("bad", 41);
  bad.faults = true;
  const std::vector<StreamSpec> specs = {Device("good-a", 40), bad, Device("good-b", 42)};
  ASSERT_NO_FATAL_FAILURE(RunPublisher(specs, {"--pace", "4"}));
  for (const auto& spec : specs) {
    const auto readings = BuildStream(spec);
    ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, readings.size()));
    const Expected e = ComputeExpected(spec.device_id, readings, config_);
    ASSERT_NO_FATAL_FAILURE(ExpectOutputs(spec.device_id, e));
    ExpectCounters(spec.device_id, e.counters);
  }
  const msg::DeviceStatus b = collector().DeviceStatus("bad");
  EXPECT_EQ(b.rejected_non_finite(), 1u);
  EXPECT_EQ(b.rejected_time_backwards(), 1u);
  EXPECT_EQ(b.rejected_duplicate(), 1u);
  EXPECT_EQ(b.rejected_out_of_range(), 1u);
  EXPECT_EQ(b.seq_out_of_order(), 1u) << "the repeated message";
  for (const char* good : {"good-a", "good-b"}) {
    const msg::DeviceStatus g = collector().DeviceStatus(good);
    EXPECT_EQ(g.accepted(), g.received()) << good;
    EXPECT_EQ(g.seq_out_of_order() + g.seq_gaps(), 0u) << good;
  }
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.rejected_total(), 4u);
  StopServiceAndCheckClean(SIGINT);
}

// The Prometheus endpoint (metrics.enabled, on loopback, a port the system picks): scraped over
// HTTP, its counters are those of the status topic, per device (rejections by reason) and
// service-wide, with the queue depth and a worker latency histogram that counts every reading.
// A plain HTTP/1.0 GET over a TCP socket: the sample lines "name{labels} value" by name.
std::map<std::string, double> Scrape(int port) {
  std::map<std::string, double> out;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return out;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    const std::string request = "GET /metrics HTTP/1.0\r\nHost: 127.0.0.1\r\n\r\n";
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      ssize_t n = 0;
      while ((n = read(fd, buffer, sizeof buffer)) > 0) response.append(buffer, n);
    }
  }
  close(fd);
  const std::size_t body = response.find("\r\n\r\n");
  if (response.rfind("HTTP/1.", 0) != 0 || response.find(" 200 ") == std::string::npos ||
      body == std::string::npos) {
    return out;
  }
  std::istringstream lines(response.substr(body + 4));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t space = line.rfind(' ');
    if (space == std::string::npos) continue;
    out[line.substr(0, space)] = std::strtod(line.c_str() + space + 1, nullptr);
  }
  return out;
}

TEST_F(ServiceTest, MetricsEndpointOverLoopbackHttpCountsWhatTheStatusTopicCarries) {
  ASSERT_NO_FATAL_FAILURE(
      StartService(26, "", "metrics:\n  enabled: true\n  listen: 127.0.0.1:0\n"));
  int port = 0;
  ASSERT_TRUE(WaitUntil(
      [&] {
        const std::string log = service_->Log();
        const std::string marker = "metrics: Prometheus endpoint on http://127.0.0.1:";
        const std::size_t at = log.find(marker);
        if (at != std::string::npos) port = std::atoi(log.c_str() + at + marker.size());
        return port > 0;
      },
      seconds(10)))
      << service_->Log();
  StreamSpec bad = Device("bad", 41);
  bad.faults = true;
  const std::vector<StreamSpec> specs = {Device("good", 40), bad};
  ASSERT_NO_FATAL_FAILURE(RunPublisher(specs, {"--pace", "4"}));
  std::uint64_t readings = 0;
  for (const auto& spec : specs) {
    const std::uint64_t n = BuildStream(spec).size();
    ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, n));
    readings += n;
  }
  // Both are copies of the worker's status, each period: once every reading is processed they
  // agree, whichever period each was taken in.
  std::map<std::string, double> m;
  msg::ServiceStatus status;
  auto agree = [&] {
    status = collector().LastStatus();
    m = Scrape(port);
    return m.count("imupos_received_total") > 0 &&
           m["imupos_received_total"] == static_cast<double>(status.received_total()) &&
           status.received_total() == readings;
  };
  ASSERT_TRUE(WaitUntil(agree, seconds(15)))
      << "scraped " << m.size() << " samples, received_total " << m["imupos_received_total"]
      << "; the status topic's " << status.received_total() << " of " << readings;
  EXPECT_EQ(m["imupos_accepted_total"], static_cast<double>(status.accepted_total()));
  EXPECT_EQ(m["imupos_rejected_total"], static_cast<double>(status.rejected_total()));
  EXPECT_EQ(m["imupos_rejected_total"], 4.0);
  EXPECT_EQ(m["imupos_seq_missing_total"], static_cast<double>(status.seq_missing_total()));
  EXPECT_EQ(m["imupos_poses_published_total"], static_cast<double>(status.poses_published_total()));
  EXPECT_EQ(m["imupos_publish_errors_total"], static_cast<double>(status.publish_errors()));
  EXPECT_EQ(m["imupos_devices_active"], 2.0);
  EXPECT_EQ(m["imupos_queue_capacity"], static_cast<double>(status.queue_capacity()));
  EXPECT_EQ(m.count("imupos_queue_depth"), 1u);
  for (const msg::DeviceStatus& d : status.devices()) {
    const std::string device = "{device=\"" + d.device_id().to_string() + "\"}";
    SCOPED_TRACE(device);
    EXPECT_EQ(m["imupos_device_received_total" + device], static_cast<double>(d.received()));
    EXPECT_EQ(m["imupos_device_accepted_total" + device], static_cast<double>(d.accepted()));
    EXPECT_EQ(m["imupos_device_poses_published_total" + device],
              static_cast<double>(d.poses_published()));
    const std::string labels = "{device=\"" + d.device_id().to_string() + "\",reason=\"";
    EXPECT_EQ(m["imupos_device_rejected_total" + labels + "non_finite\"}"],
              static_cast<double>(d.rejected_non_finite()));
    EXPECT_EQ(m["imupos_device_rejected_total" + labels + "out_of_range\"}"],
              static_cast<double>(d.rejected_out_of_range()));
    EXPECT_EQ(m["imupos_device_rejected_total" + labels + "time_backwards\"}"],
              static_cast<double>(d.rejected_time_backwards()));
    EXPECT_EQ(m["imupos_device_rejected_total" + labels + "duplicate\"}"],
              static_cast<double>(d.rejected_duplicate()));
  }
  EXPECT_EQ(m["imupos_device_rejected_total{device=\"bad\",reason=\"duplicate\"}"], 1.0);
  // Every reading the worker took off the queue, each in one bucket.
  const double latencies = m["imupos_worker_latency_seconds_count"];
  EXPECT_GE(latencies, static_cast<double>(readings));
  EXPECT_EQ(m["imupos_worker_latency_seconds_bucket{le=\"+Inf\"}"], latencies);
  EXPECT_GT(m["imupos_worker_latency_seconds_sum"], 0.0);
  StopServiceAndCheckClean(SIGINT);
}

// 5. A publisher that restarts (new writer, sequence from 0): with its clock going on the device
// continues; with its clock restarted the device's estimator starts over. Both reported.
TEST_F(ServiceTest, PublisherRestartHandledAndReported) {
  ASSERT_NO_FATAL_FAILURE(StartService(5));
  StreamSpec a = Device("phoenix", 51);
  StreamSpec b = Device("phoenix", 52);
  b.t0_ns = a.t0_ns + 8'500'000'000;     // the clock went on while the publisher was down
  StreamSpec c = Device("phoenix", 53);  // the clock restarted: t goes back to 1 s
  std::vector<Reading> all = BuildStream(a);
  const auto rb = BuildStream(b);
  ASSERT_GT(rb.front().sample.t_ns, all.back().sample.t_ns);
  all.insert(all.end(), rb.begin(), rb.end());

  ASSERT_NO_FATAL_FAILURE(RunPublisher({a}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(RunPublisher({b}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("phoenix", all.size()));
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("phoenix", ComputeExpected("phoenix", all, config_)));
  msg::DeviceStatus s = collector().DeviceStatus("phoenix");
  EXPECT_EQ(s.writer_changes(), 1u);
  EXPECT_EQ(s.resets(), 0u);
  EXPECT_EQ(s.seq_gaps(), 0u) << "a restarted sequence is not a gap";
  EXPECT_EQ(s.seq_out_of_order(), 0u);
  EXPECT_EQ(s.rejected_time_backwards(), 0u);

  const std::size_t reset_at = all.size();
  const auto rc = BuildStream(c);
  all.insert(all.end(), rc.begin(), rc.end());
  ASSERT_NO_FATAL_FAILURE(RunPublisher({c}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("phoenix", all.size()));
  const Expected e = ComputeExpected("phoenix", all, config_, {reset_at});
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("phoenix", e));
  ExpectCounters("phoenix", e.counters);
  s = collector().DeviceStatus("phoenix");
  EXPECT_EQ(s.writer_changes(), 2u);
  EXPECT_EQ(s.resets(), 1u);
  EXPECT_EQ(s.seq_gaps(), 0u);
  EXPECT_EQ(s.rejected_time_backwards(), 0u);
  StopServiceAndCheckClean();
}

// Restarts keep what was learned. A service killed with SIGKILL and started again resumes each
// device from the state it saved (service.state_dir): a device whose first rest after the
// restart is too short for a first alignment is valid again within it, in the same nav frame
// (origin and heading kept), and the readings sent while the service was down are counted on
// the device. A clean stop saves the last reading's state; a damaged state file is refused,
// counted, and the device starts over.
TEST_F(ServiceTest, AKilledServiceResumesItsDevicesFromTheirSavedStateAndCountsTheOutage) {
  const std::string state_dir = dir_ + "/state";
  ASSERT_NO_FATAL_FAILURE(
      StartService(20, "  state_dir: " + state_dir + "\n  state_save_period_s: 0.1\n"));
  const runtime::StateStore store(state_dir);
  auto saved_seq = [&](std::uint64_t* seq) {
    runtime::DeviceState state;
    std::string error;
    if (store.Load("lazarus", &state, &error) != runtime::StateStore::Loaded::kState) return false;
    *seq = state.last_seq;
    return true;
  };

  // Before the crash: aligned at a 3 s rest, moved 1 m, rested 3 s.
  const StreamSpec a = Device("lazarus", 61);
  const std::vector<Reading> ra = BuildStream(a);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({a}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("lazarus", ra.size()));
  std::uint64_t seq = 0;
  ASSERT_TRUE(WaitUntil([&] { return saved_seq(&seq) && seq == ra.back().seq; }, seconds(10)))
      << "the saved state never reached the last reading (saved up to " << seq << ")";
  const std::vector<std::string> killed_shm = MappedShmFiles(service_->pid());
  service_->Signal(SIGKILL);
  EXPECT_EQ(service_->Wait(seconds(10)), 128 + SIGKILL);

  // After the restart: 500 readings were sent while the service was down (the sequence goes on
  // past them), then a rest of 0.25 s (the last of a 3 s one), a second 1 m move and a rest.
  constexpr std::uint64_t kSentWhileDown = 500;
  StreamSpec b = Device("lazarus", 62);
  b.skip_s = b.rest_s - 0.25;
  b.seq0 = ra.back().seq + 1 + kSentWhileDown;
  b.t0_ns = ra.back().sample.t_ns + 5'000'000'000;
  const std::vector<Reading> rb = BuildStream(b);
  const std::uint64_t move_start_seq = b.seq0 + static_cast<std::uint64_t>(0.25 * b.rate_hz);
  ASSERT_EQ(rb.front().sample.t_ns, b.t0_ns + static_cast<std::int64_t>(b.skip_s * 1e9));
  // Without the saved state this stream gives no valid pose before the move.
  const Expected fresh = ComputeExpected("lazarus", rb, config_);
  for (const msg::Pose& p : fresh.poses) {
    if (p.source_seq() < move_start_seq) {
      ASSERT_FALSE(p.valid()) << "seq " << p.source_seq();
    }
  }
  ASSERT_NO_FATAL_FAILURE(RestartService());
  ASSERT_NO_FATAL_FAILURE(RunPublisher({b}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("lazarus", rb.size()));
  ASSERT_TRUE(
      WaitUntil([&] { return collector().PoseCount("lazarus") >= rb.size(); }, seconds(20)));
  const msg::DeviceStatus d = collector().DeviceStatus("lazarus");
  EXPECT_TRUE(d.restored());
  EXPECT_EQ(d.outage_readings(), kSentWhileDown);
  EXPECT_EQ(d.realignments(), 0u);
  EXPECT_EQ(collector().LastStatus().devices_restored(), 1u);
  EXPECT_EQ(collector().LastStatus().state_restore_refused(), 0u);
  const std::vector<msg::Pose> poses = collector().Poses("lazarus");
  const auto first_valid =
      std::find_if(poses.begin(), poses.end(), [](const msg::Pose& p) { return p.valid(); });
  ASSERT_NE(first_valid, poses.end());
  EXPECT_LT(first_valid->source_seq(), move_start_seq) << "valid again within the short rest";
  // The same nav frame: the second move ends where both moves lead from the first origin.
  const Eigen::Vector3d expected = FinalTruePosition(a) + FinalTruePosition(b);
  const msg::Pose& last = poses.back();
  ASSERT_TRUE(last.valid());
  EXPECT_NEAR(last.p_nav_m().x(), expected.x(), 0.1);
  EXPECT_NEAR(last.p_nav_m().y(), expected.y(), 0.1);
  EXPECT_NEAR(last.p_nav_m().z(), expected.z(), 0.1);

  // A clean stop saves the state of the last reading, whatever the period.
  ASSERT_NO_FATAL_FAILURE(StopServiceAndCheckClean());
  ASSERT_TRUE(saved_seq(&seq));
  EXPECT_EQ(seq, rb.back().seq);

  // A damaged state is refused and counted, and the device starts over.
  std::ofstream(store.PathOf("lazarus")) << "imupos-device-state 1\nlast_seq 12";
  ASSERT_NO_FATAL_FAILURE(RestartService());
  StreamSpec c = Device("lazarus", 63);
  c.seq0 = rb.back().seq + 1;
  c.t0_ns = rb.back().sample.t_ns + 5'000'000'000;
  ASSERT_NO_FATAL_FAILURE(RunPublisher({c}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("lazarus", BuildStream(c).size()));
  EXPECT_FALSE(collector().DeviceStatus("lazarus").restored());
  EXPECT_EQ(collector().LastStatus().state_restore_refused(), 1u);
  ASSERT_NO_FATAL_FAILURE(StopServiceAndCheckClean());
  EXPECT_NE(service_log_.find("saved state not used"), std::string::npos);

  // What the killed service left in /dev/shm: its own segment goes once abandoned for 5 s, as
  // the service's start-up clean removes it; the ports it shared with the other processes of
  // this test's domain are removed here once every one of them has stopped.
  std::vector<std::string> killed_segments;
  for (const auto& f : killed_shm) {
    if (f.find("fastrtps_port") == std::string::npos) killed_segments.push_back(f);
  }
  ASSERT_FALSE(killed_segments.empty());
  ASSERT_TRUE(WaitUntil(
      [&] {
        dds::CleanZombieSharedMemory();
        return std::none_of(killed_segments.begin(), killed_segments.end(), FileExists);
      },
      seconds(15)));
  collectors_.clear();
  publishers_.clear();
  for (const std::string& f : ShmPortFilesOfDomain(domain_)) ::unlink(f.c_str());
}

// Malformed messages from a broken or hostile writer (a batch whose length says more than its
// 64-reading bound, an unknown CDR encapsulation): one such message once ended the service on
// Fast DDS's receive thread, and a batch over its bound was dropped with no counter anywhere.
// Now each is dropped and counted, and a device sending good readings beside them is untouched.
TEST_F(ServiceTest, MalformedMessagesAreDroppedAndCountedAndTheServiceGoesOn) {
  ASSERT_NO_FATAL_FAILURE(StartService(21));
  const StreamSpec steady = Device("steady", 71);
  const std::vector<Reading> readings = BuildStream(steady);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({steady}, {"--batch", "16", "--malformed", "20"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("steady", readings.size()));
  ASSERT_TRUE(
      WaitUntil([&] { return collector().LastStatus().messages_malformed() >= 20; }, seconds(10)));
  EXPECT_TRUE(service_->running());
  EXPECT_EQ(collector().LastStatus().messages_malformed(), 20u);
  EXPECT_EQ(collector().DeviceStatus("mangled").device_id(), "") << "no device from bad bytes";
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("steady", ComputeExpected("steady", readings, config_)));
  StopServiceAndCheckClean();
}

// 6. A burst at ten times the nominal rate: the service survives, and every reading is either
// received or reported missing (here some are left out on purpose, so losses must show).
TEST_F(ServiceTest, BurstAtTenTimesNominalRateReportsLosses) {
  ASSERT_NO_FATAL_FAILURE(StartService(6));
  std::vector<StreamSpec> specs;
  for (int i = 0; i < 4; ++i) {
    StreamSpec s = Device("burst" + std::to_string(i), 60 + i);
    s.rate_hz = 400.0;  // nominal; the burst section runs at 4 kHz per device
    s.drop_every = 97;
    specs.push_back(s);
  }
  // Nominal pace for 2 s of sample time, ten times that for the next 4 s, nominal again.
  ASSERT_NO_FATAL_FAILURE(RunPublisher(specs, {"--pace", "1", "--burst", "2:6:10"}));
  std::uint64_t sent_total = 0;
  for (const auto& spec : specs) {
    const auto readings = BuildStream(spec);
    const std::uint64_t span = readings.back().seq - readings.front().seq + 1;
    const std::uint64_t left_out = span - readings.size();
    sent_total += span;
    ASSERT_TRUE(WaitUntil(
        [&] {
          const msg::DeviceStatus d = collector().DeviceStatus(spec.device_id);
          return d.received() + d.seq_missing() >= span;
        },
        seconds(30)));
    const msg::DeviceStatus d = collector().DeviceStatus(spec.device_id);
    EXPECT_EQ(d.received() + d.seq_missing(), span) << spec.device_id;
    EXPECT_GE(d.seq_missing(), left_out) << spec.device_id << ": losses hidden";
    if (d.seq_missing() == left_out) {
      // Nothing lost on the way in beyond what was left out: every output that reached this
      // subscriber is exact (under the burst, the service's writers may overwrite what a slow
      // subscriber has not taken yet: they never block), and the state ends current.
      ASSERT_NO_FATAL_FAILURE(
          ExpectReceivedSubset(spec.device_id, ComputeExpected(spec.device_id, readings, config_)));
    }
  }
  // Still alive and serving: a status after the burst, and a new device is estimated.
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.received_total() + status.seq_missing_total(), sent_total);
  std::cout << "burst: " << status.received_total() << " received, " << status.seq_missing_total()
            << " missing (" << status.samples_queue_overflow() << " queue overflow, "
            << status.dds_samples_lost() << " lost in DDS), queue high water "
            << status.queue_high_water() << "/" << status.queue_capacity() << "\n";
  const StreamSpec after = Device("after", 69);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({after}, {"--pace", "8"}));
  const auto readings = BuildStream(after);
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("after", readings.size()));
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("after", ComputeExpected("after", readings, config_)));
  StopServiceAndCheckClean();
}

// 6b. A second writer on a running device's id (a mistake or an attack) is refused and counted
// while the owner sends: the owner's outputs are exactly those of its own stream. Once two writers
// on one id caused 11868 estimator resets and 91 % of poses invalid.
TEST_F(ServiceTest, ASecondWriterOnADeviceIdIsRefusedAndChangesNothing) {
  ASSERT_NO_FATAL_FAILURE(StartService(13));
  const StreamSpec owner = Device("owned", 81);
  StreamSpec intruder = Device("owned", 82, 3.0, -2.0);
  intruder.t0_ns = 500'000'000;  // its clock behind the owner's: it would reset the device
  const auto readings = BuildStream(owner);
  ChildProcess& a = StartPublisher({owner}, {"--pace", "0.5"});  // 16 s of readings
  ASSERT_TRUE(
      WaitUntil([&] { return collector().DeviceStatus("owned").received() >= 200; }, seconds(30)));
  ASSERT_NO_FATAL_FAILURE(RunPublisher({intruder}, {"--pace", "4"}));
  const bool owner_still_sending = a.running();
  ASSERT_EQ(a.Wait(seconds(60)), 0) << a.Log();
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("owned", readings.size()));
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("owned", ComputeExpected("owned", readings, config_)));
  const msg::DeviceStatus s = collector().DeviceStatus("owned");
  EXPECT_EQ(s.received(), readings.size()) << "only the owner's readings were processed";
  EXPECT_EQ(s.resets(), 0u);
  EXPECT_EQ(s.seq_gaps(), 0u);
  if (owner_still_sending) {
    EXPECT_EQ(s.writer_changes(), 0u);
    EXPECT_EQ(s.foreign_readings(), BuildStream(intruder).size());
  }
  std::cout << "second writer: " << s.foreign_readings() << " readings refused, owner still "
            << (owner_still_sending ? "sending" : "done") << " when it ended\n";
  StopServiceAndCheckClean();
}

// 6c. One device bursting as fast as it can, in batches of 64, beside calm devices: the burst is
// dropped and counted on the bursting device, the calm ones lose nothing and their outputs are
// exact. Once the burst overflowed the shared queue: the others lost readings, and one that lost
// 2418 reported x = 29.8 m with valid true.
TEST_F(ServiceTest, OneDevicesBurstIsDroppedOnThatDeviceAlone) {
  ASSERT_NO_FATAL_FAILURE(
      StartService(14, "  queue_capacity: 512\n  pose_rate_hz: 50\n  release_after_s: 600\n"));
  StreamSpec burst = Device("burst", 91);
  burst.rest_s = 20.0;  // 42 s of readings at 200 Hz, sent as fast as possible
  std::vector<StreamSpec> calm;
  for (int i = 0; i < 3; ++i) calm.push_back(Device("calm" + std::to_string(i), 92 + i));
  ChildProcess& c = StartPublisher(calm, {"--pace", "1"});
  ChildProcess& b = StartPublisher({burst}, {"--pace", "0", "--batch", "64"});
  ASSERT_EQ(b.Wait(seconds(60)), 0) << b.Log();
  const auto readings = BuildStream(burst);
  const std::uint64_t total = readings.size();
  // Every reading is processed or counted missing on this device (seq_missing: the queue's drops
  // and whatever DDS lost before the service, the end of the burst included: the queue hands its
  // last drops over with the newest one's sequence number). The burster's writer keeps its last
  // 32 batches (a device never waits for a slow service), so on a loaded machine it overwrites
  // batches not yet acknowledged, and those never reach the service at all. Only a lost first
  // batch cannot be counted: nothing before it tells where the sequence starts.
  constexpr std::uint64_t kBatch = 64;
  const auto accounted = [&] {
    const msg::DeviceStatus d = collector().DeviceStatus("burst");
    return d.received() + d.seq_missing();
  };
  ASSERT_TRUE(WaitUntil(
      [&] { return collector().DeviceStatus("burst").stale() && accounted() + kBatch >= total; },
      seconds(30)))
      <<
      [&] {
        const msg::DeviceStatus d = collector().DeviceStatus("burst");
        return "burst of " + std::to_string(total) + ": received " + std::to_string(d.received()) +
               ", dropped by the queue " + std::to_string(d.queue_dropped()) + ", missing " +
               std::to_string(d.seq_missing());
      }();
  ASSERT_EQ(c.Wait(seconds(60)), 0) << c.Log();
  for (const auto& spec : calm) {
    const auto calm_readings = BuildStream(spec);
    ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, calm_readings.size()));
    ASSERT_NO_FATAL_FAILURE(
        ExpectOutputs(spec.device_id, ComputeExpected(spec.device_id, calm_readings, config_)));
    const msg::DeviceStatus d = collector().DeviceStatus(spec.device_id);
    EXPECT_EQ(d.seq_missing(), 0u) << spec.device_id;
    EXPECT_EQ(d.queue_dropped(), 0u) << spec.device_id;
  }
  const msg::DeviceStatus d = collector().DeviceStatus("burst");
  EXPECT_LE(accounted(), total) << "no reading counted twice";
  EXPECT_GE(accounted() + kBatch, total) << "every reading accounted for, but a first batch";
  EXPECT_GE(d.seq_missing(), d.queue_dropped()) << "every drop of the queue is a reading missing";
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.samples_queue_overflow(), d.queue_dropped()) << "every drop on the burster";
  std::cout << "burst: " << d.received() << " received, " << d.queue_dropped()
            << " dropped by the queue (" << status.samples_queue_share_dropped()
            << " for its share), " << d.seq_missing() - d.queue_dropped()
            << " lost before the service, " << total - accounted()
            << " of a first batch unseen; calm devices untouched\n";
  StopServiceAndCheckClean();
}

// The writers' GUID prefix a service logs at start ("... writer GUID prefix 01.0f...."), or "".
std::string WriterPrefixOf(const std::string& log) {
  const std::string tag = "writer GUID prefix ";
  const auto at = log.find(tag);
  if (at == std::string::npos) return "";
  const auto begin = at + tag.size();
  return log.substr(begin, log.find('\n', begin) - begin);
}

// Hot standby: two services on one domain with the same IMU stream, the stronger one active.
// SIGKILL the active one in the middle of a move: the subscriber's poses go on from the standby
// (the same estimator over the same readings: the same poses, bit for bit, all valid) with no
// hole longer than 200 ms in their sensor time. The wall-clock figures are printed, not asserted.
TEST_F(ServiceTest, KillingTheActiveServiceLeavesNoPoseGapOverTwoHundredMilliseconds) {
  // The standby is the fixture's service (stopped and checked at the end); the active one a
  // second service on its domain, with a greater strength and a service id of its own.
  ASSERT_NO_FATAL_FAILURE(StartService(14, "  ownership_strength: 100\n"));
  const std::string active_config = dir_ + "/active.yaml";
  std::ofstream(active_config) << "service:\n  domain_id: " << domain_
                               << "\n  dds_profile: " << service_dds_profile_
                               << "\n  status_period_s: 0.2\n  log_level: info\n"
                               << "  ownership_strength: 200\n";
  const std::string active_id = service_id_ + "-active";
  ChildProcess active({IMUPOS_SERVICE_EXE, "--config", active_config, "--service-id", active_id},
                      dir_ + "/active.log");
  auto active_status = std::make_unique<Collector>(domain_, /*poses=*/false, active_id);
  ASSERT_TRUE(
      WaitUntil([&] { return active_status->HasStatus() || !active.running(); }, seconds(15)))
      << active.Log();
  ASSERT_TRUE(active.running()) << active.Log();
  // Both pose writers matched this test's reader (VOLATILE: a pose written before is lost).
  const std::string matched = "imupos/pose: matched a subscriber";
  ASSERT_TRUE(WaitUntil(
      [&] {
        return service_->Log().find(matched) != std::string::npos &&
               active.Log().find(matched) != std::string::npos;
      },
      seconds(15)));
  const std::string standby_writer = WriterPrefixOf(service_->Log());
  const std::string active_writer = WriterPrefixOf(active.Log());
  ASSERT_FALSE(standby_writer.empty()) << service_->Log();
  ASSERT_FALSE(active_writer.empty()) << active.Log();
  ASSERT_NE(standby_writer, active_writer);

  // A headset in real time (200 Hz), once both services' readers matched: 3 s of rest, a 1 m
  // move of 2 s, 3 s of rest. The kill comes 0.8 s into the move.
  const StreamSpec spec = Device("standby", 14);
  const std::string id = spec.device_id;
  const Expected expected = ComputeExpected(id, BuildStream(spec), config_);
  ChildProcess& pub = StartPublisher({spec}, {"--pace", "1", "--subscribers", "2"});
  auto last_t_ns = [&] {
    const auto poses = collector().Poses(id);
    return poses.empty() ? std::int64_t{0} : poses.back().t_ns();
  };
  const std::int64_t kill_at_t_ns = spec.t0_ns + core::SToNs(spec.rest_s + 0.8);
  ASSERT_TRUE(WaitUntil([&] { return last_t_ns() >= kill_at_t_ns || !pub.running(); }, seconds(30)))
      << collector().PoseCount(id) << " poses";
  ASSERT_TRUE(pub.running()) << pub.Log();
  // The standby computes the same, as far (its status): a reader of the headset that matched
  // late gets the first readings late, by repair.
  ASSERT_TRUE(WaitUntil([&] { return collector().DeviceStatus(id).last_t_ns() >= kill_at_t_ns; },
                        seconds(10)))
      << "the standby is at t " << core::NsToS(collector().DeviceStatus(id).last_t_ns()) << " s";

  const std::vector<std::string> active_shm = MappedShmFiles(active.pid());
  active.Signal(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  const std::int64_t t_at_kill_ns = last_t_ns();
  EXPECT_EQ(active.Wait(seconds(5)), 128 + SIGKILL);
  // One more second of sensor time, from the standby.
  ASSERT_TRUE(
      WaitUntil([&] { return last_t_ns() >= t_at_kill_ns + core::SToNs(1.0); }, seconds(20)))
      << "the poses stopped at the kill: " << collector().PoseCount(id) << " poses, the last at t "
      << core::NsToS(last_t_ns()) << " s";
  pub.Signal(SIGTERM);
  EXPECT_EQ(pub.Wait(seconds(10)), 3) << pub.Log();

  const std::vector<msg::Pose> poses = collector().Poses(id);
  const std::vector<PoseArrival> arrivals = collector().PoseArrivals(id);
  ASSERT_EQ(poses.size(), arrivals.size());
  // Every pose received is the one the estimator computes for its reading, whichever service
  // sent it, and every one that came after the kill is valid. (In arrival order an invalid pose
  // may follow a valid one at the start: a service whose reader matched the headset late gets
  // its first readings late, by repair, and a stronger one takes over with its first poses.)
  std::map<std::uint64_t, const msg::Pose*> expected_by_seq;
  for (const msg::Pose& p : expected.poses) expected_by_seq[p.source_seq()] = &p;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const msg::Pose& p = poses[i];
    const auto found = expected_by_seq.find(p.source_seq());
    ASSERT_NE(found, expected_by_seq.end()) << "pose of seq " << p.source_seq();
    ASSERT_EQ(Diff(p, *found->second), "") << "pose of seq " << p.source_seq();
    if (arrivals[i].at >= killed_at) {
      ASSERT_TRUE(p.valid()) << "pose of seq " << p.source_seq() << " after the kill invalid";
    }
  }

  // Who sent what: the active one up to the kill, the standby after it (and never the dead one
  // again once the standby's poses came).
  std::size_t before_kill = 0;
  std::size_t from_active_before = 0;
  std::size_t after_kill = 0;
  std::size_t first_standby_after = arrivals.size();
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    const std::string writer = ToString(arrivals[i].writer);
    ASSERT_TRUE(writer == active_writer || writer == standby_writer) << writer;
    if (arrivals[i].at < killed_at) {
      ++before_kill;
      from_active_before += writer == active_writer ? 1 : 0;
    } else {
      ++after_kill;
      if (writer == standby_writer && first_standby_after == arrivals.size()) {
        first_standby_after = i;
      }
    }
  }
  ASSERT_GT(before_kill, 0u);
  EXPECT_EQ(ToString(arrivals[before_kill - 1].writer), active_writer)
      << "the active service owned the stream when it was killed";
  ASSERT_LT(first_standby_after, arrivals.size()) << "no pose of the standby after the kill";
  for (std::size_t i = first_standby_after; i < arrivals.size(); ++i) {
    ASSERT_EQ(ToString(arrivals[i].writer), standby_writer) << "pose " << i << " after the kill";
  }

  // The largest hole in the poses' own time (the readings' t_ns), over everything received.
  std::vector<std::int64_t> times;
  for (const msg::Pose& p : poses) times.push_back(p.t_ns());
  std::sort(times.begin(), times.end());
  const std::size_t duplicates =
      times.size() -
      static_cast<std::size_t>(std::unique(times.begin(), times.end()) - times.begin());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::int64_t hole_ns = 0;
  std::int64_t hole_at_ns = 0;
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] - times[i - 1] > hole_ns) {
      hole_ns = times[i] - times[i - 1];
      hole_at_ns = times[i - 1];
    }
  }
  // Wall clock: the longest wait between two arrivals from the last one before the kill on.
  double arrival_gap_s = 0.0;
  for (std::size_t i = before_kill; i < arrivals.size(); ++i) {
    arrival_gap_s = std::max(
        arrival_gap_s, std::chrono::duration<double>(arrivals[i].at - arrivals[i - 1].at).count());
  }
  const double kill_to_standby_s =
      std::chrono::duration<double>(arrivals[first_standby_after].at - killed_at).count();
  std::cout << "hot standby: largest hole in pose sensor time " << core::NsToS(hole_ns) * 1e3
            << " ms (after t " << core::NsToS(hole_at_ns - t_at_kill_ns) * 1e3
            << " ms from the last pose before the kill; reading period " << 1e3 / spec.rate_hz
            << " ms); wall clock: largest arrival gap " << arrival_gap_s * 1e3
            << " ms, kill to the standby's first pose " << kill_to_standby_s * 1e3 << " ms; "
            << before_kill << " poses before the kill (" << from_active_before
            << " from the active), " << after_kill << " after, " << duplicates
            << " received twice\n";
  EXPECT_LE(hole_ns, core::SToNs(0.2)) << "the issue's bound: no pose gap over 200 ms";

  // Shared memory. Every process of the test stops first (a sender re-creates a port file
  // removed under it). Then the ports of the domain are litter: those the killed service had
  // opened to send to outlive their owners, which cannot remove a port another process still
  // counts as a user of; the domain is this test's own and nobody is on it now. The killed
  // service's own segment is a zombie (its lock file held by nobody): removed as the service
  // does at start, once older than a starting process's.
  active_status.reset();
  collectors_.clear();
  StopServiceAndCheckClean();
  const std::vector<std::string> litter = ShmPortFilesOfDomain(domain_);
  for (const std::string& f : litter) std::remove(f.c_str());
  EXPECT_TRUE(WaitUntil(
      [&] {
        dds::CleanZombieSharedMemory();
        return std::none_of(active_shm.begin(), active_shm.end(), FileExists);
      },
      seconds(20)))
      << "the killed service's segment stays";
  std::cout << "hot standby: " << litter.size() << " shared-memory port files of the domain left "
            << "by the kill, removed\n";
}

// Commands through real processes: imupos-command gives them, the service applies each to its
// device between two readings, answers on imupos/command_reply and shows the result at once.
TEST_F(ServiceTest, CommandsAreAppliedAnsweredAndShownOnTheTopics) {
  ASSERT_NO_FATAL_FAILURE(StartService(23));
  auto command = [&](const std::vector<std::string>& args, std::string* out) {
    std::vector<std::string> argv = {
        IMUPOS_COMMAND_EXE, "--domain", std::to_string(domain_), "--dds-profile", TestDdsProfile(),
        "--wait",           "15"};
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, dir_ + "/command.log");
    const int code = p.Wait(seconds(30));
    *out = p.Log();
    return code;
  };
  std::string out;
  // A device the service has not seen: refused, saying why (exit 5).
  EXPECT_EQ(command({"--device", "nobody", "recenter"}, &out), 5) << out;
  EXPECT_NE(out.find("unknown device"), std::string::npos) << out;

  const StreamSpec spec = Device("cmd", 5);
  const auto readings = BuildStream(spec);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "8"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("cmd", readings.size()));
  ASSERT_TRUE(WaitUntil([&] { return collector().PoseCount("cmd") > 0; }, seconds(10)));
  const msg::Pose moved = collector().Poses("cmd").back();
  ASSERT_TRUE(moved.valid());
  ASSERT_GT(std::abs(moved.p_nav_m().x()), 0.5) << "the stream moves 1 m";

  // Recenter: done, and the recentred pose follows at once.
  const std::size_t poses_before = collector().PoseCount("cmd");
  EXPECT_EQ(command({"--device", "cmd", "recenter"}, &out), 0) << out;
  EXPECT_NE(out.find("recenter done by " + service_id_), std::string::npos) << out;
  ASSERT_TRUE(WaitUntil([&] { return collector().PoseCount("cmd") > poses_before; }, seconds(10)));
  const msg::Pose recentred = collector().Poses("cmd").back();
  EXPECT_LT(std::hypot(recentred.p_nav_m().x(), recentred.p_nav_m().y()), 1e-9);
  EXPECT_EQ(recentred.p_nav_m().z(), 0.0);

  // Freeze: the bias topic says so at once.
  EXPECT_EQ(command({"--device", "cmd", "freeze-bias"}, &out), 0) << out;
  ASSERT_TRUE(WaitUntil(
      [&] {
        const auto b = collector().Biases("cmd");
        return !b.empty() && b.back().frozen();
      },
      seconds(10)));
  // A seed beyond the gyro's range: refused with the rule, nothing changed.
  const msg::Bias frozen = collector().Biases("cmd").back();
  EXPECT_EQ(
      command({"--device", "cmd", "seed-gyro-bias", "--gyro-bias", "100,0,0", "--sigma", "1e-4"},
              &out),
      5)
      << out;
  EXPECT_NE(out.find("gate.gyro_range_rad_s"), std::string::npos) << out;
  // A good seed: in use at once.
  EXPECT_EQ(command({"--device", "cmd", "seed-gyro-bias", "--gyro-bias=0.001,-0.002,0.0005",
                     "--sigma=1e-5"},
                    &out),
            0)
      << out;
  ASSERT_TRUE(WaitUntil(
      [&] {
        const auto b = collector().Biases("cmd");
        return !b.empty() && b.back().estimate_seq() > frozen.estimate_seq();
      },
      seconds(10)));
  const msg::Bias seeded = collector().Biases("cmd").back();
  EXPECT_EQ(seeded.gyro_body_rad_s().x(), 0.001);
  EXPECT_EQ(seeded.gyro_body_rad_s().y(), -0.002);
  EXPECT_TRUE(seeded.frozen());
  // Reset: the device starts over; its next readings (a new stream) align again.
  EXPECT_EQ(command({"--device", "cmd", "reset"}, &out), 0) << out;
  EXPECT_NE(service_->Log().find("device cmd: reset by command: estimator reset"),
            std::string::npos);
  StopServiceAndCheckClean();
}

// 7. A bad configuration stops start-up with a message naming key, value and rule.
TEST_F(ServiceTest, BadConfigurationStopsStartup) {
  const std::string path = dir_ + "/bad.yaml";
  std::ofstream(path) << "service:\n  max_devices: 0\n  pose_rat_hz: 10\n";
  ChildProcess p({IMUPOS_SERVICE_EXE, "--config", path, "--dds-profile", TestDdsProfile()},
                 dir_ + "/service.log");
  EXPECT_EQ(p.Wait(seconds(10)), 2);
  const std::string log = p.Log();
  std::string rule;
  for (const auto& k : config::Spec()) {
    if (k.key == "service.max_devices") rule = k.range;
  }
  ASSERT_FALSE(rule.empty());
  EXPECT_NE(log.find("service.max_devices = 0"), std::string::npos) << log;
  EXPECT_NE(log.find(rule), std::string::npos) << "the rule " << rule << " in:\n" << log;
  EXPECT_NE(log.find("pose_rat_hz"), std::string::npos) << "the unknown key in:\n" << log;
  EXPECT_EQ(log.find("running on domain"), std::string::npos) << log;

  // A QoS profile file that cannot be loaded is a configuration error too.
  const std::string qos = dir_ + "/qos.yaml";
  std::ofstream(qos) << "service:\n  qos_profile_file: " << dir_ << "/missing.xml\n";
  ChildProcess q({IMUPOS_SERVICE_EXE, "--config", qos, "--dds-profile", TestDdsProfile()},
                 dir_ + "/service_qos.log");
  EXPECT_EQ(q.Wait(seconds(10)), 2);
  EXPECT_NE(q.Log().find("service.qos_profile_file = " + dir_ + "/missing.xml"), std::string::npos)
      << q.Log();

  // A liveliness lease longer than the shipped readers ask for: they would not match.
  const std::string lease = dir_ + "/lease.yaml";
  std::ofstream(lease) << "service:\n  liveliness_lease_s: 0.5\n";
  ChildProcess l({IMUPOS_SERVICE_EXE, "--config", lease, "--dds-profile", TestDdsProfile()},
                 dir_ + "/service_lease.log");
  EXPECT_EQ(l.Wait(seconds(10)), 2);
  EXPECT_NE(l.Log().find("service.liveliness_lease_s = 0.5: must not exceed the liveliness lease "
                         "of 0.1 s of QoS profile imupos_pose_reader"),
            std::string::npos)
      << l.Log();
}

// 8. Devices beyond service.max_devices are refused and counted; silent devices go stale, then
// are released (estimator freed, their state disposed).
TEST_F(ServiceTest, DevicesBeyondMaximumRefusedAndSilentOnesReleased) {
  // Silence thresholds well above any stall of a loaded machine (a publisher descheduled for
  // release_after_s mid-stream would free a slot for a device that must be refused).
  ASSERT_NO_FATAL_FAILURE(
      StartService(7, "  max_devices: 4\n  stale_after_s: 1.0\n  release_after_s: 4.0\n"));
  std::vector<StreamSpec> specs;
  for (int i = 0; i < 6; ++i) {
    specs.push_back(Device("cap" + std::to_string(i), 70 + i));
  }
  // Twice real time (2400 readings/s in all): a loaded host that starves the service's listener
  // for a moment must not overwrite readings in its reader's history (KEEP_LAST 256 per device),
  // which nobody counts (the refusal counts below would come up short).
  ChildProcess& pub = StartPublisher(specs, {"--pace", "2"});
  ASSERT_EQ(pub.Wait(seconds(60)), 0) << pub.Log();
  const std::uint64_t per_device = BuildStream(specs[0]).size();
  // The first four seen (the publisher writes cap0..cap5 in turn) are held, the others refused.
  ASSERT_TRUE(WaitUntil(
      [&] { return collector().LastStatus().samples_refused() >= 2 * per_device; }, seconds(20)));
  msg::ServiceStatus s = collector().LastStatus();
  EXPECT_EQ(s.devices_refused(), 2u);
  EXPECT_EQ(s.samples_refused(), 2 * per_device);
  EXPECT_EQ(s.devices_created(), 4u);
  EXPECT_EQ(collector().Poses("cap4").size(), 0u);
  EXPECT_EQ(collector().Poses("cap5").size(), 0u);
  // Silence: stale, then released.
  ASSERT_TRUE(
      WaitUntil([&] { return collector().LastStatus().devices_released() == 4; }, seconds(30)));
  s = collector().LastStatus();
  EXPECT_EQ(s.devices_active(), 0u);
  EXPECT_EQ(s.received_total(), 4 * per_device) << "released devices stay in the totals";
  StopServiceAndCheckClean();
  const std::string log = service_log_;
  EXPECT_NE(log.find("device cap0: stale"), std::string::npos);
  EXPECT_NE(log.find("device cap4 refused"), std::string::npos);
}

// The UDP-only profile (containers without a shared /dev/shm): the service talks to the others
// over UDPv4 alone, with the same results. The UDP-only twin of the tests' profile: loopback_udp
// (network_udp if IMUPOS_DDS_PROFILE is network).
TEST_F(ServiceTest, UdpOnlyProfileGivesTheSameOutputs) {
  service_dds_profile_ = TestDdsProfile() + "_udp";
  ASSERT_NO_FATAL_FAILURE(StartService(10));
  const StreamSpec spec = Device("udp", 12);
  const auto readings = BuildStream(spec);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "4"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("udp", readings.size()));
  ASSERT_NO_FATAL_FAILURE(ExpectOutputs("udp", ComputeExpected("udp", readings, config_)));
  // No shared memory: the service maps no segment of its own.
  for (const auto& f : MappedShmFiles(service_->pid())) {
    EXPECT_NE(f.find("fastrtps_port"), std::string::npos) << f;
  }
  service_->Signal(SIGTERM);
  EXPECT_EQ(service_->Wait(seconds(10)), 0);
}

// service.step_on_receive: readings stepped on the receive thread while the worker is idle, and
// queued while it is busy, give every device exactly the offline outputs in order (single
// readings and batches from two processes at once), and the status counts those stepped so.
TEST_F(ServiceTest, ReadingsSteppedOnTheReceiveThreadGiveExactlyTheQueuedOutputs) {
  ASSERT_NO_FATAL_FAILURE(StartService(29, "  step_on_receive: true\n"));
  const std::vector<StreamSpec> single = {Device("rx0", 40, 0.5, 0.0), Device("rx1", 41, 0.0, 1.0)};
  const std::vector<StreamSpec> batched = {Device("rx2", 42, -0.5, 0.5),
                                           Device("rx3", 43, 1.0, -1.0)};
  ChildProcess& a = StartPublisher(single, {"--pace", "2"});
  ChildProcess& b = StartPublisher(batched, {"--pace", "2", "--batch", "8"});
  ASSERT_EQ(a.Wait(seconds(60)), 0) << a.Log();
  ASSERT_EQ(b.Wait(seconds(60)), 0) << b.Log();
  std::uint64_t readings_total = 0;
  for (const auto* group : {&single, &batched}) {
    for (const auto& spec : *group) {
      const auto readings = BuildStream(spec);
      readings_total += readings.size();
      ASSERT_NO_FATAL_FAILURE(WaitProcessed(spec.device_id, readings.size()));
      const Expected e = ComputeExpected(spec.device_id, readings, config_);
      ASSERT_NO_FATAL_FAILURE(ExpectOutputs(spec.device_id, e));
      ExpectCounters(spec.device_id, e.counters);
    }
  }
  // The counts of a status after the last reading was processed.
  ASSERT_TRUE(WaitUntil([&] { return collector().LastStatus().received_total() == readings_total; },
                        seconds(10)));
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.seq_missing_total(), 0u);
  EXPECT_EQ(status.samples_queue_overflow(), 0u);
  EXPECT_GT(status.samples_stepped_on_receive(), 0u) << "the worker was idle between readings";
  EXPECT_LE(status.samples_stepped_on_receive(), readings_total);
  std::cout << "step_on_receive: " << status.samples_stepped_on_receive() << " of "
            << readings_total << " readings stepped on the receive thread\n";
  StopServiceAndCheckClean();
}

// The loopback guard's direct check: while readings and poses flow, the service, a publisher and
// this test's own subscriber each hold UDP sockets, every one bound to a loopback address, and no
// multicast group has been joined off loopback since the test began. (guard.report judges the
// same for every process of the DDS tiers, from a watcher that runs beside them.)
TEST_F(ServiceTest, EveryDdsSocketStaysOnLoopback) {
  const std::vector<testing::MulticastGroup> before = testing::OffLoopbackGroupsOf(getpid());
  ASSERT_NO_FATAL_FAILURE(StartService(12));
  StreamSpec spec = Device("guard", 13);
  spec.rest_s = 6.0;
  ChildProcess& pub = StartPublisher({spec}, {"--pace", "1"});
  ASSERT_TRUE(WaitUntil([&] { return collector().PoseCount("guard") > 100 || !pub.running(); },
                        seconds(20)));
  ASSERT_TRUE(pub.running()) << "the publisher ended before the look: " << pub.Log();
  for (const pid_t pid : {service_->pid(), pub.pid(), getpid()}) {
    const testing::ProcessReport r = testing::InspectProcess(pid, /*strict=*/true);
    ASSERT_TRUE(r.readable) << "pid " << pid;
    EXPECT_GT(r.udp_sockets, 0u) << r.name << ": no UDP socket seen, the check proves nothing";
    for (const std::string& v : r.violations) ADD_FAILURE() << v;
    std::cout << r.name << " (pid " << pid << "): " << r.udp_sockets
              << " UDP sockets, all on loopback\n";
  }
  for (const testing::MulticastGroup& g : testing::OffLoopbackGroupsOf(getpid())) {
    EXPECT_NE(std::find(before.begin(), before.end(), g), before.end())
        << "multicast group " << g.group << " joined on " << g.device << " during the test";
  }
  ASSERT_EQ(pub.Wait(seconds(60)), 0) << pub.Log();
  StopServiceAndCheckClean();
}

// The guard can fail: the network profile, run where it can do no harm (a network namespace of
// this test's own, holding lo and a veth pair with no route off it), binds its multicast
// discovery socket to 0.0.0.0 and joins 239.255.0.1 on the veth interface, and the strict check
// names both. The non-strict check calls that process contained. Needs root (unshare -n).
TEST_F(ServiceTest, LoopbackGuardNamesTheNetworkProfilesSockets) {
  if (std::system("unshare -n true >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "unshare -n is not permitted here (needs root): the negative check is skipped";
  }
  const int domain = Domain(13);
  const std::string script =
      "ip link set lo up && ip link add imupos-v0 type veth peer name imupos-v1 && "
      "ip addr add 10.231.0.1/24 dev imupos-v0 && ip link set imupos-v0 up && "
      "ip link set imupos-v1 up && exec " +
      std::string(IMUPOS_SERVICE_EXE) + " --dds-profile network --domain " +
      std::to_string(domain) + " --service-id guard-negative";
  ChildProcess contained({"unshare", "-n", "--", "sh", "-c", script}, dir_ + "/contained.log");
  testing::ProcessReport strict;
  ASSERT_TRUE(WaitUntil(
      [&] {
        strict = testing::InspectProcess(contained.pid(), /*strict=*/true);
        return (strict.name == "imupos-service" && strict.udp_sockets >= 3) || !contained.running();
      },
      seconds(15)))
      << contained.Log();
  ASSERT_TRUE(contained.running()) << contained.Log();
  EXPECT_TRUE(strict.own_netns);
  EXPECT_FALSE(strict.netns_has_route_off_host);
  const std::string multicast_port = ":" + std::to_string(testing::FirstPortOfDomain(domain));
  bool named = false;
  for (const std::string& v : strict.violations) {
    named = named || (v.find("imupos-service (pid " + std::to_string(contained.pid()) + ")") == 0 &&
                      v.find("0.0.0.0" + multicast_port) != std::string::npos);
  }
  EXPECT_TRUE(named) << "no violation names the service and 0.0.0.0" << multicast_port;
  const auto groups = testing::OffLoopbackGroupsOf(contained.pid());
  EXPECT_NE(
      std::find(groups.begin(), groups.end(), testing::MulticastGroup{"imupos-v0", "239.255.0.1"}),
      groups.end())
      << "the network profile's discovery group on the veth interface";
  EXPECT_TRUE(testing::InspectProcess(contained.pid()).violations.empty())
      << "a namespace without a route off the host is contained";
  contained.Signal(SIGTERM);
  EXPECT_EQ(contained.Wait(seconds(10)), 0) << contained.Log();
  std::string shm_left;
  EXPECT_TRUE(ShmOfDomainCleanAfterStop(domain, seconds(5), &shm_left)) << shm_left;
}

// No allocation per sample in imupos code once a device is warm: the service worker's
// allocations (estimators, output decisions, conversions, DDS writes), counted by an LD_PRELOAD
// probe, do not grow with the number of samples outside Fast DDS (a short and a 3.5 times longer
// stream of one device). Fast DDS 2.9's reliable writers do allocate per write (std::function
// closures in StatefulWriter::check_acked_status): that count is printed, not asserted.
TEST_F(ServiceTest, WorkerAllocatesNothingPerSampleOnceWarm) {
  std::vector<unsigned long long> total;
  std::vector<unsigned long long> outside;
  std::vector<std::size_t> samples;
  for (double rest_s : {3.0, 13.0}) {
    // A long status period: nothing periodic runs beyond the start and the last status.
    ASSERT_NO_FATAL_FAILURE(
        StartService(11, "", "", {std::string("LD_PRELOAD=") + IMUPOS_ALLOC_PROBE_LIB}, "100"));
    StreamSpec spec = Device("alloc", 81);
    spec.rest_s = rest_s;
    const auto readings = BuildStream(spec);
    ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "8"}));
    // Every reading processed: the last pose has arrived. (Only the last: on a loaded machine
    // this test's subscriber may lose older poses to the writer's KEEP_LAST history, which the
    // allocation count does not depend on; the last stays in that history until acknowledged.
    // The outputs themselves are checked bit for bit by the tests above.)
    const Expected expected = ComputeExpected("alloc", readings, config_);
    ASSERT_FALSE(expected.poses.empty());
    const auto last_seq = expected.poses.back().source_seq();
    ASSERT_TRUE(WaitUntil(
        [&] {
          const auto poses = collector().Poses("alloc");
          return !poses.empty() && poses.back().source_seq() == last_seq;
        },
        seconds(30)))
        << collector().PoseCount("alloc") << " poses, not the last of " << expected.poses.size();
    StopServiceAndCheckClean();
    unsigned long long n = 0;
    unsigned long long m = 0;
    const auto pos = service_log_.find("imupos-alloc-probe: worker allocations ");
    ASSERT_NE(pos, std::string::npos) << service_log_;
    ASSERT_EQ(
        std::sscanf(service_log_.c_str() + pos,
                    "imupos-alloc-probe: worker allocations %llu outside-fastdds %llu", &n, &m),
        2);
    total.push_back(n);
    outside.push_back(m);
    samples.push_back(readings.size());
    collectors_.clear();
    service_.reset();
  }
  ASSERT_GT(samples[1], samples[0] + 1000);
  const double fastdds_per_sample =
      static_cast<double>((total[1] - outside[1]) - (total[0] - outside[0])) /
      static_cast<double>(samples[1] - samples[0]);
  std::cout << "worker allocations outside Fast DDS: " << outside[0] << " for " << samples[0]
            << " samples, " << outside[1] << " for " << samples[1] << " samples; inside Fast DDS "
            << fastdds_per_sample << " per sample\n";
  // Equal up to a few one-off growths (a container reaching a new high water mark), far below
  // one per sample.
  EXPECT_LE(outside[1], outside[0] + 16);
}

// Sample-to-pose latency between processes (probe -> service -> probe), 1 kHz, one device, next
// to a bare relay measured in the same run. Prints the figures; asserts only that poses came back.
TEST_F(ServiceTest, SampleToPoseLatency) {
  ASSERT_NO_FATAL_FAILURE(StartService(8));
  collectors_.clear();  // the probe is the only pose subscriber, as with the relay
  ChildProcess probe(
      {IMUPOS_LATENCY_EXE, "probe", "--domain", std::to_string(domain_), "--rate", "1000"},
      dir_ + "/probe.log");
  ASSERT_EQ(probe.Wait(seconds(60)), 0) << probe.Log();
  const std::string service_line = probe.Log();
  StopServiceAndCheckClean();

  int relay_domain = Domain(9);
  while (relay_domain == domain_) relay_domain = Domain(9);
  ChildProcess relay({IMUPOS_LATENCY_EXE, "relay", "--domain", std::to_string(relay_domain)},
                     dir_ + "/relay.log");
  ChildProcess bare(
      {IMUPOS_LATENCY_EXE, "probe", "--domain", std::to_string(relay_domain), "--rate", "1000"},
      dir_ + "/probe_relay.log");
  ASSERT_EQ(bare.Wait(seconds(60)), 0) << bare.Log();
  relay.Signal(SIGTERM);
  EXPECT_EQ(relay.Wait(seconds(10)), 0);
  std::cout << "imupos-service: " << service_line << "bare relay:     " << bare.Log();
  EXPECT_NE(service_line.find("latency: n="), std::string::npos);
  std::string shm_left;
  EXPECT_TRUE(ShmOfDomainCleanAfterStop(relay_domain, seconds(5), &shm_left)) << shm_left;
}

// A reader's listener that keeps every valid sample, for the test to read.
template <class T>
class KeepAll : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    T msg;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) received_.push_back(msg);
    }
  }
  std::vector<T> Received() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  mutable std::mutex mutex_;
  std::vector<T> received_;
};

// --- Batched output (service.pose_output, imupos/pose_batch) ---

// A subscriber of imupos/pose_batch: every batch, and the poses in them per device.
class PoseBatches {
 public:
  explicit PoseBatches(int domain) {
    dds::LoadQosProfiles(dds::DefaultQosFile());
    participant_ = std::make_unique<dds::Participant>(domain, TestDdsProfile(), "itest-batches");
    dds::Participant& p = *participant_;
    reader_ = p.MakeReader(p.MakeTopic(dds::kPoseBatchTopic, new msg::PoseBatchPubSubType()),
                           dds::kProfilePoseBatchReader, &batches_,
                           eprosima::fastdds::dds::StatusMask::data_available());
  }
  ~PoseBatches() { participant_.reset(); }
  bool Matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count > 0;
  }
  std::vector<msg::PoseBatch> Batches(const std::string& device) const {
    std::vector<msg::PoseBatch> out;
    for (const msg::PoseBatch& b : batches_.Received()) {
      if (b.device_id().to_string() == device) out.push_back(b);
    }
    return out;
  }
  std::vector<msg::Pose> Poses(const std::string& device) const {
    std::vector<msg::Pose> out;
    for (const msg::PoseBatch& b : Batches(device)) {
      out.insert(out.end(), b.poses().begin(), b.poses().end());
    }
    return out;
  }

 private:
  KeepAll<msg::PoseBatch> batches_;
  std::unique_ptr<dds::Participant> participant_;  // after the listener: deleted first
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// service.pose_output both: imupos/pose_batch carries every pose of imupos/pose, double for double
// and in order, each batch one device's and at most service.pose_batch_max long; batched input
// gives fewer messages than poses.
TEST_F(ServiceTest, PoseBatchesCarryEveryPoseOfThePoseTopicInOrder) {
  ASSERT_NO_FATAL_FAILURE(StartService(26, "  pose_output: both\n  pose_batch_max: 16\n"));
  PoseBatches batches(domain_);
  ASSERT_TRUE(WaitUntil([&] { return batches.Matched(); }, seconds(15)));
  const StreamSpec one = Device("single", 31, 1.0, 0.5);
  const StreamSpec many = Device("batched", 32, -0.5, 1.0);
  ChildProcess& a = StartPublisher({one}, {"--pace", "4"});
  ChildProcess& b = StartPublisher({many}, {"--pace", "4", "--batch", "8"});
  ASSERT_EQ(a.Wait(seconds(60)), 0) << a.Log();
  ASSERT_EQ(b.Wait(seconds(60)), 0) << b.Log();
  for (const StreamSpec* spec : {&one, &many}) {
    const std::string& id = spec->device_id;
    const auto readings = BuildStream(*spec);
    ASSERT_NO_FATAL_FAILURE(WaitProcessed(id, readings.size()));
    const Expected e = ComputeExpected(id, readings, config_);
    ASSERT_NO_FATAL_FAILURE(ExpectOutputs(id, e));
    ASSERT_TRUE(WaitUntil([&] { return batches.Poses(id).size() >= e.poses.size(); }, seconds(20)))
        << id << ": " << batches.Poses(id).size() << " of " << e.poses.size() << " poses batched";
    const std::vector<msg::Pose> batched = batches.Poses(id);
    ASSERT_EQ(batched.size(), e.poses.size()) << id;
    for (std::size_t i = 0; i < batched.size(); ++i) {
      ASSERT_EQ(Diff(batched[i], e.poses[i]), "") << id << " batched pose " << i;
    }
    const std::vector<msg::PoseBatch> messages = batches.Batches(id);
    for (const msg::PoseBatch& m : messages) {
      EXPECT_GE(m.poses().size(), 1u);
      EXPECT_LE(m.poses().size(), 16u);
      for (const msg::Pose& pose : m.poses()) EXPECT_EQ(pose.device_id().to_string(), id);
    }
    std::cout << id << ": " << batched.size() << " poses in " << messages.size()
              << " imupos/pose_batch messages\n";
    if (spec == &many) {
      EXPECT_LT(messages.size(), batched.size() / 2) << "input batches of 8 gave no pose batches";
    }
  }
  StopServiceAndCheckClean();
}

// service.pose_output pose_batch: every pose goes out batched, and imupos/pose stays silent.
TEST_F(ServiceTest, PoseBatchOnlyLeavesThePoseTopicSilent) {
  ASSERT_NO_FATAL_FAILURE(StartService(27, "  pose_output: pose_batch\n"));
  PoseBatches batches(domain_);
  ASSERT_TRUE(WaitUntil([&] { return batches.Matched(); }, seconds(15)));
  const StreamSpec spec = Device("quiet", 33);
  const auto readings = BuildStream(spec);
  ASSERT_NO_FATAL_FAILURE(RunPublisher({spec}, {"--pace", "4", "--batch", "16"}));
  ASSERT_NO_FATAL_FAILURE(WaitProcessed("quiet", readings.size()));
  const Expected e = ComputeExpected("quiet", readings, config_);
  ASSERT_TRUE(
      WaitUntil([&] { return batches.Poses("quiet").size() >= e.poses.size(); }, seconds(20)))
      << batches.Poses("quiet").size() << " of " << e.poses.size();
  const std::vector<msg::Pose> batched = batches.Poses("quiet");
  ASSERT_EQ(batched.size(), e.poses.size());
  for (std::size_t i = 0; i < batched.size(); ++i) {
    ASSERT_EQ(Diff(batched[i], e.poses[i]), "") << "batched pose " << i;
  }
  EXPECT_EQ(collector().PoseCount("quiet"), 0u) << "imupos/pose carried poses";
  EXPECT_EQ(collector().DeviceStatus("quiet").poses_published(), e.poses.size())
      << "the status counts the poses, batched or not";
  StopServiceAndCheckClean();
}

// --- The worker's timing on imupos/status (TimingSplit) ---

// Every status of one service that a KEEP_ALL reader received, in order.
class Statuses {
 public:
  Statuses(int domain, const std::string& service_id) : service_id_(service_id) {
    dds::LoadQosProfiles(dds::DefaultQosFile());
    participant_ = std::make_unique<dds::Participant>(domain, TestDdsProfile(), "itest-statuses");
    dds::Participant& p = *participant_;
    reader_ = p.MakeReader(p.MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType()),
                           dds::kProfileStatusReader, &statuses_,
                           eprosima::fastdds::dds::StatusMask::data_available());
  }
  ~Statuses() { participant_.reset(); }
  std::vector<msg::ServiceStatus> All() const {
    std::vector<msg::ServiceStatus> out;
    for (const msg::ServiceStatus& s : statuses_.Received()) {
      if (s.service_id().to_string() == service_id_) out.push_back(s);
    }
    return out;
  }

 private:
  std::string service_id_;
  KeepAll<msg::ServiceStatus> statuses_;
  std::unique_ptr<dds::Participant> participant_;  // after the listener: deleted first
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

// Each status says where the worker's time went since the previous one: every reading the
// estimator stepped is timed once (the periods of all statuses add up to the uptime, and their
// readings to received_total), each stage's p99 lies between its mean and its maximum, and the
// longest write names an output topic.
TEST_F(ServiceTest, StatusTimingSplitCoversEveryReadingOnceWithEachStagesMeanP99AndMax) {
  ASSERT_NO_FATAL_FAILURE(StartService(28, "", "", {}, "0.5"));
  Statuses statuses(domain_, service_id_);
  const StreamSpec single = Device("timed-a", 41);
  const StreamSpec batched = Device("timed-b", 42);
  ChildProcess& a = StartPublisher({single}, {"--pace", "4"});
  ChildProcess& b = StartPublisher({batched}, {"--pace", "4", "--batch", "8"});
  ASSERT_EQ(a.Wait(seconds(60)), 0) << a.Log();
  ASSERT_EQ(b.Wait(seconds(60)), 0) << b.Log();
  const std::uint64_t n = BuildStream(single).size() + BuildStream(batched).size();
  // Until a status after the one that saw the last reading: that period is closed too.
  ASSERT_TRUE(WaitUntil(
      [&] {
        const auto all = statuses.All();
        return all.size() >= 2 && all[all.size() - 2].received_total() >= n;
      },
      seconds(30)))
      << statuses.All().size() << " statuses";
  const std::vector<msg::ServiceStatus> all = statuses.All();
  const msg::ServiceStatus& last = all.back();
  ASSERT_EQ(last.received_total(), n);
  double period_sum_s = 0.0;
  std::uint64_t timed = 0;
  for (const msg::ServiceStatus& s : all) {
    const msg::TimingSplit& t = s.timing();
    period_sum_s += t.period_s();
    timed += t.readings();
    if (t.readings() == 0) continue;
    const std::pair<const char*, const msg::StageTiming*> stages[] = {{"dds_in", &t.dds_in()},
                                                                      {"queue", &t.queue()},
                                                                      {"estimator", &t.estimator()},
                                                                      {"dds_out", &t.dds_out()}};
    for (const auto& [name, stage] : stages) {
      EXPECT_LE(stage->p99_s(), stage->max_s()) << name;
      EXPECT_GE(stage->max_s(), stage->mean_s()) << name;
      EXPECT_LE(stage->max_s(), t.period_s() + 1.0) << name << ": longer than its period";
    }
    EXPECT_GT(t.estimator().mean_s(), 0.0);
    EXPECT_GT(t.dds_out().mean_s(), 0.0) << "a pose is written for every reading";
    EXPECT_GT(t.pass_max_s(), 0.0);
    EXPECT_GT(t.write_max_s(), 0.0);
    EXPECT_EQ(t.write_max_topic().to_string().rfind("imupos/", 0), 0u) << t.write_max_topic();
  }
  // No status missed (else the sums below could not be checked): the periods tile the uptime.
  ASSERT_NEAR(period_sum_s, last.uptime_s(), 1e-6) << all.size() << " statuses";
  EXPECT_EQ(timed, n) << "every reading timed once";
  StopServiceAndCheckClean();
}

// --- ROS 2 interoperability (ros2.enabled, docs/ros2.md). No ROS 2 here (not packaged for
// Debian 12): plain Fast DDS participants with ROS 2's topic names, type names and QoS stand in
// for a ROS 2 IMU driver (imupos-itest-ros2-pub) and for a ROS 2 subscriber (Ros2Outputs). ---

// What a ROS 2 node subscribed to a device's odom and pose topics receives.
class Ros2Outputs {
 public:
  Ros2Outputs(int domain, const std::string& ros_namespace, const std::string& device) {
    namespace fdds = eprosima::fastdds::dds;
    dds::LoadQosProfiles(dds::DefaultQosFile());
    participant_ = std::make_unique<dds::Participant>(domain, TestDdsProfile(), "itest-ros2-sub");
    dds::Participant& p = *participant_;
    odom_reader_ =
        p.MakeReader(p.MakeTopic(dds::RosTopicToDds(dds::RosOdomTopic(ros_namespace, device)),
                                 new nav_msgs::msg::OdometryPubSubType()),
                     dds::kProfileRos2OutputReader, &odom_, fdds::StatusMask::data_available());
    pose_reader_ =
        p.MakeReader(p.MakeTopic(dds::RosTopicToDds(dds::RosPoseTopic(ros_namespace, device)),
                                 new geometry_msgs::msg::PoseStampedPubSubType()),
                     dds::kProfileRos2OutputReader, &pose_, fdds::StatusMask::data_available());
  }
  ~Ros2Outputs() { participant_.reset(); }

  bool Matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus odom;
    eprosima::fastdds::dds::SubscriptionMatchedStatus pose;
    odom_reader_->get_subscription_matched_status(odom);
    pose_reader_->get_subscription_matched_status(pose);
    return odom.current_count > 0 && pose.current_count > 0;
  }
  std::vector<nav_msgs::msg::Odometry> Odometry() const { return odom_.Received(); }
  std::vector<geometry_msgs::msg::PoseStamped> Poses() const { return pose_.Received(); }

 private:
  KeepAll<nav_msgs::msg::Odometry> odom_;
  KeepAll<geometry_msgs::msg::PoseStamped> pose_;
  std::unique_ptr<dds::Participant> participant_;  // after the listeners: deleted first
  eprosima::fastdds::dds::DataReader* odom_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* pose_reader_ = nullptr;
};

std::int64_t StampNs(const builtin_interfaces::msg::Time& stamp) {
  std::int64_t t_ns = 0;
  EXPECT_TRUE(dds::StampToNs(stamp, &t_ns));
  return t_ns;
}

class Ros2Test : public ServiceTest {
 protected:
  void StartRos2Service(int domain_offset, const std::string& ros2_lines) {
    ASSERT_NO_FATAL_FAILURE(
        StartService(domain_offset, "", "ros2:\n  enabled: true\n" + ros2_lines));
  }

  ChildProcess& StartRos2Publisher(const StreamSpec& spec, const std::string& ros_topic,
                                   const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {IMUPOS_ITEST_ROS2_PUB_EXE,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--topic",
                                     ros_topic,
                                     "--stream",
                                     Encode(spec)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const std::string n = std::to_string(publishers_.size());
    const std::string go = dir_ + "/ros2pub" + n + ".go";
    argv.push_back("--go-file");
    argv.push_back(go);
    argv.push_back("--done-file");
    argv.push_back(dir_ + "/ros2pub" + n + ".done");
    const std::string log = dir_ + "/ros2pub" + n + ".log";
    const std::size_t matches_before = CountOf(service_->Log(), "ros2 input: a writer matched");
    publishers_.push_back(std::make_unique<ChildProcess>(argv, log));
    // The service's BEST_EFFORT reader drops what a writer sends before the reader's own side
    // matched it: the publisher writes once the service says it did.
    EXPECT_TRUE(WaitUntil(
        [&] {
          return CountOf(service_->Log(), "ros2 input: a writer matched") > matches_before ||
                 !publishers_.back()->running();
        },
        seconds(30)))
        << "the service's ROS 2 reader never matched the publisher";
    std::ofstream(go) << "go\n";
    return *publishers_.back();
  }
  // Tells publisher n (in start order) that the service has seen its whole stream, and waits for
  // it to end: 0 when every message was written (and, RELIABLE, acknowledged).
  int FinishRos2Publisher(std::size_t n) {
    std::ofstream(dir_ + "/ros2pub" + std::to_string(n) + ".done") << "done\n";
    return publishers_.at(n)->Wait(seconds(60));
  }
  static std::size_t CountOf(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
      ++n;
    }
    return n;
  }

  // The device's ROS outputs against its native poses (the same estimator, imupos/pose): one
  // Odometry and one PoseStamped per valid native pose (an invalid one has no ROS form), stamped
  // with the ROS input's stamp of the reading it follows, in the configured frames, the same
  // numbers, and the covariance of a valid pose (not all zeros).
  void ExpectRos2Outputs(const std::string& device, const Ros2Outputs& ros,
                         const std::vector<Reading>& readings, const std::string& frame_id,
                         const std::string& child_frame_id) {
    // The native poses first, up to the last reading the service took (the status that showed
    // every reading may arrive before the last poses do, on a loaded host).
    const std::int64_t final_t_ns = collector().DeviceStatus(device).last_t_ns();
    ASSERT_TRUE(WaitUntil(
        [&] {
          const auto poses = collector().Poses(device);
          return !poses.empty() && poses.back().t_ns() == final_t_ns;
        },
        seconds(20)))
        << device << ": the pose of the last reading never arrived on imupos/pose";
    std::map<std::int64_t, msg::Pose> native;
    for (const msg::Pose& p : collector().Poses(device)) {
      if (p.valid()) native[p.t_ns()] = p;
    }
    ASSERT_FALSE(native.empty()) << device << ": no valid pose on imupos/pose";
    const std::int64_t last_t_ns = native.rbegin()->first;
    ASSERT_TRUE(WaitUntil(
        [&] {
          const auto odom = ros.Odometry();
          const auto poses = ros.Poses();
          return !odom.empty() && !poses.empty() &&
                 StampNs(odom.back().header().stamp()) == last_t_ns &&
                 StampNs(poses.back().header().stamp()) == last_t_ns;
        },
        seconds(20)))
        << device << ": the last valid pose never arrived on the ROS topics ("
        << ros.Odometry().size() << " odometry, " << ros.Poses().size() << " poses of "
        << native.size() << ")";
    std::set<std::int64_t> input_stamps;
    for (const Reading& r : readings) input_stamps.insert(r.sample.t_ns);

    const auto odom = ros.Odometry();
    std::size_t with_covariance = 0;
    for (const nav_msgs::msg::Odometry& o : odom) {
      const std::int64_t t_ns = StampNs(o.header().stamp());
      SCOPED_TRACE(device + " odometry at " + std::to_string(t_ns));
      ASSERT_EQ(input_stamps.count(t_ns), 1u) << "not the stamp of an input message";
      ASSERT_EQ(native.count(t_ns), 1u) << "no valid native pose at that time";
      const msg::Pose& n = native.at(t_ns);
      EXPECT_EQ(o.header().frame_id(), frame_id);
      EXPECT_EQ(o.child_frame_id(), child_frame_id);
      EXPECT_EQ(o.pose().pose().position().x(), n.p_nav_m().x());
      EXPECT_EQ(o.pose().pose().position().y(), n.p_nav_m().y());
      EXPECT_EQ(o.pose().pose().position().z(), n.p_nav_m().z());
      EXPECT_EQ(o.pose().pose().orientation().w(), n.q_nav_body().w());
      EXPECT_EQ(o.pose().pose().orientation().x(), n.q_nav_body().x());
      const auto& c = o.pose().covariance();
      EXPECT_EQ(c[0], n.p_var_nav_m2().x());
      EXPECT_EQ(c[7], n.p_var_nav_m2().y());
      EXPECT_EQ(c[14], n.p_var_nav_m2().z());
      EXPECT_EQ(c[21], n.att_var_nav_rad2().x());
      EXPECT_EQ(c[35], n.att_var_nav_rad2().z());
      EXPECT_EQ(o.twist().twist().angular().z(), n.w_body_rad_s().z());
      EXPECT_EQ(o.twist().covariance()[35], config_.ros2.angular_rate_var_rad2_s2);
      if (std::any_of(c.begin(), c.end(), [](double v) { return v != 0.0; })) ++with_covariance;
    }
    EXPECT_EQ(with_covariance, odom.size()) << "a valid pose has a covariance";
    for (const geometry_msgs::msg::PoseStamped& p : ros.Poses()) {
      const std::int64_t t_ns = StampNs(p.header().stamp());
      SCOPED_TRACE(device + " pose at " + std::to_string(t_ns));
      ASSERT_EQ(native.count(t_ns), 1u);
      EXPECT_EQ(p.header().frame_id(), frame_id);
      EXPECT_EQ(p.pose().position().x(), native.at(t_ns).p_nav_m().x());
      EXPECT_EQ(p.pose().orientation().z(), native.at(t_ns).q_nav_body().z());
    }
    std::cout << device << ": " << odom.size() << " odometry and " << ros.Poses().size()
              << " poses on ROS 2 topics for " << native.size() << " valid native poses\n";
  }
};

// sensor_msgs/Imu from a BEST_EFFORT writer (a ROS 2 driver's sensor-data QoS) on
// /imupos/<device>/imu goes through the service's per-device path like imupos/imu, and
// nav_msgs/Odometry and geometry_msgs/PoseStamped come out on /imupos/<device>/odom and /pose with
// the input's stamps, the configured frames and the pose's covariance.
TEST_F(Ros2Test, Ros2BestEffortImuGivesOdometryAndPoseWithItsStampsFramesAndCovariance) {
  ASSERT_NO_FATAL_FAILURE(StartRos2Service(20, "  devices: \"rosimu\"\n  frame_id: \"world\"\n"));
  Ros2Outputs ros(domain_, "imupos", "rosimu");
  ASSERT_TRUE(WaitUntil([&] { return ros.Matched(); }, seconds(15)))
      << "the service's odom and pose writers never matched";
  const StreamSpec spec = Device("rosimu", 21, 1.0, -1.5);
  const std::vector<Reading> readings = BuildStream(spec);
  ChildProcess& pub = StartRos2Publisher(spec, "/imupos/rosimu/imu", {"--pace", "2"});
  // BEST_EFFORT: what DDS lost on the way shows as missing (by the writer's sample sequence).
  ASSERT_TRUE(WaitUntil(
      [&] {
        const msg::DeviceStatus s = collector().DeviceStatus("rosimu");
        return s.received() + s.seq_missing() >= readings.size();
      },
      seconds(60)))
      << "received " << collector().DeviceStatus("rosimu").received() << " of " << readings.size()
      << "\n"
      << pub.Log();
  ASSERT_EQ(FinishRos2Publisher(0), 0) << pub.Log();
  ASSERT_NO_FATAL_FAILURE(ExpectRos2Outputs("rosimu", ros, readings, "world", "rosimu"));
  const msg::DeviceStatus s = collector().DeviceStatus("rosimu");
  EXPECT_EQ(s.accepted(), s.received());
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.ros2_rejected_bad_stamp() + status.ros2_rejected_no_gyro() +
                status.ros2_rejected_no_accel(),
            0u);
  StopServiceAndCheckClean();
}

// A RELIABLE writer (ROS 2's default QoS) matches the service's BEST_EFFORT reader too, on a
// topic of its own mapped to the device (ros2.devices "device=/topic"): what it loses is counted;
// and Imu messages without a gyro or accelerometer (covariance[0] = -1) or without a stamp are
// refused and counted by reason, never reaching the estimator.
TEST_F(Ros2Test, Ros2ReliableImuWriterMatchesTooAndImuWithoutGyroOrAccelIsRefusedAndCounted) {
  ASSERT_NO_FATAL_FAILURE(StartRos2Service(
      21, "  devices: \"relimu=/sensors/imu_data\"\n  child_frame_id: \"{device}_link\"\n"));
  Ros2Outputs ros(domain_, "imupos", "relimu");
  ASSERT_TRUE(WaitUntil([&] { return ros.Matched(); }, seconds(15)));
  const StreamSpec spec = Device("relimu", 22);
  const std::vector<Reading> readings = BuildStream(spec);
  ChildProcess& pub = StartRos2Publisher(
      spec, "/sensors/imu_data",
      {"--reliable", "--pace", "4", "--no-gyro", "3", "--no-accel", "2", "--no-stamp", "1"});
  // The service's reader is BEST_EFFORT (to match a sensor driver's QoS too), so a RELIABLE
  // writer reaches it best effort: on a loaded host a message can be lost on the way, and must
  // then be counted as missing (the writer's sequence numbers show it).
  ASSERT_TRUE(WaitUntil(
      [&] {
        const msg::DeviceStatus d = collector().DeviceStatus("relimu");
        return d.received() + d.seq_missing() >= readings.size();
      },
      seconds(60)))
      << "relimu: received " << collector().DeviceStatus("relimu").received() << " of "
      << readings.size() << "\n"
      << pub.Log();
  ASSERT_EQ(FinishRos2Publisher(0), 0) << pub.Log();
  // The refused messages came first: the status that shows every reading counts them.
  const msg::DeviceStatus s = collector().DeviceStatus("relimu");
  EXPECT_EQ(s.received() + s.seq_missing(), readings.size())
      << "a refused message reached the estimator, or a loss was not counted";
  EXPECT_EQ(s.accepted(), s.received());
  EXPECT_LE(s.seq_missing(), readings.size() / 100) << "more than 1 % lost on loopback";
  const msg::ServiceStatus status = collector().LastStatus();
  EXPECT_EQ(status.ros2_rejected_no_gyro(), 3u);
  EXPECT_EQ(status.ros2_rejected_no_accel(), 2u);
  EXPECT_EQ(status.ros2_rejected_bad_stamp(), 1u);
  ASSERT_NO_FATAL_FAILURE(ExpectRos2Outputs("relimu", ros, readings, "odom", "relimu_link"));
  StopServiceAndCheckClean();
}

// ros2.enabled with no device to serve is a configuration error: the service does not start.
TEST_F(ServiceTest, Ros2EnabledWithoutDevicesStopsStartup) {
  const std::string path = dir_ + "/ros2.yaml";
  std::ofstream(path) << "ros2:\n  enabled: true\n";
  ChildProcess p({IMUPOS_SERVICE_EXE, "--config", path, "--dds-profile", TestDdsProfile()},
                 dir_ + "/service.log");
  EXPECT_EQ(p.Wait(seconds(10)), 2);
  EXPECT_NE(p.Log().find("ros2.enabled = true: ros2.devices must name at least one device"),
            std::string::npos)
      << p.Log();
  EXPECT_EQ(p.Log().find("running on domain"), std::string::npos) << p.Log();
}

}  // namespace
}  // namespace imupos::itest
