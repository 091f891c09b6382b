#include "itest_common.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "dds_test_env.hpp"
#include "imupos/core/estimator.hpp"
#include "imupos/dds/convert.hpp"
#include "imupos/idl/imuposPubSubTypes.h"
#include "imupos/runtime/output_policy.hpp"
#include "imupos/sim/imu_simulator.hpp"
#include "imupos/sim/scenarios.hpp"
#include "imupos/sim/sensor_model.hpp"

namespace imupos::itest {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

// --- Streams ---

std::string Encode(const StreamSpec& s) {
  std::ostringstream os;
  os.precision(17);
  os << "id=" << s.device_id << ",scenario=" << s.scenario << ",seed=" << s.seed
     << ",rate=" << s.rate_hz << ",roll=" << s.roll_deg << ",pitch=" << s.pitch_deg
     << ",rest=" << s.rest_s << ",leg=" << s.leg_s << ",t0=" << s.t0_ns << ",seq0=" << s.seq0
     << ",faults=" << (s.faults ? 1 : 0) << ",drop=" << s.drop_every << ",skip=" << s.skip_s;
  return os.str();
}

StreamSpec Decode(const std::string& text) {
  StreamSpec s;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("stream spec item " + item);
    const std::string k = item.substr(0, eq);
    const std::string v = item.substr(eq + 1);
    if (k == "id") {
      s.device_id = v;
    } else if (k == "scenario") {
      s.scenario = v;
    } else if (k == "seed") {
      s.seed = std::stoull(v);
    } else if (k == "rate") {
      s.rate_hz = std::stod(v);
    } else if (k == "roll") {
      s.roll_deg = std::stod(v);
    } else if (k == "pitch") {
      s.pitch_deg = std::stod(v);
    } else if (k == "rest") {
      s.rest_s = std::stod(v);
    } else if (k == "leg") {
      s.leg_s = std::stod(v);
    } else if (k == "t0") {
      s.t0_ns = std::stoll(v);
    } else if (k == "seq0") {
      s.seq0 = std::stoull(v);
    } else if (k == "faults") {
      s.faults = v == "1";
    } else if (k == "drop") {
      s.drop_every = static_cast<std::uint32_t>(std::stoul(v));
    } else if (k == "skip") {
      s.skip_s = std::stod(v);
    } else {
      throw std::invalid_argument("stream spec key " + k);
    }
  }
  return s;
}

namespace {

sim::Trajectory MakeTrajectory(const StreamSpec& spec) {
  sim::ScenarioOptions options;
  options.roll_rad = spec.roll_deg * sim::kRadPerDeg;
  options.pitch_rad = spec.pitch_deg * sim::kRadPerDeg;
  options.rest_before_s = spec.rest_s;
  options.rest_after_s = spec.rest_s;
  options.leg_duration_s = spec.leg_s;
  return sim::MakeScenario(spec.scenario, options);
}

sim::SimulatedRun Run(const StreamSpec& spec) {
  sim::SimulatorOptions options;
  options.rate_hz = spec.rate_hz;
  options.t0_ns = spec.t0_ns;
  return sim::Simulate(MakeTrajectory(spec), sim::Stim300Model(), spec.seed, options);
}

}  // namespace

std::vector<Reading> BuildStream(const StreamSpec& spec) {
  const sim::SimulatedRun run = Run(spec);
  std::vector<Reading> out;
  out.reserve(run.samples.size() + 1);
  const std::int64_t keep_from_ns = spec.t0_ns + static_cast<std::int64_t>(spec.skip_s * 1e9);
  std::size_t skipped = 0;
  while (skipped < run.samples.size() && run.samples[skipped].t_ns < keep_from_ns) ++skipped;
  for (std::size_t i = skipped; i < run.samples.size(); ++i) {
    Reading r;
    r.seq = spec.seq0 + (i - skipped);
    r.sample = run.samples[i];
    if (spec.faults) {
      if (i == 100) r.sample.accel_m_s2.x() = std::numeric_limits<double>::quiet_NaN();
      if (i == 200) r.sample.t_ns = out.back().sample.t_ns - 1'000'000;
      if (i == 400) r.sample.accel_m_s2.z() = 1e4;
    }
    if (spec.drop_every > 0 && i % spec.drop_every == spec.drop_every - 1) continue;
    out.push_back(r);
    if (spec.faults && i == 299) out.push_back(r);  // the same message twice
  }
  return out;
}

Eigen::Vector3d FinalTruePosition(const StreamSpec& spec) { return Run(spec).truth.back().p_nav_m; }

// --- Expected outputs ---

Expected ComputeExpected(const std::string& device_id, const std::vector<Reading>& readings,
                         const config::Config& config,
                         const std::vector<std::size_t>& reset_before) {
  Expected out;
  core::DeviceEstimator estimator(config.estimator);
  runtime::OutputPolicy policy(
      runtime::MakeOutputPolicyConfig(config.service.pose_rate_hz, config.service.status_period_s));
  core::SampleCounters base;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    for (std::size_t r : reset_before) {
      if (r == i) {
        base += estimator.counters();
        estimator.Reset();
        policy.Reset();
      }
    }
    const Reading& reading = readings[i];
    // As the service does: readings left out of the sequence abandon a motion (it cannot be
    // integrated over the hole).
    if (i > 0 && reading.seq > readings[i - 1].seq + 1) {
      estimator.NoteLostReadings(reading.seq - readings[i - 1].seq - 1);
    }
    const core::StepResult result = estimator.Step(reading.sample);
    const runtime::OutputDecision d = policy.Decide(result, reading.sample.t_ns);
    if (d.pose) {
      msg::Pose m;
      m.device_id(device_id);
      dds::ToMsg(estimator.pose(), reading.seq, &m);
      out.poses.push_back(m);
    }
    if (d.bias) {
      msg::Bias m;
      m.device_id(device_id);
      dds::ToMsg(estimator.bias(), reading.seq, reading.sample.t_ns, &m);
      out.biases.push_back(m);
    }
    if (d.stillness) {
      msg::Stillness m;
      m.device_id(device_id);
      dds::ToMsg(estimator.stillness(), reading.seq, reading.sample.t_ns, &m);
      out.stillness.push_back(m);
    }
  }
  base += estimator.counters();
  out.counters = base;
  return out;
}

namespace {

// Bitwise: NaN equals NaN of the same payload, +0 differs from -0.
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class Differ {
 public:
  template <class T>
  void Eq(const char* name, const T& a, const T& b) {
    if (!out_.empty() || a == b) return;
    std::ostringstream os;
    os << name << ": " << a << " != " << b;
    out_ = os.str();
  }
  void D(const char* name, double a, double b) {
    if (!out_.empty() || Same(a, b)) return;
    std::ostringstream os;
    os.precision(17);
    os << name << ": " << a << " != " << b;
    out_ = os.str();
  }
  void V(const char* name, const msg::Vector3& a, const msg::Vector3& b) {
    D(name, a.x(), b.x());
    D(name, a.y(), b.y());
    D(name, a.z(), b.z());
  }
  std::string str() const { return out_; }

 private:
  std::string out_;
};

}  // namespace

std::string Diff(const msg::Pose& a, const msg::Pose& b) {
  Differ d;
  d.Eq("device_id", a.device_id().to_string(), b.device_id().to_string());
  d.Eq("source_seq", a.source_seq(), b.source_seq());
  d.Eq("t_ns", a.t_ns(), b.t_ns());
  d.Eq("valid", a.valid(), b.valid());
  d.Eq("frame", a.frame().to_string(), b.frame().to_string());
  d.V("p_nav_m", a.p_nav_m(), b.p_nav_m());
  d.V("v_nav_m_s", a.v_nav_m_s(), b.v_nav_m_s());
  d.D("q.w", a.q_nav_body().w(), b.q_nav_body().w());
  d.D("q.x", a.q_nav_body().x(), b.q_nav_body().x());
  d.D("q.y", a.q_nav_body().y(), b.q_nav_body().y());
  d.D("q.z", a.q_nav_body().z(), b.q_nav_body().z());
  d.Eq("still", a.still(), b.still());
  d.D("time_since_zupt_s", a.time_since_zupt_s(), b.time_since_zupt_s());
  d.V("w_body_rad_s", a.w_body_rad_s(), b.w_body_rad_s());
  d.V("p_var_nav_m2", a.p_var_nav_m2(), b.p_var_nav_m2());
  d.V("v_var_nav_m2_s2", a.v_var_nav_m2_s2(), b.v_var_nav_m2_s2());
  d.V("att_var_nav_rad2", a.att_var_nav_rad2(), b.att_var_nav_rad2());
  return d.str();
}

std::string Diff(const msg::Bias& a, const msg::Bias& b) {
  Differ d;
  d.Eq("device_id", a.device_id().to_string(), b.device_id().to_string());
  d.Eq("source_seq", a.source_seq(), b.source_seq());
  d.Eq("t_ns", a.t_ns(), b.t_ns());
  d.Eq("estimate_seq", a.estimate_seq(), b.estimate_seq());
  d.Eq("valid", a.valid(), b.valid());
  d.Eq("accepted", a.accepted(), b.accepted());
  d.Eq("reject_reason", a.reject_reason().to_string(), b.reject_reason().to_string());
  d.V("accel_nav_m_s2", a.accel_nav_m_s2(), b.accel_nav_m_s2());
  d.V("gyro_body_rad_s", a.gyro_body_rad_s(), b.gyro_body_rad_s());
  d.V("accel_spread_m_s2", a.accel_spread_m_s2(), b.accel_spread_m_s2());
  d.V("gyro_spread_rad_s", a.gyro_spread_rad_s(), b.gyro_spread_rad_s());
  d.D("gravity_m_s2", a.gravity_m_s2(), b.gravity_m_s2());
  d.Eq("sample_count", a.sample_count(), b.sample_count());
  d.Eq("window_start_ns", a.window_start_ns(), b.window_start_ns());
  d.Eq("window_end_ns", a.window_end_ns(), b.window_end_ns());
  return d.str();
}

std::string Diff(const msg::Stillness& a, const msg::Stillness& b) {
  Differ d;
  d.Eq("device_id", a.device_id().to_string(), b.device_id().to_string());
  d.Eq("source_seq", a.source_seq(), b.source_seq());
  d.Eq("t_ns", a.t_ns(), b.t_ns());
  d.Eq("state", static_cast<int>(a.state()), static_cast<int>(b.state()));
  d.Eq("still", a.still(), b.still());
  d.D("statistic", a.statistic(), b.statistic());
  d.D("threshold", a.threshold(), b.threshold());
  d.D("time_in_state_s", a.time_in_state_s(), b.time_in_state_s());
  d.Eq("transitions", a.transitions(), b.transitions());
  d.Eq("implausible_tilt_drifts", a.implausible_tilt_drifts(), b.implausible_tilt_drifts());
  d.Eq("level_floor_stops", a.level_floor_stops(), b.level_floor_stops());
  d.Eq("threshold_raised", a.threshold_raised(), b.threshold_raised());
  return d.str();
}

// --- Processes ---

std::vector<std::string> MappedShmFiles(pid_t pid) {
  std::vector<std::string> out;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto pos = line.find("/dev/shm/");
    if (pos == std::string::npos) continue;
    std::string path = line.substr(pos);
    const auto deleted = path.find(" (deleted)");
    if (deleted != std::string::npos) path = path.substr(0, deleted);
    bool seen = false;
    for (const auto& p : out) seen = seen || p == path;
    if (!seen) out.push_back(path);
  }
  return out;
}

bool FileExists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

// --- Collector ---

std::string ToString(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream os;
  os << prefix;
  return os.str();
}

namespace {

// Takes every sample of one topic into a per-device list (or, for status, the last one).
template <class T>
class KeepAll : public fdds::DataReaderListener {
 public:
  using Store = std::function<void(const T&, const fdds::SampleInfo&)>;
  explicit KeepAll(Store store) : store_(std::move(store)) {}
  void on_data_available(fdds::DataReader* reader) override {
    T sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) store_(sample, info);
    }
  }

 private:
  Store store_;
};

}  // namespace

struct Collector::Impl {
  mutable std::mutex mutex;
  std::map<std::string, std::vector<msg::Pose>> poses;
  std::map<std::string, std::vector<PoseArrival>> pose_arrivals;
  std::map<std::string, std::vector<msg::Bias>> biases;
  std::map<std::string, std::vector<msg::Stillness>> stillness;
  msg::ServiceStatus status;
  std::uint64_t status_count = 0;

  KeepAll<msg::Pose> pose_listener{[this](const msg::Pose& m, const fdds::SampleInfo& info) {
    const auto at = std::chrono::steady_clock::now();
    std::lock_guard<std::mutex> lock(mutex);
    poses[m.device_id().to_string()].push_back(m);
    pose_arrivals[m.device_id().to_string()].push_back(
        {eprosima::fastrtps::rtps::iHandle2GUID(info.publication_handle).guidPrefix, at});
  }};
  KeepAll<msg::Bias> bias_listener{[this](const msg::Bias& m, const fdds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    biases[m.device_id().to_string()].push_back(m);
  }};
  KeepAll<msg::Stillness> stillness_listener{
      [this](const msg::Stillness& m, const fdds::SampleInfo&) {
        std::lock_guard<std::mutex> lock(mutex);
        stillness[m.device_id().to_string()].push_back(m);
      }};
  std::string service_id;
  KeepAll<msg::ServiceStatus> status_listener{
      [this](const msg::ServiceStatus& m, const fdds::SampleInfo&) {
        if (!service_id.empty() && m.service_id().to_string() != service_id) return;
        std::lock_guard<std::mutex> lock(mutex);
        status = m;
        ++status_count;
      }};
  // Last: deleted (with its readers) before the listeners.
  std::unique_ptr<dds::Participant> participant;
};

Collector::Collector(int domain_id, bool poses, const std::string& service_id,
                     const dds::SecurityFiles& security)
    : impl_(std::make_unique<Impl>()) {
  impl_->service_id = service_id;
  dds::LoadQosProfiles(dds::DefaultQosFile());
  impl_->participant = std::make_unique<dds::Participant>(domain_id, testing::TestDdsProfile(),
                                                          "imupos-itest-collector", security);
  dds::Participant& p = *impl_->participant;
  const auto mask = fdds::StatusMask::data_available();
  if (poses) {
    p.MakeReader(p.MakeTopic(dds::kPoseTopic, new msg::PosePubSubType()), dds::kProfilePoseReader,
                 &impl_->pose_listener, mask);
  }
  p.MakeReader(p.MakeTopic(dds::kBiasTopic, new msg::BiasPubSubType()), dds::kProfileStateReader,
               &impl_->bias_listener, mask);
  p.MakeReader(p.MakeTopic(dds::kStillnessTopic, new msg::StillnessPubSubType()),
               dds::kProfileStateReader, &impl_->stillness_listener, mask);
  p.MakeReader(p.MakeTopic(dds::kStatusTopic, new msg::ServiceStatusPubSubType()),
               dds::kProfileStatusReader, &impl_->status_listener, mask);
}

Collector::~Collector() { impl_->participant.reset(); }

std::vector<msg::Pose> Collector::Poses(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->poses.find(device);
  return it == impl_->poses.end() ? std::vector<msg::Pose>{} : it->second;
}

std::vector<PoseArrival> Collector::PoseArrivals(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->pose_arrivals.find(device);
  return it == impl_->pose_arrivals.end() ? std::vector<PoseArrival>{} : it->second;
}

std::vector<msg::Bias> Collector::Biases(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->biases.find(device);
  return it == impl_->biases.end() ? std::vector<msg::Bias>{} : it->second;
}

std::vector<msg::Stillness> Collector::Stillness(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->stillness.find(device);
  return it == impl_->stillness.end() ? std::vector<msg::Stillness>{} : it->second;
}

std::size_t Collector::PoseCount(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  auto it = impl_->poses.find(device);
  return it == impl_->poses.end() ? 0 : it->second.size();
}

std::size_t Collector::BiasDevices() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->biases.size();
}

std::size_t Collector::StillnessDevices() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stillness.size();
}

bool Collector::HasStatus() const { return StatusCount() > 0; }

msg::ServiceStatus Collector::LastStatus() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->status;
}

msg::DeviceStatus Collector::DeviceStatus(const std::string& device) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& d : impl_->status.devices()) {
    if (d.device_id().to_string() == device) return d;
  }
  return {};
}

std::uint64_t Collector::StatusCount() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->status_count;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string StatusValue(const std::string& tsv, const std::string& name) {
  std::istringstream lines(tsv);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.compare(0, name.size() + 1, name + "\t") == 0) return line.substr(name.size() + 1);
  }
  return "";
}

}  // namespace imupos::itest
