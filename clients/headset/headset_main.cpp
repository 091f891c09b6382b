// imupos-headset: publishes IMU readings for one or many devices on imupos/imu (or, batched, on
// imupos/imu_batch), from the simulator or from a recorded IMU.csv, paced against the samples'
// own time stamps. It plays the part of a headset (or any IMU) talking to imupos-service.
//
// Exit codes: 0 everything sent and acknowledged; 1 no reader matched in time, a write failed,
// the readers did not acknowledge, or a file could not be read or written; 2 usage error;
// 3 DDS set-up failed; 4 stopped by SIGINT/SIGTERM before the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "imupos/cli/parse.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/cli/terminal.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/sim/sim.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace idds = imupos::dds;
namespace msg = imupos::msg;
namespace sim = imupos::sim;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitDds = 3;
constexpr int kExitStopped = 4;

// The IDL bound of ImuBatch::readings.
constexpr long kMaxBatch = 64;
// How often the progress bar is redrawn on a terminal, and a plain line printed otherwise.
constexpr double kBarPeriod_s = 0.1;
constexpr double kLinePeriod_s = 2.0;

constexpr const char* kUsage =
    "usage: imupos-headset [--scenario NAME --sensor bmi|stim300|ideal --seed N [--rate HZ]\n"
    "                       [--truth OUT.csv] | --csv IMU.csv]\n"
    "                      [--devices N | --device-id ID] [--speed X] [--batch K]\n"
    "                      [--domain ID] [--qos FILE] [--dds-profile NAME] [--wait S]\n"
    "\n"
    "Publishes IMU readings to imupos-service, as a headset would.\n"
    "Source (default: the simulator, forward_back_1m with bmi, seed 1):\n"
    "  --scenario NAME  a simulator scenario (imupos-sim --list); device i uses seed N + i\n"
    "  --sensor NAME    bmi (phone-grade MEMS), stim300 (tactical), ideal (no errors)\n"
    "  --seed N         the simulator seed (default 1): the same as imupos-sim --seed N\n"
    "  --rate HZ        sample rate (default: the sensor's, 1000 Hz)\n"
    "  --truth FILE     write the simulator truth (TRAJ.csv layout, the same for every device)\n"
    "  --csv FILE       replay a recording instead (t_s,ax,ay,az,gx,gy,gz); every device sends it\n"
    "Devices:\n"
    "  --devices N      N devices headset-0 .. headset-(N-1) (default 1)\n"
    "  --device-id ID   one device with this id (at most 15 characters)\n"
    "Sending:\n"
    "  --speed X        X times real time (default 1); 0 as fast as possible\n"
    "  --batch K        K readings per message on imupos/imu_batch (1..64; default: single\n"
    "                   readings on imupos/imu)\n"
    "  --domain ID      DDS domain (default 0)\n"
    "  --qos FILE       QoS profile file (default: the shipped config/imupos_qos.xml)\n"
    "  --dds-profile NAME network (default) | network_udp | loopback | loopback_udp:\n"
    "                   where the DDS traffic may go (docs/topics.md)\n"
    "  --wait S         wait at most S s for imupos-service's reader (default 15)\n"
    "Progress goes to stderr (a bar on a terminal, plain lines otherwise), the summary to stdout.\n"
    "Exit codes: 0 all sent and acknowledged, 1 not matched / write failures / not\n"
    "acknowledged / file error, 2 usage error, 3 DDS set-up failed, 4 stopped by a signal.\n";

struct Args {
  std::string scenario = "forward_back_1m";
  std::string sensor = "bmi";
  std::uint64_t seed = 1;
  double rate_hz = 0.0;  // 0: the sensor's
  std::string truth;
  std::string csv;
  long devices = 1;
  std::string device_id;
  double speed = 1.0;
  long batch = 0;  // 0: single readings
  long domain = 0;
  std::string qos;
  std::string dds_profile = imupos::dds::kDdsProfileNetwork;
  double wait_s = 15.0;
};

int Usage(const std::string& message) {
  std::fprintf(stderr, "imupos-headset: %s\n(imupos-headset --help for usage)\n", message.c_str());
  return kExitUsage;
}

// Returns kExitOk, or the exit code after printing why; *help when --help was asked.
int ParseArgs(int argc, char** argv, Args* a, bool* help) {
  bool sim_given = false;
  bool devices_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      *help = true;
      return kExitOk;
    }
    if (i + 1 >= argc) return Usage(k + " needs a value (or is unknown)");
    const std::string v = argv[++i];
    if (k == "--scenario") {
      if (!sim::IsScenario(v)) {
        std::string known;
        for (const auto& n : sim::ScenarioNames()) known += (known.empty() ? "" : ", ") + n;
        return Usage("--scenario " + v + ": unknown (known: " + known + ")");
      }
      a->scenario = v;
      sim_given = true;
    } else if (k == "--sensor") {
      if (!sim::SensorByName(v)) return Usage("--sensor " + v + ": use bmi, stim300 or ideal");
      a->sensor = v;
      sim_given = true;
    } else if (k == "--seed") {
      if (!imupos::cli::ParseUint64(v, &a->seed)) {
        return Usage("--seed " + v + ": must be an unsigned 64-bit integer");
      }
      sim_given = true;
    } else if (k == "--rate") {
      if (!imupos::cli::ParseDouble(v, &a->rate_hz) || !(a->rate_hz > 0.0) || a->rate_hz > 1e5) {
        return Usage("--rate " + v + ": must be in (0, 100000] Hz");
      }
      sim_given = true;
    } else if (k == "--truth") {
      a->truth = v;
    } else if (k == "--csv") {
      a->csv = v;
    } else if (k == "--devices") {
      if (!imupos::cli::ParseInt(v, 1, 1024, &a->devices)) {
        return Usage("--devices " + v + ": must be an integer in [1, 1024]");
      }
      devices_given = true;
    } else if (k == "--device-id") {
      if (v.empty() || v.size() > idds::kMaxDeviceIdLength) {
        return Usage("--device-id " + v + ": must have 1 to 15 characters");
      }
      a->device_id = v;
    } else if (k == "--speed") {
      if (!imupos::cli::ParseDouble(v, &a->speed) || a->speed < 0.0) {
        return Usage("--speed " + v + ": must be a number >= 0 (0: as fast as possible)");
      }
    } else if (k == "--batch") {
      if (!imupos::cli::ParseInt(v, 1, kMaxBatch, &a->batch)) {
        return Usage("--batch " + v + ": must be an integer in [1, 64]");
      }
    } else if (k == "--domain") {
      if (!imupos::cli::ParseDomainId(v, &a->domain)) {
        return Usage("--domain " + v + ": must be " + imupos::cli::DomainIdRule());
      }
    } else if (k == "--qos") {
      a->qos = v;
    } else if (k == "--dds-profile") {
      a->dds_profile = v;
    } else if (k == "--wait") {
      if (!imupos::cli::ParseDouble(v, &a->wait_s) || a->wait_s < 0.0) {
        return Usage("--wait " + v + ": must be a number of seconds >= 0");
      }
    } else {
      return Usage("unknown argument '" + k + "'");
    }
  }
  if (!a->csv.empty() && (sim_given || !a->truth.empty())) {
    return Usage(
        "--csv replays a recording: --scenario, --sensor, --seed, --rate and --truth "
        "are for the simulator");
  }
  if (!a->device_id.empty() && devices_given && a->devices != 1) {
    return Usage("--device-id names one device: leave out --devices");
  }
  return kExitOk;
}

// Where the readings come from: one simulator per device (its own seed), or one recording that
// every device sends.
class Source {
 public:
  // Throws std::runtime_error (file) or std::invalid_argument (simulator options).
  Source(const Args& args, std::size_t devices) {
    if (!args.csv.empty()) {
      std::string error;
      if (!imupos::csv::ReadImuCsv(args.csv, &recording_, &error)) throw std::runtime_error(error);
      if (recording_.empty()) throw std::runtime_error(args.csv + ": no samples");
      total_per_device_ = recording_.size();
      std::int64_t first = INT64_MIN, last = INT64_MIN;
      for (const auto& r : recording_) {
        if (r.t_ns == INT64_MIN) continue;  // a time the reader could not parse
        if (first == INT64_MIN) first = r.t_ns;
        last = r.t_ns;
      }
      span_s_ = first == INT64_MIN ? 0.0 : imupos::core::NsToS(last - first);
      return;
    }
    sim::SimulatorOptions options;
    options.rate_hz = args.rate_hz;
    const sim::SensorModel model = *sim::SensorByName(args.sensor);
    for (std::size_t d = 0; d < devices; ++d) {
      simulators_.emplace_back(sim::MakeScenario(args.scenario), model, args.seed + d, options);
    }
    const sim::ImuSimulator& first = simulators_.front();
    total_per_device_ = first.sample_count();
    span_s_ =
        total_per_device_ == 0
            ? 0.0
            : imupos::core::NsToS(sim::SampleOffsetNs(first.rate_hz(), total_per_device_ - 1));
  }

  std::size_t total_per_device() const { return total_per_device_; }
  // Device time from the first to the last reading, s.
  double span_s() const { return span_s_; }
  bool simulated() const { return !simulators_.empty(); }

  // Reading k of device d, in order (k = 0, 1, ... for every d). truth: filled for device 0 of a
  // simulation when not null. False after the last reading.
  bool Next(std::size_t d, std::size_t k, imupos::core::ImuSample* sample, sim::TruthState* truth) {
    if (!simulated()) {
      if (k >= recording_.size()) return false;
      *sample = recording_[k];
      return true;
    }
    return simulators_[d].Next(sample, d == 0 ? truth : nullptr);
  }

 private:
  std::vector<imupos::core::ImuSample> recording_;
  std::vector<sim::ImuSimulator> simulators_;
  std::size_t total_per_device_ = 0;
  double span_s_ = 0.0;
};

// The progress display on stderr: a bar redrawn in place on a terminal, else a plain line now
// and then.
class Progress {
 public:
  Progress(std::size_t total, double span_s)
      : total_(total), span_s_(span_s), tty_(imupos::cli::IsTerminal(stderr)) {}

  void Update(std::size_t done, double sent_s, std::uint64_t samples, double elapsed_s,
              bool final) {
    const double period = tty_ ? kBarPeriod_s : kLinePeriod_s;
    if (!final && elapsed_s - last_s_ < period) return;
    last_s_ = elapsed_s;
    const double fraction =
        total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1;
    const double rate = elapsed_s > 0.0 ? static_cast<double>(samples) / elapsed_s : 0.0;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(std::lround(fraction * kWidth));
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '-');
      std::fprintf(stderr, "\r  [%s] %3.0f %%  %6.1f / %.1f s  %8llu samples  %7.0f /s ",
                   bar.c_str(), 100.0 * fraction, sent_s, span_s_,
                   static_cast<unsigned long long>(samples), rate);
      if (final) std::fputc('\n', stderr);
    } else {
      std::fprintf(
          stderr, "imupos-headset: %3.0f %%  %.1f / %.1f s of data, %llu samples, %.0f /s\n",
          100.0 * fraction, sent_s, span_s_, static_cast<unsigned long long>(samples), rate);
    }
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  double span_s_;
  bool tty_;
  double last_s_ = -1e9;
};

// The device ids: --device-id, or headset-0 .. headset-(N-1).
std::vector<std::string> DeviceIds(const Args& args) {
  if (!args.device_id.empty()) return {args.device_id};
  std::vector<std::string> ids;
  for (long d = 0; d < args.devices; ++d) ids.push_back("headset-" + std::to_string(d));
  return ids;
}

int Run(const Args& args) {
  const std::vector<std::string> ids = DeviceIds(args);
  std::optional<Source> source;
  try {
    source.emplace(args, ids.size());
  } catch (const std::invalid_argument& e) {
    return Usage(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imupos-headset: %s\n", e.what());
    return kExitFailed;
  }
  imupos::csv::TrajWriter truth(imupos::csv::TrajColumns::kPose);
  if (!args.truth.empty() && !truth.Open(args.truth)) {
    std::fprintf(stderr, "imupos-headset: %s: cannot open for writing\n", args.truth.c_str());
    return kExitFailed;
  }

  const std::string qos = args.qos.empty() ? idds::DefaultQosFile() : args.qos;
  idds::LoadQosProfiles(qos);
  idds::Participant participant(static_cast<int>(args.domain), args.dds_profile, "imupos-headset");
  const bool batched = args.batch > 0;
  const char* topic_name = batched ? idds::kImuBatchTopic : idds::kImuTopic;
  fdds::DataWriter* writer =
      batched
          ? participant.MakeWriter(
                participant.MakeTopic(idds::kImuBatchTopic, new msg::ImuBatchPubSubType()),
                idds::kProfileImuBatchWriter)
          : participant.MakeWriter(participant.MakeTopic(idds::kImuTopic, new msg::ImuPubSubType()),
                                   idds::kProfileImuWriter);

  // The service's reader first: readings written before it matched would go nowhere.
  std::fprintf(stderr, "imupos-headset: waiting up to %.0f s for a reader of %s on domain %ld\n",
               args.wait_s, topic_name, args.domain);
  const auto wait_end = Clock::now() + std::chrono::duration<double>(args.wait_s);
  while (true) {
    fdds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count > 0) break;
    if (imupos::cli::StopRequested()) return kExitStopped;
    if (Clock::now() >= wait_end) {
      std::fprintf(stderr,
                   "imupos-headset: no reader of %s matched within %.0f s (is imupos-service "
                   "running on domain %ld with the same QoS file?)\n",
                   topic_name, args.wait_s, args.domain);
      return kExitFailed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  std::string names = ids.front();
  if (ids.size() > 1) names += " .. " + ids.back();
  char pace[48] = "as fast as possible";
  if (args.speed > 0.0) std::snprintf(pace, sizeof pace, "%gx real time", args.speed);
  std::fprintf(stderr,
               "imupos-headset: sending %zu readings per device for %zu device%s (%s) on %s, %s\n",
               source->total_per_device(), ids.size(), ids.size() == 1 ? "" : "s", names.c_str(),
               topic_name, pace);

  msg::Imu single;
  std::vector<msg::ImuBatch> batches(ids.size());
  for (std::size_t d = 0; d < ids.size(); ++d) {
    batches[d].device_id(ids[d]);
    batches[d].readings().reserve(static_cast<std::size_t>(args.batch));
  }
  std::uint64_t samples = 0;
  std::uint64_t messages = 0;
  std::uint64_t failures = 0;
  auto write = [&](void* data, std::size_t readings) {
    if (writer->write(data, fdds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK) {
      ++messages;
      samples += readings;
    } else {
      ++failures;
    }
  };

  const std::size_t total = source->total_per_device() * ids.size();
  std::size_t done = 0;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  bool have_t0 = false;
  std::int64_t t0_ns = 0;
  double pace_s = 0.0;  // wall time offset of the current reading, never going back
  double sent_s = 0.0;
  Progress progress(total, source->span_s());
  std::vector<imupos::core::ImuSample> step(ids.size());
  std::vector<bool> present(ids.size());
  sim::TruthState truth_state;
  bool stopped = false;
  for (std::size_t k = 0;; ++k) {
    if (imupos::cli::StopRequested()) {
      stopped = true;
      break;
    }
    bool any = false;
    for (std::size_t d = 0; d < ids.size(); ++d) {
      present[d] = source->Next(d, k, &step[d], &truth_state);
      any = any || present[d];
    }
    if (!any) break;
    if (truth.is_open() && present[0]) truth.Write(sim::TruthRow(step[0].t_ns, truth_state));
    // Paced on the device clock of the first device (a recording's bad time stamps are sent as
    // they are but do not move the pace).
    const std::int64_t t_ns = step[0].t_ns;
    if (t_ns != INT64_MIN) {
      if (!have_t0) {
        have_t0 = true;
        t0_ns = t_ns;
      }
      sent_s = std::max(sent_s, imupos::core::NsToS(t_ns - t0_ns));
      if (args.speed > 0.0) {
        pace_s = std::max(pace_s, sent_s / args.speed);
        std::this_thread::sleep_until(start + std::chrono::duration<double>(pace_s));
      }
    }
    for (std::size_t d = 0; d < ids.size(); ++d) {
      if (!present[d]) continue;
      ++done;
      if (!batched) {
        single.device_id(ids[d]);
        idds::ToMsg(step[d], k, &single.reading());
        write(&single, 1);
        continue;
      }
      auto& readings = batches[d].readings();
      readings.emplace_back();
      idds::ToMsg(step[d], k, &readings.back());
      if (readings.size() == static_cast<std::size_t>(args.batch)) {
        write(&batches[d], readings.size());
        readings.clear();
      }
    }
    progress.Update(done, sent_s, samples, elapsed(), false);
  }
  for (auto& b : batches) {
    if (!b.readings().empty()) write(&b, b.readings().size());
  }
  const double elapsed_s = elapsed();
  progress.Update(done, sent_s, samples, elapsed_s, true);
  if (!truth.Close()) {
    std::fprintf(stderr, "imupos-headset: %s: write failed\n", args.truth.c_str());
    return kExitFailed;
  }
  const bool acked = writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) ==
                     ReturnCode_t::RETCODE_OK;
  const double rate = elapsed_s > 0.0 ? static_cast<double>(samples) / elapsed_s : 0.0;
  std::printf(
      "imupos-headset: sent %llu readings of %zu device%s in %llu messages on %s in %.2f s "
      "(%.0f readings/s, %.1f s of data: %.2fx real time), %llu write failure%s, %s\n",
      static_cast<unsigned long long>(samples), ids.size(), ids.size() == 1 ? "" : "s",
      static_cast<unsigned long long>(messages), topic_name, elapsed_s, rate, sent_s,
      elapsed_s > 0.0 ? sent_s / elapsed_s : 0.0, static_cast<unsigned long long>(failures),
      failures == 1 ? "" : "s", acked ? "acknowledged" : "NOT acknowledged");
  if (!args.truth.empty()) std::printf("imupos-headset: truth written to %s\n", args.truth.c_str());
  std::fflush(stdout);
  if (stopped) return kExitStopped;
  return failures == 0 && acked ? kExitOk : kExitFailed;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  bool help = false;
  if (const int code = ParseArgs(argc, argv, &args, &help); code != kExitOk) return code;
  if (help) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  imupos::cli::InstallStopHandlers();
  try {
    return Run(args);
  } catch (const idds::DdsError& e) {
    std::fprintf(stderr, "imupos-headset: DDS set-up failed: %s\n", e.what());
    return kExitDds;
  }
}
