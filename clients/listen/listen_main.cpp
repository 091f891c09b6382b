// imupos-listen: subscribes to imupos/pose, imupos/bias and imupos/stillness of one device or of
// all, and shows a live table (one line per device); optionally writes the poses of one device as
// a TRAJ.csv (the imupos-replay layout, so imupos-eval reads it) and an SVG plot at exit.
//
// Exit codes: 0 done (SIGINT/SIGTERM, --duration or --until-idle); 1 a file could not be read or
// written; 2 usage error; 3 DDS set-up failed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "imupos/cli/parse.hpp"
#include "imupos/cli/stop_signal.hpp"
#include "imupos/cli/terminal.hpp"
#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/dds/participant.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/eval/plots.hpp"
#include "imupos/eval/svg.hpp"
#include "imupos/idl/imuposPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace idds = imupos::dds;
namespace msg = imupos::msg;
namespace eval = imupos::eval;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFile = 1;
constexpr int kExitUsage = 2;
constexpr int kExitDds = 3;

// The table is redrawn this often on a terminal (a plain line per device every --period
// otherwise); the main loop wakes this often to check signals and timeouts.
constexpr double kRedraw_s = 0.2;
constexpr auto kTick = std::chrono::milliseconds(50);
// A CSV row waits this long (wall clock) for the stillness message of the same reading, which
// travels on another topic and may arrive after the pose.
constexpr double kCsvHold_s = 0.5;
constexpr std::size_t kMaxUnmatchedStillness = 1024;

constexpr const char* kUsage =
    "usage: imupos-listen [--device-id ID] [--csv FILE] [--svg FILE] [--truth TRUTH.csv]\n"
    "                     [--duration S] [--until-idle S] [--period S] [--domain ID]\n"
    "                     [--qos FILE] [--dds-profile NAME]\n"
    "\n"
    "Shows the pose, stillness and bias of every device imupos-service publishes (or of one):\n"
    "a table refreshed in place on a terminal, plain lines every --period s otherwise.\n"
    "  --device-id ID    only this device (default: all)\n"
    "  --csv FILE        write the poses of the device (--device-id, else the first one seen) in\n"
    "                    the imupos-replay TRAJ.csv layout, in sample order: t_s,px_m,...,still,\n"
    "                    valid,state,drift_age_s,still_stat,still_threshold (the last two where\n"
    "                    a stillness message of the same reading arrived, else nan)\n"
    "  --svg FILE        at exit, write an SVG plot of the trajectories (top and side view)\n"
    "  --truth FILE      a simulator truth (TRAJ.csv), read at exit: drawn in the plot, and the\n"
    "                    final position error of each device against it is printed\n"
    "  --duration S      exit after S s\n"
    "  --until-idle S    exit when no pose arrived for S s after the first one\n"
    "  --period S        plain-line period when stdout is not a terminal (default 1)\n"
    "  --domain ID       DDS domain (default 0)\n"
    "  --qos FILE        QoS profile file (default: the shipped config/imupos_qos.xml)\n"
    "  --dds-profile NAME network (default) | network_udp | loopback | loopback_udp:\n"
    "                    where the DDS traffic may go (docs/topics.md)\n"
    "SIGINT/SIGTERM end it cleanly (files written). Exit codes: 0 done, 1 file error,\n"
    "2 usage error, 3 DDS set-up failed.\n";

struct Args {
  std::string device_id;
  std::string csv;
  std::string svg;
  std::string truth;
  double duration_s = 0.0;    // 0: no limit
  double until_idle_s = 0.0;  // 0: no limit
  double period_s = 1.0;
  long domain = 0;
  std::string qos;
  std::string dds_profile = imupos::dds::kDdsProfileNetwork;
};

int Usage(const std::string& message) {
  std::fprintf(stderr, "imupos-listen: %s\n(imupos-listen --help for usage)\n", message.c_str());
  return kExitUsage;
}

int ParseArgs(int argc, char** argv, Args* a, bool* help) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      *help = true;
      return kExitOk;
    }
    if (i + 1 >= argc) return Usage(k + " needs a value (or is unknown)");
    const std::string v = argv[++i];
    auto seconds = [&](double* out) { return imupos::cli::ParseDouble(v, out) && *out >= 0.0; };
    if (k == "--device-id") {
      if (v.empty() || v.size() > idds::kMaxDeviceIdLength) {
        return Usage("--device-id " + v + ": must have 1 to 15 characters");
      }
      a->device_id = v;
    } else if (k == "--csv") {
      a->csv = v;
    } else if (k == "--svg") {
      a->svg = v;
    } else if (k == "--truth") {
      a->truth = v;
    } else if (k == "--duration") {
      if (!seconds(&a->duration_s)) return Usage("--duration " + v + ": must be seconds >= 0");
    } else if (k == "--until-idle") {
      if (!seconds(&a->until_idle_s)) return Usage("--until-idle " + v + ": must be seconds >= 0");
    } else if (k == "--period") {
      if (!seconds(&a->period_s) || a->period_s < 0.05) {
        return Usage("--period " + v + ": must be seconds >= 0.05");
      }
    } else if (k == "--domain") {
      if (!imupos::cli::ParseDomainId(v, &a->domain)) {
        return Usage("--domain " + v + ": must be " + imupos::cli::DomainIdRule());
      }
    } else if (k == "--qos") {
      a->qos = v;
    } else if (k == "--dds-profile") {
      a->dds_profile = v;
    } else {
      return Usage("unknown argument '" + k + "'");
    }
  }
  return kExitOk;
}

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

// The TRAJ.csv row of a pose. The state as imupos-replay writes it, from the pose alone: a valid
// pose is still exactly when the estimator's state is still (core estimator, Publish()). The
// detector's statistic and threshold from the stillness message of the same reading, when given.
imupos::csv::TrajRow RowOf(const msg::Pose& message, const imupos::core::StillnessInfo* detector) {
  const imupos::core::PoseEstimate pose = idds::ToCore(message);
  imupos::core::StillnessInfo stillness;
  stillness.state = !pose.valid  ? imupos::core::MotionState::kUnaligned
                    : pose.still ? imupos::core::MotionState::kStill
                                 : imupos::core::MotionState::kMoving;
  stillness.statistic = detector != nullptr ? detector->statistic : imupos::csv::kNoValue;
  stillness.threshold = detector != nullptr ? detector->threshold : imupos::csv::kNoValue;
  return imupos::csv::ToTrajRow(pose, stillness);
}

const char* StateName(msg::MotionState state) {
  switch (state) {
    case msg::MOTION_UNALIGNED:
      return "unaligned";
    case msg::MOTION_STILL:
      return "still";
    case msg::MOTION_MOVING:
      return "moving";
  }
  return "?";
}

// What is known of one device. Guarded by Store::mutex.
struct Device {
  bool have_pose = false;
  msg::Pose pose;
  std::uint64_t poses = 0;
  Clock::time_point last_pose_at{};
  bool have_bias = false;
  msg::Bias bias;
  bool have_stillness = false;
  msg::Stillness stillness;
  eval::Estimate track;  // every pose, for the plot (only with --svg)
};

// A CSV row waiting for its stillness message.
struct PendingRow {
  msg::Pose pose;
  Clock::time_point received;
};

struct Store {
  std::mutex mutex;
  std::map<std::string, Device> devices;  // sorted by id: the table's order
  bool any_pose = false;
  Clock::time_point last_pose_at{};
  // The CSV device and its rows not yet written; statistic and threshold by source_seq.
  std::string csv_device;
  std::deque<PendingRow> pending;
  std::unordered_map<std::uint64_t, imupos::core::StillnessInfo> stillness_of_seq;
};

// Writes the CSV rows, in arrival order (the sample order of one writer).
class CsvOut {
 public:
  bool Open(const std::string& path) { return out_.Open(path); }
  bool is_open() const { return out_.is_open(); }

  // Writes the rows received before `before` (all when flush_all), under the store's lock.
  void Flush(Store* store, Clock::time_point before, bool flush_all) {
    while (!store->pending.empty() && (flush_all || store->pending.front().received < before)) {
      const msg::Pose& p = store->pending.front().pose;
      const auto it = store->stillness_of_seq.find(p.source_seq());
      if (it != store->stillness_of_seq.end()) {
        out_.Write(RowOf(p, &it->second));
        store->stillness_of_seq.erase(it);
      } else {
        out_.Write(RowOf(p, nullptr));
      }
      store->pending.pop_front();
    }
    // Statistics whose pose was written already or never comes: a stillness message is sent
    // about once per second, so this bound is only reached by such leftovers.
    if (flush_all || store->stillness_of_seq.size() > kMaxUnmatchedStillness) {
      store->stillness_of_seq.clear();
    }
  }

  bool Close() { return out_.Close(); }
  std::uint64_t rows() const { return out_.rows(); }

 private:
  imupos::csv::TrajWriter out_{imupos::csv::TrajColumns::kAll};
};

// The live view on stdout: redrawn in place (ANSI) on a terminal, plain lines otherwise.
class Table {
 public:
  explicit Table(double period_s)
      : tty_(imupos::cli::IsTerminal(stdout)), period_s_(tty_ ? kRedraw_s : period_s) {}

  void Maybe(Store* store, double elapsed_s, bool final) {
    if (!final && elapsed_s - last_s_ < period_s_) return;
    const double dt = elapsed_s - last_s_;
    last_s_ = elapsed_s;
    std::vector<std::string> lines;
    {
      std::lock_guard<std::mutex> lock(store->mutex);
      if (tty_) lines.push_back(Header());
      for (auto& [id, d] : store->devices) {
        const std::uint64_t before = last_count_[id];
        last_count_[id] = d.poses;
        const double rate = dt > 0.0 ? static_cast<double>(d.poses - before) / dt : 0.0;
        lines.push_back(Line(id, d, rate));
      }
    }
    if (lines.empty() || (lines.size() == 1 && tty_)) {
      lines.assign(1, "imupos-listen: waiting for imupos-service (no device yet)");
    }
    if (tty_) {
      if (drawn_ > 0) std::printf("\x1b[%dA", drawn_);  // back to the table's first line
      for (const auto& l : lines) std::printf("\x1b[2K%s\n", l.c_str());
      drawn_ = static_cast<int>(lines.size());
    } else {
      for (const auto& l : lines) std::printf("[%7.1f s] %s\n", elapsed_s, l.c_str());
    }
    std::fflush(stdout);
  }

 private:
  static std::string Header() {
    char text[256];
    std::snprintf(text, sizeof text, "%-15s %9s %8s %8s %8s  %-9s %-5s %9s  %-14s %8s %7s",
                  "device", "t (s)", "x (m)", "y (m)", "z (m)", "state", "still", "drift age",
                  "bias", "poses", "rate/s");
    return text;
  }

  static std::string Line(const std::string& id, const Device& d, double rate) {
    char pose[128] = "    (no pose yet)";
    if (d.have_pose) {
      const auto& p = d.pose.p_nav_m();
      std::snprintf(pose, sizeof pose, "%9.3f %+8.3f %+8.3f %+8.3f",
                    imupos::core::NsToS(d.pose.t_ns()), p.x(), p.y(), p.z());
    }
    const char* state = d.have_stillness ? StateName(d.stillness.state()) : "-";
    const char* still = d.have_pose ? (d.pose.still() ? "yes" : "no") : "-";
    char drift[32] = "-";
    if (d.have_pose) std::snprintf(drift, sizeof drift, "%7.2f s", d.pose.time_since_zupt_s());
    char bias[32] = "none yet";
    if (d.have_bias && d.bias.valid()) {
      std::snprintf(bias, sizeof bias, "#%llu %s",
                    static_cast<unsigned long long>(d.bias.estimate_seq()),
                    d.bias.accepted() ? "accepted" : "rejected");
    }
    char text[320];
    std::snprintf(text, sizeof text, "%-15s %-35s  %-9s %-5s %9s  %-14s %8llu %7.0f", id.c_str(),
                  pose, state, still, drift, bias, static_cast<unsigned long long>(d.poses), rate);
    return text;
  }

  bool tty_;
  double period_s_;
  double last_s_ = -1e9;
  int drawn_ = 0;
  std::map<std::string, std::uint64_t> last_count_;
};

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

// One device: the eval library's plot (with the truth); several: one line per device.
std::string Plot(const std::map<std::string, Device>& devices,
                 const std::vector<imupos::csv::TrajRow>& truth) {
  if (devices.size() == 1) {
    return eval::TrajectoryPlot("imupos-listen: " + devices.begin()->first,
                                devices.begin()->second.track, truth);
  }
  static const char* const kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                        "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  namespace svg = eval::svg;
  svg::Figure f;
  f.title = "imupos-listen: " + std::to_string(devices.size()) + " devices";
  f.columns = 2;
  f.panel_width = 520;
  f.panel_height = 400;
  const char* names[2] = {"top view (x forward, y left)", "side view (x forward, z up)"};
  for (int v = 0; v < 2; ++v) {
    const int b = v == 0 ? 1 : 2;
    svg::Panel p;
    p.title = names[v];
    p.x_label = "x (m)";
    p.y_label = v == 0 ? "y (m)" : "z (m)";
    p.equal_aspect = true;
    if (!truth.empty()) {
      svg::Series s;
      s.label = "truth";
      s.color = "#222222";
      s.dashed = true;
      for (const auto& r : truth) {
        s.x.push_back(r.p_nav_m[0]);
        s.y.push_back(r.p_nav_m[b]);
      }
      p.series.push_back(s);
    }
    std::size_t i = 0;
    for (const auto& [id, d] : devices) {
      svg::Series s;
      // A legend for the first few only: with many devices it would cover the plot.
      s.label = i < 8 ? id : "";
      s.color = kColors[i++ % 8];
      for (const auto& r : d.track) {
        s.x.push_back(r.valid ? r.p_nav_m[0] : eval::kNaN);
        s.y.push_back(r.valid ? r.p_nav_m[b] : eval::kNaN);
      }
      p.series.push_back(s);
    }
    f.panels.push_back(p);
  }
  return svg::Render(f);
}

int Run(const Args& args) {
  CsvOut csv;
  if (!args.csv.empty() && !csv.Open(args.csv)) {
    std::fprintf(stderr, "imupos-listen: %s: cannot open for writing\n", args.csv.c_str());
    return kExitFile;
  }
  const bool keep_track = !args.svg.empty() || !args.truth.empty();

  Store store;
  store.csv_device = args.device_id;
  auto wanted = [&](const std::string& id) {
    return args.device_id.empty() || id == args.device_id;
  };
  // The handlers (declared before the participant, so they outlive its readers).
  TakeAll<msg::Pose> on_pose([&](const msg::Pose& p) {
    const std::string id = p.device_id().to_string();
    if (!wanted(id)) return;
    const auto now = Clock::now();
    std::lock_guard<std::mutex> lock(store.mutex);
    Device& d = store.devices[id];
    d.have_pose = true;
    d.pose = p;
    ++d.poses;
    d.last_pose_at = now;
    store.any_pose = true;
    store.last_pose_at = now;
    if (keep_track) d.track.push_back(RowOf(p, nullptr));
    if (csv.is_open()) {
      if (store.csv_device.empty()) store.csv_device = id;
      if (id == store.csv_device) store.pending.push_back({p, now});
    }
  });
  TakeAll<msg::Bias> on_bias([&](const msg::Bias& b) {
    const std::string id = b.device_id().to_string();
    if (!wanted(id)) return;
    std::lock_guard<std::mutex> lock(store.mutex);
    Device& d = store.devices[id];
    d.have_bias = true;
    d.bias = b;
  });
  TakeAll<msg::Stillness> on_stillness([&](const msg::Stillness& s) {
    const std::string id = s.device_id().to_string();
    if (!wanted(id)) return;
    std::lock_guard<std::mutex> lock(store.mutex);
    Device& d = store.devices[id];
    d.have_stillness = true;
    d.stillness = s;
    if (csv.is_open() && id == store.csv_device) {
      store.stillness_of_seq[s.source_seq()] = idds::ToCore(s);
    }
  });

  const std::string qos = args.qos.empty() ? idds::DefaultQosFile() : args.qos;
  idds::LoadQosProfiles(qos);
  {
    idds::Participant participant(static_cast<int>(args.domain), args.dds_profile, "imupos-listen");
    const auto mask = fdds::StatusMask::data_available();
    fdds::DataReader* pose_reader =
        participant.MakeReader(participant.MakeTopic(idds::kPoseTopic, new msg::PosePubSubType()),
                               idds::kProfilePoseReader, &on_pose, mask);
    participant.MakeReader(participant.MakeTopic(idds::kBiasTopic, new msg::BiasPubSubType()),
                           idds::kProfileStateReader, &on_bias, mask);
    participant.MakeReader(
        participant.MakeTopic(idds::kStillnessTopic, new msg::StillnessPubSubType()),
        idds::kProfileStateReader, &on_stillness, mask);
    std::fprintf(stderr, "imupos-listen: listening on domain %ld to %s%s\n", args.domain,
                 args.device_id.empty() ? "every device" : "device ",
                 args.device_id.empty() ? "" : args.device_id.c_str());

    Table table(args.period_s);
    const auto start = Clock::now();
    bool matched = false;
    while (!imupos::cli::StopRequested()) {
      std::this_thread::sleep_for(kTick);
      if (!matched) {
        // Said once, on stderr: a script can start publishing when it sees this line.
        fdds::SubscriptionMatchedStatus status;
        pose_reader->get_subscription_matched_status(status);
        if (status.current_count > 0) {
          matched = true;
          std::fprintf(stderr, "imupos-listen: matched a writer of %s\n", idds::kPoseTopic);
        }
      }
      const auto now = Clock::now();
      const double elapsed_s = std::chrono::duration<double>(now - start).count();
      table.Maybe(&store, elapsed_s, false);
      {
        std::lock_guard<std::mutex> lock(store.mutex);
        if (csv.is_open()) {
          csv.Flush(&store,
                    now - std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(kCsvHold_s)),
                    false);
        }
        if (args.until_idle_s > 0.0 && store.any_pose &&
            std::chrono::duration<double>(now - store.last_pose_at).count() >= args.until_idle_s) {
          break;
        }
      }
      if (args.duration_s > 0.0 && elapsed_s >= args.duration_s) break;
    }
    table.Maybe(&store, std::chrono::duration<double>(Clock::now() - start).count(), true);
  }  // readers deleted: no handler runs after this

  int code = kExitOk;
  // Read at the end: the publisher of a simulation may write it while the listener runs.
  std::vector<imupos::csv::TrajRow> truth;
  if (!args.truth.empty()) {
    std::string error;
    if (!imupos::csv::ReadTrajCsv(args.truth, &truth, &error)) {
      std::fprintf(stderr, "imupos-listen: %s\n", error.c_str());
      truth.clear();
      code = kExitFile;
    }
  }
  if (csv.is_open()) {
    csv.Flush(&store, Clock::now(), true);
    if (!csv.Close()) {
      std::fprintf(stderr, "imupos-listen: %s: write failed\n", args.csv.c_str());
      code = kExitFile;
    } else {
      std::printf("imupos-listen: wrote %llu poses of %s to %s\n",
                  static_cast<unsigned long long>(csv.rows()),
                  store.csv_device.empty() ? "(no device)" : store.csv_device.c_str(),
                  args.csv.c_str());
    }
  }
  for (const auto& [id, d] : store.devices) {
    std::printf("imupos-listen: %s: %llu poses", id.c_str(),
                static_cast<unsigned long long>(d.poses));
    if (d.have_pose) {
      const auto& p = d.pose.p_nav_m();
      std::printf(", last at t %.3f s: p (%+.4f, %+.4f, %+.4f) m, %s",
                  imupos::core::NsToS(d.pose.t_ns()), p.x(), p.y(), p.z(),
                  d.pose.still() ? "still" : "moving");
    }
    if (!truth.empty() && !d.track.empty()) {
      const eval::SimMetrics m = eval::EvaluateSim(d.track, truth);
      if (m.matched_rows > 0) std::printf(", final error %.4f m", m.final_error_norm_m);
    }
    std::printf("\n");
  }
  if (!args.svg.empty()) {
    if (WriteText(args.svg, Plot(store.devices, truth))) {
      std::printf("imupos-listen: plot written to %s\n", args.svg.c_str());
    } else {
      code = kExitFile;
    }
  }
  std::fflush(stdout);
  return code;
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
    std::fprintf(stderr, "imupos-listen: DDS set-up failed: %s\n", e.what());
    return kExitDds;
  }
}
