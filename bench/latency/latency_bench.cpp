// imupos-bench-latency: sample-to-pose latency between processes, imupos-service against a bare
// Fast DDS relay (imupos-bench-relay) measured in the same run, same QoS and transport.
//
//   imupos-bench-latency --transport shm|udp --rate HZ|max [--count N] [--skip N] [--rounds R]
//                        [--smoke] [--work DIR] [--security-dir DIR] [--spin-us US]
//                        [--step-on-receive]
//
// This process is the probe: it publishes one device on imupos/imu (a simulated BMI-class
// recording at 1 kHz device time, rest and motion, so the estimator does its real work) and
// subscribes to imupos/pose in the same process. The latency of reading k is the steady-clock
// time from just before its write() to the arrival (in the pose listener) of the pose whose
// source_seq is k. --rate HZ publishes open loop at HZ; --rate max closed loop: reading k + 1 is
// written as soon as the pose of k arrived (the highest rate one device can drive, no queueing).
// The first --skip readings of each round are warm-up and not counted.
//
// Targets, each a fresh child process on a DDS domain of its own: the service (with
// service.dds_profile the chosen profile), the bare relay (pose written from the reader's
// listener), and the relay with the service's thread hand-off (--handoff: its SampleQueue and a
// worker). They run in alternation, --rounds times (the order rotated each round), and each
// target's latencies are pooled, so that a change in the machine's load hits all of them alike.
// After each child stops, its exit code and the domain's shared-memory files are checked.
//
// --security-dir DIR (scripts/security.sh) adds a fourth target, the service with DDS Security
// (identity service; the probe's participant secured too, identity probe): the cost of security
// as secured_ratio_* = secured service / open service, in the same run (docs/security.md).
// --spin-us US adds the service with service.worker_spin_us = US (the worker polls the empty
// queue that long before it sleeps): spin_ratio_* against the relay, spin_vs_service_* against
// the service without it.
// --step-on-receive adds the service with service.step_on_receive (a reading is stepped on the
// receive thread when the worker is idle: no hand-off): inline_ratio_* against the relay,
// inline_vs_service_* against the service without it.
// Ends with `RESULT {json}`: p50/p90/p99/max of each target and the ratios service/relay.
// Exit codes: 0 measured, 1 a target failed (no match, no pose, bad exit), 2 bad arguments.
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "imupos/cli/command_line.hpp"
#include "imupos/cli/parse.hpp"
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

// Records the arrival time of each pose by its source_seq; wakes a closed-loop writer.
class PoseArrivals : public fdds::DataReaderListener {
 public:
  explicit PoseArrivals(std::size_t n) : arrival_ns_(n) {
    for (auto& a : arrival_ns_) a.store(0);
  }
  void on_data_available(fdds::DataReader* reader) override {
    std::lock_guard<std::mutex> take_lock(take_mutex_);
    while (reader->take_next_sample(&pose_, &info_) == ReturnCode_t::RETCODE_OK) {
      if (!info_.valid_data) continue;
      const std::int64_t now = ib::SteadyNowNs();
      const std::uint64_t seq = pose_.source_seq();
      if (seq < arrival_ns_.size() && arrival_ns_[seq].load() == 0) {
        arrival_ns_[seq].store(now);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = seq;
          have_latest_ = true;
        }
        arrived_.notify_one();
      }
    }
  }
  std::int64_t arrival_ns(std::size_t seq) const { return arrival_ns_[seq].load(); }
  // Closed loop: waits until the pose of seq arrived or timeout; false on timeout.
  bool WaitFor(std::uint64_t seq, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return arrived_.wait_for(lock, timeout, [&] {
      return arrival_ns_[seq].load() != 0 || (have_latest_ && latest_ > seq);
    });
  }

 private:
  std::vector<std::atomic<std::int64_t>> arrival_ns_;
  std::mutex take_mutex_;
  msg::Pose pose_;
  fdds::SampleInfo info_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::uint64_t latest_ = 0;
  bool have_latest_ = false;
};

struct ProbeResult {
  bool ok = false;
  std::string error;
  std::vector<double> latency_us;
  std::size_t missing = 0;
  double achieved_rate_hz = 0.0;
};

// One round against whatever serves the domain. rate_hz 0: closed loop.
ProbeResult RunProbe(int domain, const std::string& dds_profile,
                     const idds::SecurityFiles& security, double rate_hz, std::size_t count,
                     std::size_t skip, const std::vector<imupos::core::ImuSample>& rec) {
  ProbeResult out;
  std::vector<std::int64_t> written_ns(count, 0);
  PoseArrivals arrivals(count);
  const std::int64_t period_ns = rec.back().t_ns - rec.front().t_ns + (rec[1].t_ns - rec[0].t_ns);
  double elapsed_s = 0.0;
  {
    idds::Participant participant(domain, dds_profile, "imupos-bench-latency-probe", security);
    fdds::DataWriter* writer = participant.MakeWriter(
        participant.MakeTopic(idds::kImuTopic, new msg::ImuPubSubType()), idds::kProfileImuWriter);
    fdds::DataReader* reader = participant.MakeReader(
        participant.MakeTopic(idds::kPoseTopic, new msg::PosePubSubType()),
        idds::kProfilePoseReader, &arrivals, fdds::StatusMask::data_available());
    const bool matched = ib::WaitMatched(writer, reader, std::chrono::seconds(20));
    if (!matched) {
      out.error = "no match";
      return out;
    }
    // Both directions of discovery settle (the far side may match a little later).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    msg::Imu imu;
    imu.device_id("lat");
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < count; ++k) {
      imupos::core::ImuSample s = rec[k % rec.size()];
      s.t_ns += static_cast<std::int64_t>(k / rec.size()) * period_ns;
      idds::ToMsg(s, k, &imu.reading());
      if (rate_hz > 0.0) {
        std::this_thread::sleep_until(
            start + std::chrono::duration<double>(static_cast<double>(k) / rate_hz));
      }
      written_ns[k] = ib::SteadyNowNs();
      writer->write(&imu, fdds::HANDLE_NIL);
      if (rate_hz <= 0.0) arrivals.WaitFor(k, std::chrono::milliseconds(200));
    }
    elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ib::WaitUntil([&] { return arrivals.arrival_ns(count - 1) != 0; }, std::chrono::seconds(3));
    // The reader's listener is ours: it must not run once this scope ends.
    reader->set_listener(nullptr);
  }
  for (std::size_t k = skip; k < count; ++k) {
    const std::int64_t a = arrivals.arrival_ns(k);
    if (a == 0) {
      ++out.missing;
      continue;
    }
    out.latency_us.push_back(static_cast<double>(a - written_ns[k]) * 1e-3);
  }
  out.achieved_rate_hz = elapsed_s > 0.0 ? static_cast<double>(count) / elapsed_s : 0.0;
  out.ok = !out.latency_us.empty();
  if (!out.ok) out.error = "no pose received";
  return out;
}

struct Target {
  std::string name;
  std::vector<std::string> argv_prefix;  // the command line without --domain D
  bool service = false;
  bool secured = false;  // DDS Security on the target and the probe (--security-dir)
  std::vector<double> latency_us;
  std::size_t missing = 0;
  double rate_sum = 0.0;
  int rounds = 0;
};

ib::Json Stats(const Target& t, const std::string& prefix, ib::Json* json,
               std::map<std::string, double>* numbers) {
  std::vector<double> v = t.latency_us;
  std::sort(v.begin(), v.end());
  const double p50 = ib::Quantile(v, 0.50), p90 = ib::Quantile(v, 0.90),
               p99 = ib::Quantile(v, 0.99), mx = v.empty() ? 0.0 : v.back();
  json->Add(prefix + "p50_us", p50)
      .Add(prefix + "p90_us", p90)
      .Add(prefix + "p99_us", p99)
      .Add(prefix + "max_us", mx)
      .Add(prefix + "n", static_cast<std::uint64_t>(v.size()))
      .Add(prefix + "missing", static_cast<std::uint64_t>(t.missing))
      .Add(prefix + "rate_achieved_hz", t.rounds > 0 ? t.rate_sum / t.rounds : 0.0);
  (*numbers)[prefix + "p50"] = p50;
  (*numbers)[prefix + "p99"] = p99;
  (*numbers)[prefix + "p90"] = p90;
  (*numbers)[prefix + "max"] = mx;
  return *json;
}

constexpr const char* kUsage =
    "usage: imupos-bench-latency --transport shm|udp --rate HZ|max [--count N] [--skip N]\n"
    "                            [--rounds R] [--smoke] [--work DIR] [--security-dir DIR]\n"
    "                            [--spin-us US] [--step-on-receive]\n"
    "\n"
    "Sample-to-pose latency of imupos-service against a bare Fast DDS relay and the relay\n"
    "with the service's thread hand-off, measured in alternation in the same run\n"
    "(docs/performance.md). Ends with one RESULT {json} line.\n";

const imupos::cli::Program kProgram{"imupos-bench-latency", kUsage};

struct Args {
  std::string transport = "shm";
  std::string rate_text = "1000";
  bool smoke = false;
  long count = -1, skip = -1, rounds = -1;  // -1: the mode's default
  std::string work = "/tmp/imupos-bench-latency";
  std::string security_dir;      // empty: no secured target
  long spin_us = 0;              // > 0: a target with service.worker_spin_us this long
  bool step_on_receive = false;  // a target with service.step_on_receive
};

void DefineOptions(CLI::App& app, Args* a) {
  namespace cli = imupos::cli;
  cli::AddChoice(app, "--transport", &a->transport, {"shm", "udp"},
                 "shm: the tests' DDS profile (loopback, shared memory); udp: its UDP-only twin");
  app.add_option("--rate", a->rate_text,
                 "HZ: open loop at HZ readings per second; max: closed loop, reading k + 1 "
                 "written when the pose of k arrived")
      ->type_name("HZ|max")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            double hz = 0.0;
            return v == "max" || (cli::ParseDouble(v, &hz) && hz > 0.0)
                       ? std::string()
                       : "'" + v + "' is not a positive number or max";
          },
          ""));
  cli::AddInt(app, "--count", &a->count, 1, 100'000'000,
              "readings per round and target (default: 1500 with --smoke, else 20000 at max, "
              "6000 otherwise)")
      ->default_str("");
  cli::AddInt(app, "--skip", &a->skip, 0, 100'000'000,
              "warm-up readings of each round, not counted (default: 300 with --smoke, else 500)")
      ->default_str("");
  cli::AddInt(app, "--rounds", &a->rounds, 1, 1000,
              "rounds of the three targets (default: 1 with --smoke, else 3)")
      ->type_name("R")
      ->default_str("");
  app.add_flag("--smoke", a->smoke, "a short run for CTest: fewer readings, one round");
  app.add_option("--work", a->work, "where the configurations and the children's logs go")
      ->type_name("DIR")
      ->capture_default_str();
  app.add_option("--security-dir", a->security_dir,
                 "also measure the service secured (docs/security.md): DIR made by "
                 "scripts/security.sh, the service's identity service and the probe's probe")
      ->type_name("DIR");
  cli::AddInt(app, "--spin-us", &a->spin_us, 0, 10000,
              "also measure the service with service.worker_spin_us = US (the worker polls the "
              "empty queue this long before it sleeps): ratios spin_* against the relay and the "
              "service without spin, same run")
      ->type_name("US");
  app.add_flag("--step-on-receive", a->step_on_receive,
               "also measure the service with service.step_on_receive (readings stepped on the "
               "receive thread while the worker is idle): ratios inline_* against the relay and "
               "the service without it, same run");
  app.footer(
      "Exit codes: 0 measured, 1 a target failed (no match, no pose, bad exit), 2 bad "
      "arguments.");
}

int Run(const Args& args) {
  const std::string& transport = args.transport;
  const std::string& rate_text = args.rate_text;
  const bool smoke = args.smoke;
  long count = args.count, skip = args.skip, rounds = args.rounds;
  const std::string& work = args.work;
  const bool closed_loop = rate_text == "max";
  double rate_hz = 0.0;  // the option's check made sure it parses
  if (!closed_loop) imupos::cli::ParseDouble(rate_text, &rate_hz);
  if (count < 0) count = smoke ? 1500 : (closed_loop ? 20000 : 6000);
  if (skip < 0) skip = smoke ? 300 : 500;
  if (rounds < 0) rounds = smoke ? 1 : 3;
  if (count <= skip) throw imupos::cli::UsageError("--count must exceed --skip");
  // The benchmark's DDS profile: the tests' own (loopback), or its UDP-only twin.
  const std::string dds_profile = ib::TestDdsProfile() + (transport == "shm" ? "" : "_udp");
  std::filesystem::create_directories(work);
  const std::string config_path = work + "/service_" + transport + ".yaml";
  {
    std::ofstream cfg(config_path);
    cfg << "service:\n  dds_profile: " << dds_profile << "\n  log_level: warn\n";
  }
  const bool secure = !args.security_dir.empty();
  const std::string secured_config_path = work + "/service_secured_" + transport + ".yaml";
  if (secure) {
    std::ofstream cfg(secured_config_path);
    cfg << "service:\n  dds_profile: " << dds_profile << "\n  log_level: warn\n"
        << ib::SecuritySection(args.security_dir);
  }
  const bool spin = args.spin_us > 0;
  const std::string spin_config_path = work + "/service_spin_" + transport + ".yaml";
  if (spin) {
    std::ofstream cfg(spin_config_path);
    cfg << "service:\n  dds_profile: " << dds_profile << "\n  log_level: warn\n"
        << "  worker_spin_us: " << args.spin_us << "\n";
  }
  const bool inline_step = args.step_on_receive;
  const std::string inline_config_path = work + "/service_inline_" + transport + ".yaml";
  if (inline_step) {
    std::ofstream cfg(inline_config_path);
    cfg << "service:\n  dds_profile: " << dds_profile << "\n  log_level: warn\n"
        << "  step_on_receive: true\n";
  }
  const idds::SecurityFiles probe_security =
      secure ? idds::SecurityFilesInDir(args.security_dir, "probe") : idds::SecurityFiles{};
  idds::LoadQosProfiles(idds::DefaultQosFile());
  const auto rec = ib::RealisticRecording(1000.0);

  std::vector<Target> targets(3 + (secure ? 1 : 0) + (spin ? 1 : 0) + (inline_step ? 1 : 0));
  targets[0].name = "service";
  targets[0].service = true;
  targets[0].argv_prefix = {IMUPOS_BENCH_SERVICE_EXE, "--config", config_path};
  targets[1].name = "relay";
  targets[1].argv_prefix = {IMUPOS_BENCH_RELAY_EXE, "--dds-profile", dds_profile};
  targets[2].name = "relay_handoff";
  targets[2].argv_prefix = {IMUPOS_BENCH_RELAY_EXE, "--dds-profile", dds_profile, "--handoff"};
  if (secure) {
    targets[3].name = "service_secured";
    targets[3].service = true;
    targets[3].secured = true;
    targets[3].argv_prefix = {IMUPOS_BENCH_SERVICE_EXE, "--config", secured_config_path};
  }
  const std::size_t spin_index = 3 + (secure ? 1 : 0);
  if (spin) {
    targets[spin_index].name = "service_spin";
    targets[spin_index].service = true;
    targets[spin_index].argv_prefix = {IMUPOS_BENCH_SERVICE_EXE, "--config", spin_config_path};
  }
  const std::size_t inline_index = spin_index + (spin ? 1 : 0);
  if (inline_step) {
    targets[inline_index].name = "service_inline";
    targets[inline_index].service = true;
    targets[inline_index].argv_prefix = {IMUPOS_BENCH_SERVICE_EXE, "--config", inline_config_path};
  }

  int failures = 0;
  std::size_t shm_left = 0;
  const double load_before = ib::LoadAverage1();
  const auto unmapped_before = ib::UnmappedFastDdsShmFiles();
  for (long r = 0; r < rounds; ++r) {
    for (std::size_t j = 0; j < targets.size(); ++j) {
      Target& t = targets[(j + static_cast<std::size_t>(r)) % targets.size()];
      const int domain = ib::PickFreeDomain();
      std::vector<std::string> command = t.argv_prefix;
      command.push_back("--domain");
      command.push_back(std::to_string(domain));
      const std::string log = work + "/" + t.name + "_" + transport + "_" + rate_text + "_" +
                              std::to_string(r) + ".log";
      ProbeResult res;
      int code = 0;
      {
        ib::Child child(command, log);
        res =
            RunProbe(domain, dds_profile, t.secured ? probe_security : idds::SecurityFiles{},
                     rate_hz, static_cast<std::size_t>(count), static_cast<std::size_t>(skip), rec);
        code = child.Stop();
      }
      // Every participant of the domain is gone: its shared-memory files must be too.
      ib::WaitUntil([&] { return ib::ShmFilesOfDomain(domain).empty(); }, std::chrono::seconds(2));
      const auto left = ib::ShmFilesOfDomain(domain);
      shm_left += left.size();
      std::vector<double> sorted = res.latency_us;
      std::sort(sorted.begin(), sorted.end());
      std::printf(
          "round %ld %-13s domain %3d: n=%zu p50=%.1f p99=%.1f max=%.1f us missing=%zu "
          "rate=%.0f Hz exit=%d%s%s\n",
          r, t.name.c_str(), domain, sorted.size(), ib::Quantile(sorted, 0.5),
          ib::Quantile(sorted, 0.99), sorted.empty() ? 0.0 : sorted.back(), res.missing,
          res.achieved_rate_hz, code, res.ok ? "" : " FAILED: ", res.error.c_str());
      std::fflush(stdout);
      if (!res.ok || code != 0) ++failures;
      t.latency_us.insert(t.latency_us.end(), res.latency_us.begin(), res.latency_us.end());
      t.missing += res.missing;
      t.rate_sum += res.achieved_rate_hz;
      ++t.rounds;
    }
  }

  ib::Json json;
  json.Add("bench", "latency")
      .Add("transport", transport)
      .Add("dds_profile", dds_profile)
      .Add("rate", closed_loop ? std::string("max") : rate_text);
  if (!closed_loop) json.Add("rate_hz", rate_hz);
  json.Add("closed_loop", closed_loop)
      .Add("rounds", static_cast<std::int64_t>(rounds))
      .Add("smoke", smoke);
  std::map<std::string, double> x;
  Stats(targets[0], "", &json, &x);
  Stats(targets[1], "relay_", &json, &x);
  Stats(targets[2], "handoff_", &json, &x);
  if (secure) Stats(targets[3], "secured_", &json, &x);
  if (spin) Stats(targets[spin_index], "spin_", &json, &x);
  if (inline_step) Stats(targets[inline_index], "inline_", &json, &x);
  auto ratio = [&](const std::string& a, const std::string& b) {
    return x[b] > 0.0 ? x[a] / x[b] : 0.0;
  };
  json.Add("ratio_p50", ratio("p50", "relay_p50"))
      .Add("ratio_p90", ratio("p90", "relay_p90"))
      .Add("ratio_p99", ratio("p99", "relay_p99"))
      .Add("ratio_max", ratio("max", "relay_max"))
      .Add("handoff_ratio_p50", ratio("handoff_p50", "relay_p50"))
      .Add("handoff_ratio_p99", ratio("handoff_p99", "relay_p99"));
  if (secure) {
    // The cost of DDS Security: the secured service against the open one, same run.
    json.Add("secured_ratio_p50", ratio("secured_p50", "p50"))
        .Add("secured_ratio_p90", ratio("secured_p90", "p90"))
        .Add("secured_ratio_p99", ratio("secured_p99", "p99"));
  }
  if (spin) {
    // The worker's bounded spin against the relay, and against the service without it.
    json.Add("spin_us", static_cast<std::int64_t>(args.spin_us))
        .Add("spin_ratio_p50", ratio("spin_p50", "relay_p50"))
        .Add("spin_ratio_p99", ratio("spin_p99", "relay_p99"))
        .Add("spin_vs_service_p50", ratio("spin_p50", "p50"))
        .Add("spin_vs_service_p99", ratio("spin_p99", "p99"));
  }
  if (inline_step) {
    // Stepping on the receive thread against the relay, and against the service without it.
    json.Add("inline_ratio_p50", ratio("inline_p50", "relay_p50"))
        .Add("inline_ratio_p99", ratio("inline_p99", "relay_p99"))
        .Add("inline_vs_service_p50", ratio("inline_p50", "p50"))
        .Add("inline_vs_service_p99", ratio("inline_p99", "p99"));
  }
  json.Add("target_p50", 1.10)
      .Add("target_p99", 1.25)
      .Add("meets_p50", ratio("p50", "relay_p50") <= 1.10)
      .Add("meets_p99", ratio("p99", "relay_p99") <= 1.25)
      .Add("failures", failures)
      .Add("shm_files_left", static_cast<std::uint64_t>(shm_left))
      .Add("shm_unmapped_new", static_cast<std::uint64_t>(ib::NewUnmappedShmFiles(unmapped_before)))
      .Add("load1_before", load_before)
      .Add("load1_after", ib::LoadAverage1());
  ib::PrintResult(json);
  return failures == 0 ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv) {
  return imupos::cli::RunProgram(kProgram, argc, argv, DefineOptions, Run);
}
