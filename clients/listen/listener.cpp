// imupos-listen's run: the subscriptions feeding the store and the CSV, the loop that shows the
// table until it is time to stop, then the files and the summary.
#include <chrono>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <functional>
#include <optional>
#include <thread>

#include "imupos/cli/program.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "listen/options.hpp"
#include "listen/plot.hpp"
#include "listen/pose_csv.hpp"
#include "listen/status_file.hpp"
#include "listen/store.hpp"
#include "listen/table.hpp"

namespace imupos::listen {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// The main loop wakes this often to check signals and timeouts.
constexpr auto kTick = std::chrono::milliseconds(50);
// A CSV row waits this long (wall clock) for the stillness message of the same reading.
constexpr double kCsvHold_s = 0.5;

// Takes every valid sample of one reader and hands it on (on Fast DDS's receive thread: the
// handler only copies under a lock).
template <class T>
class TakeAll : public fdds::DataReaderListener {
 public:
  explicit TakeAll(std::function<void(const T&)> handle) : handle_(std::move(handle)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) handle_(sample_);
    }
  }

 private:
  std::function<void(const T&)> handle_;
  T sample_;
};

// The readers of imupos/pose, imupos/bias, imupos/stillness (and imupos/status with --status) and
// their handlers, which fill the store (and the CSV, when open). No handler runs once it is
// destroyed.
class Subscriptions {
 public:
  // Throws cli::Failure (kExitDds) when the DDS set-up fails.
  Subscriptions(const Options& options, Store* store, PoseCsv* csv);
  // True once a writer of the poses' topic (imupos/pose, or with --batched imupos/pose_batch)
  // matched.
  bool PoseWriterMatched() const;
  // The pose reader's SampleLostStatus so far: poses its writers no longer had to send.
  std::uint64_t PoseSamplesLost() const;

 private:
  // Calls update(device) under the store's lock when the device is one to show; false when not.
  template <class Update>
  bool WithDevice(const std::string& id, Update update);
  void OnPose(const msg::Pose& p);
  void OnPoseBatch(const msg::PoseBatch& b);
  void OnBias(const msg::Bias& b);
  void OnStillness(const msg::Stillness& s);
  void OnStatus(const msg::ServiceStatus& s);

  const Options& options_;
  Store* store_;
  PoseCsv* csv_;
  const bool keep_track_;
  // The handlers are declared before the participant, so they outlive its readers.
  TakeAll<msg::Pose> on_pose_{[this](const msg::Pose& p) { OnPose(p); }};
  TakeAll<msg::PoseBatch> on_pose_batch_{[this](const msg::PoseBatch& b) { OnPoseBatch(b); }};
  TakeAll<msg::Bias> on_bias_{[this](const msg::Bias& b) { OnBias(b); }};
  TakeAll<msg::Stillness> on_stillness_{[this](const msg::Stillness& s) { OnStillness(s); }};
  TakeAll<msg::ServiceStatus> on_status_{[this](const msg::ServiceStatus& s) { OnStatus(s); }};
  std::optional<dds::Participant> participant_;
  fdds::DataReader* pose_reader_ = nullptr;
};

Subscriptions::Subscriptions(const Options& options, Store* store, PoseCsv* csv)
    : options_(options),
      store_(store),
      csv_(csv),
      keep_track_(!options.svg.empty() || !options.truth.empty()) {
  try {
    dds::LoadQosProfiles(options.dds.qos.empty() ? dds::DefaultQosFile() : options.dds.qos);
    participant_.emplace(static_cast<int>(options.dds.domain), options.dds.dds_profile,
                         "imupos-listen", clients::SecurityFilesOf(options.dds.security),
                         clients::InterfacesOf(options.dds));
    dds::Participant& p = *participant_;
    const auto mask = fdds::StatusMask::data_available();
    if (options.batched) {
      pose_reader_ = p.MakeReader(p.MakeTopic(dds::kPoseBatchTopic, new msg::PoseBatchPubSubType()),
                                  dds::kProfilePoseBatchReader, &on_pose_batch_, mask);
    } else {
      pose_reader_ = p.MakeReader(p.MakeTopic(dds::kPoseTopic, new msg::PosePubSubType()),
                                  dds::kProfilePoseReader, &on_pose_, mask);
    }
    p.MakeReader(p.MakeTopic(dds::kBiasTopic, new msg::BiasPubSubType()), dds::kProfileStateReader,
                 &on_bias_, mask);
    p.MakeReader(p.MakeTopic(dds::kStillnessTopic, new msg::StillnessPubSubType()),
                 dds::kProfileStateReader, &on_stillness_, mask);
    if (!options.status.empty()) {
      p.MakeReader(p.MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType()),
                   dds::kProfileStatusReader, &on_status_, mask);
    }
  } catch (const dds::DdsError& e) {
    throw cli::Failure(kExitDds, std::string("DDS set-up failed: ") + e.what());
  }
}

bool Subscriptions::PoseWriterMatched() const {
  fdds::SubscriptionMatchedStatus status;
  pose_reader_->get_subscription_matched_status(status);
  return status.current_count > 0;
}

std::uint64_t Subscriptions::PoseSamplesLost() const {
  fdds::SampleLostStatus status;
  pose_reader_->get_sample_lost_status(status);
  return static_cast<std::uint64_t>(status.total_count);
}

template <class Update>
bool Subscriptions::WithDevice(const std::string& id, Update update) {
  if (!options_.device_id.empty() && id != options_.device_id) return false;
  std::lock_guard<std::mutex> lock(store_->mutex);
  update(store_->devices[id]);
  return true;
}

void Subscriptions::OnPose(const msg::Pose& p) {
  const auto now = Clock::now();
  const bool wanted = WithDevice(p.device_id().to_string(), [&](Device& d) {
    d.have_pose = true;
    d.pose = p;
    ++d.poses;
    d.last_pose_at = now;
    store_->any_pose = true;
    store_->last_pose_at = now;
    if (keep_track_) d.track.push_back(RowOf(p, nullptr));
  });
  if (wanted && csv_->is_open()) csv_->OnPose(p, now);
}

// Each pose of the batch, oldest first, as if it had come on imupos/pose.
void Subscriptions::OnPoseBatch(const msg::PoseBatch& b) {
  for (const msg::Pose& p : b.poses()) OnPose(p);
}

void Subscriptions::OnBias(const msg::Bias& b) {
  WithDevice(b.device_id().to_string(), [&](Device& d) {
    d.have_bias = true;
    d.bias = b;
  });
}

void Subscriptions::OnStillness(const msg::Stillness& s) {
  const bool wanted = WithDevice(s.device_id().to_string(), [&](Device& d) {
    d.have_stillness = true;
    d.stillness = s;
  });
  if (wanted && csv_->is_open()) csv_->OnStillness(s);
}

void Subscriptions::OnStatus(const msg::ServiceStatus& s) {
  std::lock_guard<std::mutex> lock(store_->mutex);
  store_->status = s;
  ++store_->statuses;
}

// Shows the table and writes the CSV rows as they are due until a signal, --duration or
// --until-idle.
void ShowUntilDone(const Options& options, const Subscriptions& subscriptions, Store* store,
                   PoseCsv* csv) {
  Table table(options.period_s);
  const auto start = Clock::now();
  const auto hold =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kCsvHold_s));
  bool matched = false;
  while (!cli::StopRequested()) {
    std::this_thread::sleep_for(kTick);
    if (!matched && subscriptions.PoseWriterMatched()) {
      // Said once, on stderr: a script can start publishing when it sees this line.
      matched = true;
      std::fprintf(stderr, "imupos-listen: matched a writer of %s\n",
                   options.batched ? dds::kPoseBatchTopic : dds::kPoseTopic);
    }
    const auto now = Clock::now();
    const double elapsed_s = std::chrono::duration<double>(now - start).count();
    table.Maybe(store, elapsed_s, false);
    if (csv->is_open()) csv->Flush(now - hold);
    if (options.until_idle_s > 0.0) {
      std::lock_guard<std::mutex> lock(store->mutex);
      if (store->any_pose && std::chrono::duration<double>(now - store->last_pose_at).count() >=
                                 options.until_idle_s) {
        break;
      }
    }
    if (options.duration_s > 0.0 && elapsed_s >= options.duration_s) break;
  }
  table.Maybe(store, std::chrono::duration<double>(Clock::now() - start).count(), true);
}

bool WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.flush();
  if (!out) {
    std::fprintf(stderr, "imupos-listen: %s: cannot write\n", path.c_str());
    return false;
  }
  return true;
}

// One line per device: poses received, the last one, the final error against the truth.
void PrintDevices(const Store& store, const std::vector<csv::TrajRow>& truth) {
  for (const auto& [id, d] : store.devices) {
    std::printf("imupos-listen: %s: %llu poses", id.c_str(),
                static_cast<unsigned long long>(d.poses));
    if (d.have_pose) {
      const auto& p = d.pose.p_nav_m();
      std::printf(", last at t %.3f s: p (%+.4f, %+.4f, %+.4f) m, %s", core::NsToS(d.pose.t_ns()),
                  p.x(), p.y(), p.z(), d.pose.still() ? "still" : "moving");
    }
    if (!truth.empty() && !d.track.empty()) {
      const eval::SimMetrics m = eval::EvaluateSim(d.track, truth);
      if (m.matched_rows > 0) std::printf(", final error %.4f m", m.final_error_norm_m);
    }
    std::printf("\n");
  }
}

// After the readers are gone: the truth read, the CSV finished, the summary, the plot, the status
// file.
int Finish(const Options& options, const Store& store, PoseCsv* csv,
           std::uint64_t pose_samples_lost) {
  int code = cli::kExitOk;
  // Read at the end: the publisher of a simulation may write it while the listener runs.
  std::vector<csv::TrajRow> truth;
  if (!options.truth.empty()) {
    std::string error;
    if (!csv::ReadTrajCsv(options.truth, &truth, &error)) {
      std::fprintf(stderr, "imupos-listen: %s\n", error.c_str());
      truth.clear();
      code = kExitFile;
    }
  }
  if (csv->is_open()) {
    if (!csv->Close()) {
      std::fprintf(stderr, "imupos-listen: %s: write failed\n", options.csv.c_str());
      code = kExitFile;
    } else {
      const std::string device = csv->device();
      std::printf("imupos-listen: wrote %llu poses of %s to %s\n",
                  static_cast<unsigned long long>(csv->rows()),
                  device.empty() ? "(no device)" : device.c_str(), options.csv.c_str());
    }
  }
  PrintDevices(store, truth);
  if (!options.svg.empty()) {
    if (WriteText(options.svg, Plot(store.devices, truth))) {
      std::printf("imupos-listen: plot written to %s\n", options.svg.c_str());
    } else {
      code = kExitFile;
    }
  }
  if (!options.status.empty()) {
    if (WriteText(options.status, StatusTsv(store, pose_samples_lost))) {
      std::printf("imupos-listen: %llu statuses received, the last written to %s\n",
                  static_cast<unsigned long long>(store.statuses), options.status.c_str());
    } else {
      code = kExitFile;
    }
  }
  std::fflush(stdout);
  return code;
}

}  // namespace

int Run(const Options& options) {
  PoseCsv csv;
  if (!options.csv.empty() && !csv.Open(options.csv)) {
    std::fprintf(stderr, "imupos-listen: %s: cannot open for writing\n", options.csv.c_str());
    return kExitFile;
  }
  csv.SetDevice(options.device_id);
  Store store;
  std::uint64_t pose_samples_lost = 0;
  {
    const Subscriptions subscriptions(options, &store, &csv);
    std::fprintf(stderr, "imupos-listen: listening on domain %ld to %s%s\n", options.dds.domain,
                 options.device_id.empty() ? "every device" : "device ", options.device_id.c_str());
    ShowUntilDone(options, subscriptions, &store, &csv);
    pose_samples_lost = subscriptions.PoseSamplesLost();
  }  // readers deleted: no handler runs after this
  return Finish(options, store, &csv, pose_samples_lost);
}

}  // namespace imupos::listen
