// imupos-bench-scaling: how many devices at 1 kHz imupos-service serves without loss.
//
//   imupos-bench-scaling [--batch B] [--pose-rate HZ] [--pose-batch] [--duration S]
//                        [--search-duration S] [--devices N] [--max-devices N] [--udp]
//                        [--relay | --relay-handoff]
//                        [--smoke] [--work DIR] [--security-dir DIR]
//
// This process is every device and the pose subscriber: one DataWriter publishes N devices at
// 1 kHz of device time each (a simulated BMI-class recording, each device at its own place in
// it), as single readings on imupos/imu (B = 1) or as batches of B readings on imupos/imu_batch
// (each device one batch every B ms, the devices spread over the milliseconds); a reader counts
// the poses per device, another keeps the service's last imupos/status. The service runs as its
// own process (max_devices 1024, service.pose_rate_hz = --pose-rate), on a DDS domain of its own
// per point. --pose-batch: the service writes its poses on imupos/pose_batch only
// (service.pose_output pose_batch) and the reader counts the poses in the batches.
//
// A point (N devices for S seconds) passes when nothing is lost:
//   - the publisher kept the pace (else the machine, not the service, is the limit);
//   - the service's status: received_total = readings sent, and no seq_missing, queue overflow,
//     rejected or refused reading, DDS sample lost/rejected, publish error;
//   - the poses received = readings sent (pose rate 0: a pose per reading), or = the service's
//     poses_published_total (with a pose rate, which decimates them).
// Search: N = 10, 20, 40, ... up to the first failure (at --search-duration), two bisection
// steps between the last pass and the first failure, then the largest pass is confirmed at
// --duration (30 s; if that fails, the previous pass is tried). --devices N measures one point.
// Each point reports the service's CPU use (utime + stime from /proc/PID/stat over the publishing
// window, % of one core) and its RSS growth per device (VmRSS after the run minus before the
// first reading, / N).
//
// --relay runs the same ladder against imupos-bench-relay (single readings, a pose each, loss =
// poses received vs sent): the ceiling of Fast DDS itself on this machine, the baseline that the
// service's ceiling is compared with. --relay-handoff: the relay with the service's SampleQueue
// and worker thread (a pose written from the listener blocks Fast DDS's receive thread, which
// then collapses earlier than the service does). --udp: the UDP-only profile. --security-dir DIR
// (scripts/security.sh): the service and this process with DDS Security, for the cost of
// security on the ceiling (docs/security.md: the same ladder run open, then secured).
//
// Ends with `RESULT {json}`. Exit codes: 0 done, 1 the service failed, 2 bad arguments.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "imupos/cli/command_line.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "matched.hpp"
#include "proc.hpp"
#include "recording.hpp"
#include "security_config.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace idds = imupos::dds;
namespace ib = imupos::bench;
namespace msg = imupos::msg;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr std::size_t kMaxDevices = 1024;  // the QoS profiles' max_instances
constexpr double kDeviceRateHz = 1000.0;

std::string DeviceId(std::size_t d) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "s%04u", static_cast<unsigned>(d % 10000));
  return buf;
}

// Counts the poses per device, from imupos/pose or (batched) from imupos/pose_batch.
class PoseCounter : public fdds::DataReaderListener {
 public:
  explicit PoseCounter(bool batched) : batched_(batched), counts_(kMaxDevices) {
    for (auto& c : counts_) c.store(0);
    batch_.poses().reserve(64);
  }
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    void* sample = batched_ ? static_cast<void*>(&batch_) : &pose_;
    while (reader->take_next_sample(sample, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      if (!batched_) {
        Count(pose_.device_id().c_str(), 1);
      } else if (!batch_.poses().empty()) {
        Count(batch_.device_id().c_str(), batch_.poses().size());
      }
    }
  }
  std::uint64_t total() const { return total_.load(); }

 private:
  void Count(const char* device_id, std::size_t n) {
    const std::size_t d = static_cast<std::size_t>(std::atoi(device_id + 1));
    if (d < counts_.size()) counts_[d].fetch_add(n, std::memory_order_relaxed);
    total_.fetch_add(n, std::memory_order_relaxed);
  }

  const bool batched_;
  std::vector<std::atomic<std::uint64_t>> counts_;
  std::atomic<std::uint64_t> total_{0};
  std::mutex mutex_;
  msg::Pose pose_;
  msg::PoseBatch batch_;
  fdds::SampleInfo info_;
};

class StatusKeeper : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&status_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      last_ = status_;
      ++count_;
      Worst(status_.timing());
    }
  }
  // The worst of every status's timing split so far (the stall a run had, wherever it fell).
  struct WorstTiming {
    double write_max_s = 0.0;
    std::string write_max_topic;
    double pass_max_s = 0.0;
    double queue_p99_s = 0.0, queue_max_s = 0.0;
    double estimator_p99_s = 0.0, estimator_max_s = 0.0;
    double dds_out_p99_s = 0.0, dds_out_max_s = 0.0;
    double dds_in_p99_s = 0.0, dds_in_max_s = 0.0;
  };
  WorstTiming worst() {
    std::lock_guard<std::mutex> lock(mutex_);
    return worst_;
  }
  std::uint64_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  msg::ServiceStatus last() {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_;
  }

 private:
  void Worst(const msg::TimingSplit& t) {
    WorstTiming& w = worst_;
    if (t.write_max_s() > w.write_max_s) {
      w.write_max_s = t.write_max_s();
      w.write_max_topic = t.write_max_topic().to_string();
    }
    w.pass_max_s = std::max(w.pass_max_s, t.pass_max_s());
    w.queue_p99_s = std::max(w.queue_p99_s, t.queue().p99_s());
    w.queue_max_s = std::max(w.queue_max_s, t.queue().max_s());
    w.estimator_p99_s = std::max(w.estimator_p99_s, t.estimator().p99_s());
    w.estimator_max_s = std::max(w.estimator_max_s, t.estimator().max_s());
    w.dds_out_p99_s = std::max(w.dds_out_p99_s, t.dds_out().p99_s());
    w.dds_out_max_s = std::max(w.dds_out_max_s, t.dds_out().max_s());
    w.dds_in_p99_s = std::max(w.dds_in_p99_s, t.dds_in().p99_s());
    w.dds_in_max_s = std::max(w.dds_in_max_s, t.dds_in().max_s());
  }

  std::mutex mutex_;
  msg::ServiceStatus status_, last_;
  fdds::SampleInfo info_;
  std::uint64_t count_ = 0;
  WorstTiming worst_;
};

struct Settings {
  std::size_t batch = 1;
  double pose_rate_hz = 0.0;
  bool pose_batch = false;       // the service's poses on imupos/pose_batch (--pose-batch)
  bool step_on_receive = false;  // service.step_on_receive (--step-on-receive)
  double duration_s = 30.0;
  double search_duration_s = 8.0;
  std::string work = "/tmp/imupos-bench-scaling";
  // The benchmark's DDS profile (loopback, or loopback_udp with --udp) for every participant.
  std::string dds_profile = ib::TestDdsProfile();
  bool relay = false;    // the bare relay instead of the service: the baseline of this machine
  bool handoff = false;  // the relay with the service's queue and worker (--relay-handoff)
  // --security-dir: the service and this process with DDS Security (identities service and
  // probe of that directory); empty: open.
  std::string security_dir;
};

struct Point {
  std::size_t devices = 0;
  double duration_s = 0.0;
  bool pass = false;
  std::string why;  // the first reason it failed
  std::uint64_t sent = 0, poses = 0;
  msg::ServiceStatus status;
  StatusKeeper::WorstTiming timing;  // the worst of the run's statuses
  bool kept_pace = false;
  double publish_s = 0.0;
  double service_cpu_pct = 0.0, bench_cpu_pct = 0.0;
  double rss_before = 0.0, rss_after = 0.0;
  int exit_code = 0;
  std::size_t shm_left = 0;
};

double SelfCpuSeconds() { return ib::ProcCpuSeconds(getpid()); }

Point RunPoint(const Settings& st, std::size_t n, double duration_s,
               const std::vector<imupos::core::ImuSample>& rec) {
  Point pt;
  pt.devices = n;
  pt.duration_s = duration_s;
  const int domain = ib::PickFreeDomain();
  const std::string tag = "n" + std::to_string(n) + "_b" + std::to_string(st.batch) + "_r" +
                          std::to_string(static_cast<int>(st.pose_rate_hz)) +
                          (st.pose_batch ? "_pb" : "") + (st.step_on_receive ? "_rx" : "");
  const std::string config_path = st.work + "/service_" + tag + ".yaml";
  {
    std::ofstream cfg(config_path);
    cfg << "service:\n  dds_profile: " << st.dds_profile << "\n  max_devices: " << kMaxDevices
        << "\n  pose_rate_hz: " << st.pose_rate_hz
        << "\n  pose_output: " << (st.pose_batch ? "pose_batch" : "pose")
        << "\n  step_on_receive: " << (st.step_on_receive ? "true" : "false")
        << "\n  status_period_s: 0.5\n  stale_after_s: 10.0\n  release_after_s: 60.0\n"
           "  log_level: warn\n"
        << (st.security_dir.empty() ? std::string() : ib::SecuritySection(st.security_dir));
  }
  const std::int64_t period_ns = rec.back().t_ns - rec.front().t_ns + (rec[1].t_ns - rec[0].t_ns);
  PoseCounter poses(st.pose_batch);
  StatusKeeper status;
  {
    const std::vector<std::string> command =
        st.relay ? std::vector<std::string>{IMUPOS_BENCH_RELAY_EXE,
                                            "--dds-profile",
                                            st.dds_profile,
                                            "--domain",
                                            std::to_string(domain),
                                            st.handoff ? "--handoff" : "--direct"}
                 : std::vector<std::string>{IMUPOS_BENCH_SERVICE_EXE, "--config", config_path,
                                            "--domain", std::to_string(domain)};
    ib::Child service(command, st.work + (st.relay ? "/relay_" : "/service_") + tag + ".log");
    {
      idds::Participant participant(domain, st.dds_profile, "imupos-bench-scaling",
                                    st.security_dir.empty()
                                        ? idds::SecurityFiles{}
                                        : idds::SecurityFilesInDir(st.security_dir, "probe"));
      const bool batched = st.batch > 1;
      fdds::DataWriter* writer =
          batched ? participant.MakeWriter(
                        participant.MakeTopic(idds::kImuBatchTopic, new msg::ImuBatchPubSubType()),
                        idds::kProfileImuBatchWriter)
                  : participant.MakeWriter(
                        participant.MakeTopic(idds::kImuTopic, new msg::ImuPubSubType()),
                        idds::kProfileImuWriter);
      fdds::DataReader* pose_reader =
          st.pose_batch
              ? participant.MakeReader(
                    participant.MakeTopic(idds::kPoseBatchTopic, new msg::PoseBatchPubSubType()),
                    idds::kProfilePoseBatchReader, &poses, fdds::StatusMask::data_available())
              : participant.MakeReader(
                    participant.MakeTopic(idds::kPoseTopic, new msg::PosePubSubType()),
                    idds::kProfilePoseReader, &poses, fdds::StatusMask::data_available());
      fdds::DataReader* status_reader = participant.MakeReader(
          participant.MakeTopic(idds::kStatusTopic, new msg::ServiceStatusPubSubType()),
          idds::kProfileStatusReader, &status, fdds::StatusMask::data_available());
      const bool matched = ib::WaitMatched(writer, pose_reader, std::chrono::seconds(20),
                                           [&] { return st.relay || status.count() > 0; });
      if (!matched) {
        pt.why = "no match with the service";
        pose_reader->set_listener(nullptr);
        status_reader->set_listener(nullptr);
        pt.exit_code = service.Stop();
        return pt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(300));

      struct Device {
        std::string id;
        std::size_t next = 0;
        std::int64_t offset_ns = 0;
        std::uint64_t seq = 0;
      };
      std::vector<Device> devices(n);
      for (std::size_t d = 0; d < n; ++d) {
        devices[d].id = DeviceId(d);
        devices[d].next = (d * 7919) % rec.size();
      }
      auto next_reading = [&](Device& dev, msg::ImuReading* out) {
        imupos::core::ImuSample s = rec[dev.next];
        s.t_ns += dev.offset_ns;
        if (++dev.next == rec.size()) {
          dev.next = 0;
          dev.offset_ns += period_ns;
        }
        idds::ToMsg(s, dev.seq++, out);
      };
      msg::Imu imu;
      msg::ImuBatch batch;
      batch.readings().resize(st.batch);

      pt.rss_before = ib::ProcRssBytes(service.pid());
      const double cpu0 = ib::ProcCpuSeconds(service.pid());
      const double self0 = SelfCpuSeconds();
      const auto ticks = static_cast<std::size_t>(duration_s * kDeviceRateHz);
      const auto start = std::chrono::steady_clock::now();
      for (std::size_t tick = 0; tick < ticks; ++tick) {
        std::this_thread::sleep_until(start + std::chrono::microseconds(tick * 1000));
        for (std::size_t d = 0; d < n; ++d) {
          Device& dev = devices[d];
          if (!batched) {
            imu.device_id(dev.id);
            next_reading(dev, &imu.reading());
            writer->write(&imu, fdds::HANDLE_NIL);
            ++pt.sent;
          } else if ((tick + 1) % st.batch == d % st.batch) {
            // Device d sends the B readings of the last B ms, in its own millisecond slot.
            batch.device_id(dev.id);
            for (auto& r : batch.readings()) next_reading(dev, &r);
            writer->write(&batch, fdds::HANDLE_NIL);
            pt.sent += st.batch;
          }
        }
      }
      pt.publish_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu1 = ib::ProcCpuSeconds(service.pid());
      const double self1 = SelfCpuSeconds();
      pt.kept_pace = pt.publish_s <= duration_s * 1.02 + 0.05;
      pt.service_cpu_pct = 100.0 * (cpu1 - cpu0) / pt.publish_s;
      pt.bench_cpu_pct = 100.0 * (self1 - self0) / pt.publish_s;

      // Drain: until the poses stop coming (or all arrived), then two fresh statuses.
      std::uint64_t last = poses.total();
      auto last_change = std::chrono::steady_clock::now();
      const auto drain_deadline = last_change + std::chrono::seconds(10);
      while (std::chrono::steady_clock::now() < drain_deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const std::uint64_t now_total = poses.total();
        if (now_total != last) {
          last = now_total;
          last_change = std::chrono::steady_clock::now();
        } else if (st.pose_rate_hz <= 0.0 && now_total >= pt.sent) {
          break;
        } else if (std::chrono::steady_clock::now() - last_change > std::chrono::seconds(1)) {
          break;
        }
      }
      const std::uint64_t statuses = status.count();
      if (!st.relay) {
        ib::WaitUntil([&] { return status.count() >= statuses + 2; }, std::chrono::seconds(3));
      }
      pt.rss_after = ib::ProcRssBytes(service.pid());
      pt.poses = poses.total();
      pt.status = status.last();
      pt.timing = status.worst();
      pose_reader->set_listener(nullptr);
      status_reader->set_listener(nullptr);
    }
    pt.exit_code = service.Stop();
  }
  ib::WaitUntil([&] { return ib::ShmFilesOfDomain(domain).empty(); }, std::chrono::seconds(2));
  pt.shm_left = ib::ShmFilesOfDomain(domain).size();

  const msg::ServiceStatus& s = pt.status;
  auto fail = [&](const std::string& why) {
    if (pt.why.empty()) pt.why = why;
  };
  if (!pt.kept_pace) fail("publisher could not keep the pace");
  if (!st.relay) {
    if (s.samples_queue_overflow() > 0) fail("queue overflow");
    if (s.seq_missing_total() > 0) fail("readings missing at the service");
    if (s.received_total() != pt.sent) fail("service received != sent");
    if (s.rejected_total() > 0 || s.samples_refused() > 0) fail("rejected or refused readings");
    if (s.dds_samples_lost() > 0 || s.dds_samples_rejected() > 0) {
      fail("DDS samples lost/rejected");
    }
    if (s.publish_errors() > 0) fail("publish errors");
  }
  if (st.relay || st.pose_rate_hz <= 0.0 ? pt.poses != pt.sent
                                         : pt.poses != s.poses_published_total()) {
    fail("poses lost");
  }
  if (pt.exit_code != 0) fail("service exit code " + std::to_string(pt.exit_code));
  pt.pass = pt.why.empty();
  std::printf(
      "N=%4zu %4.1fs %s: sent=%llu service_received=%llu poses=%llu published=%llu "
      "seq_missing=%llu overflow=%llu queue_hw=%u dds_lost=%llu service_cpu=%.0f%% "
      "bench_cpu=%.0f%% rss/device=%.0f B publish_s=%.2f%s%s\n",
      n, duration_s, pt.pass ? "PASS" : "FAIL", static_cast<unsigned long long>(pt.sent),
      static_cast<unsigned long long>(s.received_total()),
      static_cast<unsigned long long>(pt.poses),
      static_cast<unsigned long long>(s.poses_published_total()),
      static_cast<unsigned long long>(s.seq_missing_total()),
      static_cast<unsigned long long>(s.samples_queue_overflow()), s.queue_high_water(),
      static_cast<unsigned long long>(s.dds_samples_lost()), pt.service_cpu_pct, pt.bench_cpu_pct,
      (pt.rss_after - pt.rss_before) / static_cast<double>(n), pt.publish_s, pt.pass ? "" : " -- ",
      pt.why.c_str());
  if (!st.relay) {
    const StatusKeeper::WorstTiming& w = pt.timing;
    std::printf(
        "       worker (worst status), p99/max ms: dds in %.3f/%.3f, queue %.3f/%.3f, estimator "
        "%.4f/%.3f, dds out %.3f/%.3f; longest write %.3f ms (%s), longest pass %.3f ms\n",
        w.dds_in_p99_s * 1e3, w.dds_in_max_s * 1e3, w.queue_p99_s * 1e3, w.queue_max_s * 1e3,
        w.estimator_p99_s * 1e3, w.estimator_max_s * 1e3, w.dds_out_p99_s * 1e3,
        w.dds_out_max_s * 1e3, w.write_max_s * 1e3,
        w.write_max_topic.empty() ? "none" : w.write_max_topic.c_str(), w.pass_max_s * 1e3);
  }
  std::fflush(stdout);
  return pt;
}

ib::Json PointJson(const Point& p) {
  ib::Json j;
  j.Add("devices", static_cast<std::uint64_t>(p.devices))
      .Add("duration_s", p.duration_s)
      .Add("pass", p.pass)
      .Add("why", p.why)
      .Add("sent", p.sent)
      .Add("poses_received", p.poses)
      .Add("service_received", static_cast<std::uint64_t>(p.status.received_total()))
      .Add("seq_missing", static_cast<std::uint64_t>(p.status.seq_missing_total()))
      .Add("queue_overflow", static_cast<std::uint64_t>(p.status.samples_queue_overflow()))
      .Add("queue_high_water", static_cast<std::uint64_t>(p.status.queue_high_water()))
      .Add("service_cpu_pct", p.service_cpu_pct)
      .Add("bench_cpu_pct", p.bench_cpu_pct)
      .Add("rss_per_device_bytes", (p.rss_after - p.rss_before) / static_cast<double>(p.devices))
      .Add("rss_after_bytes", p.rss_after)
      .Add("shm_files_left", static_cast<std::uint64_t>(p.shm_left))
      .Add("worker_write_max_s", p.timing.write_max_s)
      .Add("worker_write_max_topic", p.timing.write_max_topic)
      .Add("worker_pass_max_s", p.timing.pass_max_s)
      .Add("worker_queue_p99_s", p.timing.queue_p99_s)
      .Add("worker_queue_max_s", p.timing.queue_max_s)
      .Add("worker_estimator_p99_s", p.timing.estimator_p99_s)
      .Add("worker_estimator_max_s", p.timing.estimator_max_s)
      .Add("worker_dds_out_p99_s", p.timing.dds_out_p99_s)
      .Add("worker_dds_out_max_s", p.timing.dds_out_max_s)
      .Add("worker_dds_in_p99_s", p.timing.dds_in_p99_s)
      .Add("worker_dds_in_max_s", p.timing.dds_in_max_s);
  return j;
}

constexpr const char* kUsage =
    "usage: imupos-bench-scaling [--batch B] [--pose-rate HZ] [--duration S] [--search-duration "
    "S]\n"
    "                            [--devices N] [--max-devices N] [--udp] [--relay | "
    "--relay-handoff]\n"
    "                            [--step-on-receive] [--smoke] [--work DIR]\n"
    "\n"
    "How many devices at 1 kHz imupos-service (or the bare relay) serves without loss: a\n"
    "search N = 10, 20, 40, ... to the first failure, bisected, the largest pass confirmed\n"
    "(docs/performance.md). Ends with one RESULT {json} line.\n";

const imupos::cli::Program kProgram{"imupos-bench-scaling", kUsage};

struct Args {
  Settings st;
  long batch = 1;
  bool smoke = false;
  long fixed = -1;  // --devices: one point
  long max_devices = static_cast<long>(kMaxDevices);
  bool duration_given = false, search_given = false;
  bool udp = false, relay_handoff = false;
};

void DefineOptions(CLI::App& app, Args* a) {
  namespace cli = imupos::cli;
  Settings& st = a->st;
  const long max = static_cast<long>(kMaxDevices);
  cli::AddInt(app, "--batch", &a->batch, 1, 64,
              "B readings per message on imupos/imu_batch (1: single readings on imupos/imu)")
      ->type_name("B");
  cli::AddDouble(
      app, "--pose-rate", &st.pose_rate_hz, "a number >= 0 (Hz)", [](double v) { return v >= 0.0; },
      "service.pose_rate_hz (0: a pose for every reading)")
      ->type_name("HZ");
  app.add_flag("--pose-batch", st.pose_batch,
               "the service writes its poses on imupos/pose_batch only (service.pose_output "
               "pose_batch); the poses in the batches are counted");
  cli::AddDouble(
      app, "--duration", &st.duration_s, "a number of seconds > 0",
      [](double v) { return v > 0.0; },
      "seconds of the confirming run (and of --devices' point); 1.5 with --smoke")
      ->type_name("S");
  cli::AddDouble(
      app, "--search-duration", &st.search_duration_s, "a number of seconds > 0",
      [](double v) { return v > 0.0; }, "seconds of each search point; 1 with --smoke")
      ->type_name("S");
  cli::AddInt(app, "--devices", &a->fixed, 1, max, "measure this one point instead of searching")
      ->default_str("");
  cli::AddInt(app, "--max-devices", &a->max_devices, 1, max,
              "the search's upper bound (at most 20 with --smoke)");
  app.add_flag("--step-on-receive", st.step_on_receive,
               "the service steps readings on the receive thread while its worker is idle "
               "(service.step_on_receive)");
  app.add_flag("--udp", a->udp, "the UDP-only profile (the tests' profile + _udp)");
  app.add_flag("--relay", st.relay, "measure imupos-bench-relay, the bare Fast DDS baseline");
  app.add_flag("--relay-handoff", a->relay_handoff,
               "measure the relay with the service's SampleQueue and worker thread");
  app.add_option("--security-dir", st.security_dir,
                 "the service and the devices with DDS Security (docs/security.md): DIR made by "
                 "scripts/security.sh, identities service and probe")
      ->type_name("DIR");
  app.add_flag("--smoke", a->smoke, "a short run for CTest");
  app.add_option("--work", st.work, "where the configurations and the children's logs go")
      ->type_name("DIR")
      ->capture_default_str();
  app.final_callback([&app, a] {
    a->duration_given = app.count("--duration") > 0;
    a->search_given = app.count("--search-duration") > 0;
    a->st.batch = static_cast<std::size_t>(a->batch);
    if (a->relay_handoff) a->st.relay = a->st.handoff = true;
    if (a->udp) a->st.dds_profile = ib::TestDdsProfile() + "_udp";
    if (a->st.relay && !a->st.security_dir.empty()) {
      throw imupos::cli::UsageError("--security-dir secures the service: not with the relay");
    }
    if (a->st.relay && (a->st.batch > 1 || a->st.pose_rate_hz > 0.0 || a->st.pose_batch)) {
      throw imupos::cli::UsageError(
          "the relay takes single readings only, a pose for each: no --batch, --pose-rate or "
          "--pose-batch");
    }
  });
  app.footer("Exit codes: 0 done, 1 the service failed, 2 bad arguments.");
}

int Run(const Args& args) {
  Settings st = args.st;
  const bool smoke = args.smoke;
  const long fixed = args.fixed;
  std::size_t max_devices = static_cast<std::size_t>(args.max_devices);
  const bool duration_given = args.duration_given, search_given = args.search_given;
  if (smoke) {
    if (!duration_given) st.duration_s = 1.5;
    if (!search_given) st.search_duration_s = 1.0;
    if (fixed < 0) max_devices = std::min<std::size_t>(max_devices, 20);
  }
  std::filesystem::create_directories(st.work);
  idds::LoadQosProfiles(idds::DefaultQosFile());
  const auto rec = ib::RealisticRecording(kDeviceRateHz);
  const double load_before = ib::LoadAverage1();
  const auto unmapped_before = ib::UnmappedFastDdsShmFiles();

  std::vector<Point> points;
  Point best;  // the largest confirmed pass
  bool confirmed = false;
  if (fixed > 0) {
    points.push_back(RunPoint(st, static_cast<std::size_t>(fixed), st.duration_s, rec));
    confirmed = points.back().pass;
    if (confirmed) best = points.back();
  } else {
    std::size_t pass_n = 0, fail_n = 0, prev_pass_n = 0;
    for (std::size_t n = std::min<std::size_t>(10, max_devices);;
         n = std::min(n * 2, max_devices)) {
      points.push_back(RunPoint(st, n, st.search_duration_s, rec));
      if (!points.back().pass) {
        fail_n = n;
        break;
      }
      prev_pass_n = pass_n;
      pass_n = n;
      if (n == max_devices) break;
    }
    // Two bisection steps between the last pass and the first failure.
    for (int step = 0;
         step < 2 && fail_n > 0 && fail_n - pass_n > std::max<std::size_t>(pass_n / 8, 1); ++step) {
      const std::size_t mid = (pass_n + fail_n) / 2;
      points.push_back(RunPoint(st, mid, st.search_duration_s, rec));
      if (points.back().pass) {
        prev_pass_n = pass_n;
        pass_n = mid;
      } else {
        fail_n = mid;
      }
    }
    // Confirm at the full duration; on failure, the previous pass once.
    for (std::size_t candidate : {pass_n, prev_pass_n}) {
      if (candidate == 0) continue;
      points.push_back(RunPoint(st, candidate, st.duration_s, rec));
      if (points.back().pass) {
        best = points.back();
        confirmed = true;
        break;
      }
    }
  }

  bool service_failed = false;
  std::string series;
  for (const auto& p : points) {
    if (p.exit_code != 0) service_failed = true;
    if (!series.empty()) series += ",";
    series += PointJson(p).str();
  }
  ib::Json json;
  json.Add("bench", "scaling")
      .Add("target", st.handoff ? "relay_handoff"
                     : st.relay ? "relay"
                                : "service")
      .Add("transport", st.dds_profile == ib::TestDdsProfile() ? "shm" : "udp")
      .Add("dds_profile", st.dds_profile)
      .Add("secured", !st.security_dir.empty())
      .Add("device_rate_hz", kDeviceRateHz)
      .Add("batch", static_cast<std::uint64_t>(st.batch))
      .Add("pose_rate_hz", st.pose_rate_hz)
      .Add("pose_output", st.pose_batch ? "pose_batch" : "pose")
      .Add("step_on_receive", st.step_on_receive)
      .Add("duration_s", st.duration_s)
      .Add("smoke", smoke)
      .Add("max_devices_zero_loss", static_cast<std::uint64_t>(confirmed ? best.devices : 0))
      .Add("target_devices", 200)
      .Add("meets_target", confirmed && best.devices >= 200);
  if (confirmed) {
    json.Add("service_cpu_pct", best.service_cpu_pct)
        .Add("bench_cpu_pct", best.bench_cpu_pct)
        .Add("rss_per_device_bytes",
             (best.rss_after - best.rss_before) / static_cast<double>(best.devices));
  }
  for (const auto& p : points) {
    if (!p.pass) {
      json.Add("first_failure_devices", static_cast<std::uint64_t>(p.devices))
          .Add("first_failure_why", p.why);
      break;
    }
  }
  json.Add("shm_unmapped_new", static_cast<std::uint64_t>(ib::NewUnmappedShmFiles(unmapped_before)))
      .Add("nproc", ib::OnlineCpus())
      .Add("load1_before", load_before)
      .Add("load1_after", ib::LoadAverage1());
  // The series is an array of objects: appended by hand (the builder has no arrays).
  std::string line = json.str();
  line.pop_back();
  line += ",\"points\":[" + series + "]}";
  std::printf("RESULT %s\n", line.c_str());
  std::fflush(stdout);
  return service_failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return imupos::cli::RunProgram(kProgram, argc, argv, DefineOptions, Run);
}
