// imupos-headset's run: the readings of every device from the source, paced, written, then the
// summary.
#include <chrono>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/imu_sender.hpp"
#include "headset/options.hpp"
#include "headset/pacer.hpp"
#include "headset/progress.hpp"
#include "headset/source.hpp"
#include "imupos/cli/program.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/csv/csv.hpp"

namespace imupos::headset {
namespace {

using clients::ImuSender;

// What the sending did.
struct Sent {
  bool stopped = false;  // by a signal before the end
  double sent_s = 0.0;   // device time sent
  double elapsed_s = 0.0;
};

// Sends reading k of every device for k = 0, 1, ... until the source is done or a stop is
// requested, paced on the device clock of the first device; the truth of device 0 goes to truth.
Sent SendAll(const Options& options, const std::vector<std::string>& ids, Source* source,
             ImuSender* sender, csv::TrajWriter* truth) {
  Sent sent;
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  Pacer pacer(options.speed, start);
  Progress progress(source->total_per_device() * ids.size(), source->span_s());
  std::vector<core::ImuSample> step(ids.size());
  std::vector<bool> present(ids.size());
  sim::TruthState truth_state;
  std::size_t done = 0;
  for (std::size_t k = 0;; ++k) {
    if (cli::StopRequested()) {
      sent.stopped = true;
      break;
    }
    bool any = false;
    for (std::size_t d = 0; d < ids.size(); ++d) {
      present[d] = source->Next(d, k, &step[d], &truth_state);
      any = any || present[d];
    }
    if (!any) break;
    if (truth->is_open() && present[0]) truth->Write(sim::TruthRow(step[0].t_ns, truth_state));
    pacer.WaitFor(step[0].t_ns);
    for (std::size_t d = 0; d < ids.size(); ++d) {
      if (!present[d]) continue;
      ++done;
      sender->Send(d, step[d], k);
    }
    progress.Update(done, pacer.sent_s(), sender->samples(), elapsed(), false);
  }
  sender->Flush();
  sent.sent_s = pacer.sent_s();
  sent.elapsed_s = elapsed();
  progress.Update(done, sent.sent_s, sender->samples(), sent.elapsed_s, true);
  return sent;
}

void PrintSummary(const Options& options, const std::vector<std::string>& ids,
                  const ImuSender& sender, const Sent& sent, bool acked) {
  const double elapsed_s = sent.elapsed_s;
  const double rate = elapsed_s > 0.0 ? static_cast<double>(sender.samples()) / elapsed_s : 0.0;
  std::printf(
      "imupos-headset: sent %llu readings of %zu device%s in %llu messages on %s in %.2f s "
      "(%.0f readings/s, %.1f s of data: %.2fx real time), %llu write failure%s, %s\n",
      static_cast<unsigned long long>(sender.samples()), ids.size(), ids.size() == 1 ? "" : "s",
      static_cast<unsigned long long>(sender.messages()), sender.topic(), elapsed_s, rate,
      sent.sent_s, elapsed_s > 0.0 ? sent.sent_s / elapsed_s : 0.0,
      static_cast<unsigned long long>(sender.failures()), sender.failures() == 1 ? "" : "s",
      acked ? "acknowledged" : "NOT acknowledged");
  if (options.wait_when_full) {
    std::printf("imupos-headset: %llu write%s waited for the readers (%.2f s)\n",
                static_cast<unsigned long long>(sender.waits()), sender.waits() == 1 ? "" : "s",
                sender.wait_s());
  }
  if (!options.truth.empty()) {
    std::printf("imupos-headset: truth written to %s\n", options.truth.c_str());
  }
  std::fflush(stdout);
}

// Says what will be sent, on stderr.
void Announce(const Options& options, const std::vector<std::string>& ids, const Source& source,
              const ImuSender& sender) {
  std::string names = ids.front();
  if (ids.size() > 1) names += " .. " + ids.back();
  char pace[48] = "as fast as possible";
  if (options.speed > 0.0) std::snprintf(pace, sizeof pace, "%gx real time", options.speed);
  std::fprintf(stderr,
               "imupos-headset: sending %zu readings per device for %zu device%s (%s) on %s, %s\n",
               source.total_per_device(), ids.size(), ids.size() == 1 ? "" : "s", names.c_str(),
               sender.topic(), pace);
}

}  // namespace

std::vector<std::string> DeviceIds(const Options& options) {
  if (!options.device_id.empty()) return {options.device_id};
  std::vector<std::string> ids;
  for (long d = 0; d < options.devices; ++d) ids.push_back(options.id_prefix + std::to_string(d));
  return ids;
}

int Run(const Options& options) {
  const std::vector<std::string> ids = DeviceIds(options);
  std::optional<Source> source;
  try {
    source.emplace(options, ids.size());
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  csv::TrajWriter truth(csv::TrajColumns::kPose);
  if (!options.truth.empty() && !truth.Open(options.truth)) {
    std::fprintf(stderr, "imupos-headset: %s: cannot open for writing\n", options.truth.c_str());
    return kExitFailed;
  }
  // Each device in its own partition (or all in --partition's).
  clients::ImuSenderOptions sending{options.dds,
                                    static_cast<std::size_t>(options.batch),
                                    "imupos-headset",
                                    options.wait_when_full,
                                    true,
                                    std::nullopt};
  if (options.partition_given) sending.partition = options.partition;
  ImuSender sender(sending, ids);
  std::fprintf(stderr, "imupos-headset: waiting up to %.0f s for a reader of %s on domain %ld\n",
               options.wait_s, sender.topic(), options.dds.domain);
  const ImuSender::Match match = sender.WaitForReader(options.wait_s);
  if (match == ImuSender::Match::kStopped) return kExitStopped;
  if (match == ImuSender::Match::kTimedOut) {
    std::fprintf(stderr,
                 "imupos-headset: no reader of %s matched within %.0f s (is imupos-service "
                 "running on domain %ld with the same QoS file?)\n",
                 sender.topic(), options.wait_s, options.dds.domain);
    return kExitFailed;
  }
  Announce(options, ids, *source, sender);
  const Sent sent = SendAll(options, ids, &*source, &sender, &truth);
  if (!truth.Close()) {
    std::fprintf(stderr, "imupos-headset: %s: write failed\n", options.truth.c_str());
    return kExitFailed;
  }
  const bool acked = sender.Acknowledged(options.ack_wait_s);
  PrintSummary(options, ids, sender, sent, acked);
  if (sent.stopped) return kExitStopped;
  return sender.failures() == 0 && acked ? cli::kExitOk : kExitFailed;
}

}  // namespace imupos::headset
