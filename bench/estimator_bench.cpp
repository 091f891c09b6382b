// imupos-estimator-bench: the cost of core::DeviceEstimator::Step, against a minimal strapdown
// step measured in the same run (Google Benchmark).
//
//   estimator_step         the full Step over a realistic 1 kHz recording (bmi, rest and motion),
//                          one replay per iteration from a fresh estimator
//   strapdown_baseline     the same replay through the minimal strapdown step below (quaternion
//                          update, rotation to nav, gravity removal, double integration; no
//                          gate, detection, alignment or bias work)
//   rest_window/N        the full Step over a 150 s rest with bias.rest_window = N: the
//                          worst case for the medians (the window fills and is refreshed every N
//                          samples). Mean cost per sample must not grow with N; the Step that
//                          takes a bias (bias_step_us, median of those Steps) does: it is the
//                          O(N) medians, once every N samples.
//   worst_step/N           the slowest single Step over a long rest-move-rest stream (a 30 s
//                          rest, the realistic recording, a 30 s rest, the recording again) with
//                          bias.rest_window = N: the bias Steps, the motion onsets (the onset
//                          history integrated again) and the alignment, each timed on its own
//                          (thread CPU time, the two clock reads included; a Step's time is its
//                          least over three replays of the stream)
//   devices/N              N estimators stepped interleaved (sample k of every device, then
//                          k + 1), each at its own place in the recording: the cache cost of many
//                          devices in one worker, and heap bytes per device (counted allocator)
//
// Only ratios within one run count (the machine is shared). Time is CPU time. Ends with one
// `RESULT {json}` line. --smoke: short runs, fewer sizes (for CI). Other arguments go to Google
// Benchmark (e.g. --benchmark_repetitions=5).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "imupos/core/estimator.hpp"
#include "recording.hpp"

// --- A counting allocator: every operator new of the process, live bytes and calls. ---
namespace {
std::atomic<std::int64_t> g_live_bytes{0};
std::atomic<std::uint64_t> g_alloc_calls{0};

void* CountedAlloc(std::size_t size, std::size_t align) {
  void* p = nullptr;
  if (align <= alignof(std::max_align_t)) {
    p = std::malloc(size == 0 ? 1 : size);
  } else if (posix_memalign(&p, align, size == 0 ? 1 : size) != 0) {
    p = nullptr;
  }
  if (p == nullptr) throw std::bad_alloc();
  g_live_bytes.fetch_add(static_cast<std::int64_t>(malloc_usable_size(p)),
                         std::memory_order_relaxed);
  g_alloc_calls.fetch_add(1, std::memory_order_relaxed);
  return p;
}

void CountedFree(void* p) noexcept {
  if (p == nullptr) return;
  g_live_bytes.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(p)),
                         std::memory_order_relaxed);
  std::free(p);
}
}  // namespace

void* operator new(std::size_t size) { return CountedAlloc(size, 0); }
void* operator new[](std::size_t size) { return CountedAlloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t align) {
  return CountedAlloc(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return CountedAlloc(size, static_cast<std::size_t>(align));
}
void operator delete(void* p) noexcept { CountedFree(p); }
void operator delete[](void* p) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t) noexcept { CountedFree(p); }
void operator delete(void* p, std::align_val_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::align_val_t) noexcept { CountedFree(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { CountedFree(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { CountedFree(p); }

namespace {

namespace core = imupos::core;
namespace ib = imupos::bench;

// The baseline: what any strapdown integrator must do per sample, and nothing more.
class MinimalStrapdown {
 public:
  void Step(const core::ImuSample& s) noexcept {
    if (!have_last_) {
      have_last_ = true;
      last_t_ns_ = s.t_ns;
      return;
    }
    const double dt = static_cast<double>(s.t_ns - last_t_ns_) * 1e-9;
    last_t_ns_ = s.t_ns;
    // q <- q * exp(w dt): the rotation vector over the step, exact for any angle.
    const Eigen::Vector3d theta = s.gyro_rad_s * dt;
    const double angle = theta.norm();
    Eigen::Quaterniond dq;
    if (angle > 1e-12) {
      dq = Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
    } else {
      dq = Eigen::Quaterniond(1.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
    }
    q_ = (q_ * dq).normalized();
    // Specific force to nav, gravity removed, integrated twice.
    const Eigen::Vector3d a_nav = q_ * s.accel_m_s2 - Eigen::Vector3d(0.0, 0.0, 9.80665);
    v_ += a_nav * dt;
    p_ += v_ * dt;
  }
  const Eigen::Vector3d& p() const { return p_; }

 private:
  bool have_last_ = false;
  std::int64_t last_t_ns_ = 0;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
};

const std::vector<core::ImuSample>& Realistic() {
  static const std::vector<core::ImuSample> samples = ib::RealisticRecording(1000.0);
  return samples;
}

const std::vector<core::ImuSample>& LongRest() {
  static const std::vector<core::ImuSample> samples = ib::RestRecording(150.0, 1000.0);
  return samples;
}

std::int64_t ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void SetSampleCounters(benchmark::State& state, std::size_t samples_per_iteration) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples_per_iteration));
  state.counters["samples_per_iter"] = static_cast<double>(samples_per_iteration);
}

void BM_EstimatorStep(benchmark::State& state) {
  const auto& rec = Realistic();
  std::uint64_t accepted = 0;
  std::uint64_t allocs_in_steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto estimator = std::make_unique<core::DeviceEstimator>();
    const std::uint64_t calls_before = g_alloc_calls.load();
    state.ResumeTiming();
    for (const auto& s : rec) {
      const core::StepResult r = estimator->Step(s);
      accepted += r.accepted() ? 1 : 0;
    }
    benchmark::DoNotOptimize(estimator->pose().p_nav_m.data());
    state.PauseTiming();
    allocs_in_steps += g_alloc_calls.load() - calls_before;
    estimator.reset();
    state.ResumeTiming();
  }
  SetSampleCounters(state, rec.size());
  state.counters["recording_s"] = ib::RecordingSeconds(rec);
  state.counters["accepted_share"] =
      static_cast<double>(accepted) / static_cast<double>(state.iterations() * rec.size());
  state.counters["allocs_per_sample"] =
      static_cast<double>(allocs_in_steps) / static_cast<double>(state.iterations() * rec.size());
}

void BM_StrapdownBaseline(benchmark::State& state) {
  const auto& rec = Realistic();
  for (auto _ : state) {
    MinimalStrapdown strapdown;
    for (const auto& s : rec) strapdown.Step(s);
    benchmark::DoNotOptimize(strapdown.p().data());
  }
  SetSampleCounters(state, rec.size());
  state.counters["recording_s"] = ib::RecordingSeconds(rec);
}

void BM_RestWindow(benchmark::State& state) {
  const auto& rec = LongRest();
  core::EstimatorConfig config;
  config.bias.rest_window = static_cast<std::int32_t>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    auto estimator = std::make_unique<core::DeviceEstimator>(config);
    state.ResumeTiming();
    for (const auto& s : rec) estimator->Step(s);
    benchmark::DoNotOptimize(estimator->bias().gyro_body_rad_s.data());
    state.PauseTiming();
    estimator.reset();
    state.ResumeTiming();
  }
  SetSampleCounters(state, rec.size());
  // One more replay, outside the timing, for the slowest single Step (thread CPU time, so that
  // preemption on a loaded machine does not count) and the estimator's behaviour at this N.
  core::DeviceEstimator estimator(config);
  std::int64_t max_step_ns = 0;
  std::uint64_t bias_updates = 0, transitions = 0;
  std::vector<double> update_step_ns;  // the Steps that took a bias (the O(N) medians)
  for (const auto& s : rec) {
    const std::int64_t t0 = ThreadCpuNs();
    const core::StepResult r = estimator.Step(s);
    const std::int64_t step_ns = ThreadCpuNs() - t0;
    max_step_ns = std::max(max_step_ns, step_ns);
    if (r.bias_updated) update_step_ns.push_back(static_cast<double>(step_ns));
    bias_updates += r.bias_updated ? 1 : 0;
    transitions += r.state_changed ? 1 : 0;
  }
  std::sort(update_step_ns.begin(), update_step_ns.end());
  state.counters["max_step_us"] = static_cast<double>(max_step_ns) * 1e-3;
  state.counters["bias_step_us"] = ib::Quantile(update_step_ns, 0.5) * 1e-3;
  state.counters["bias_updates"] = static_cast<double>(bias_updates);
  state.counters["transitions"] = static_cast<double>(transitions);
}

// A long stream of rests and motions, built once per N-independent recording.
const std::vector<core::ImuSample>& RestMoveRest() {
  static const std::vector<core::ImuSample> samples = [] {
    const std::vector<core::ImuSample> rest = ib::RestRecording(30.0, 1000.0);
    const std::vector<core::ImuSample>& motion = Realistic();
    std::vector<core::ImuSample> out;
    std::int64_t offset_ns = 0;
    for (int part = 0; part < 4; ++part) {
      const std::vector<core::ImuSample>& piece = part % 2 == 0 ? rest : motion;
      const std::int64_t start_ns = piece.front().t_ns;
      const std::int64_t period_ns = piece[1].t_ns - piece[0].t_ns;
      for (core::ImuSample s : piece) {
        s.t_ns = s.t_ns - start_ns + offset_ns;
        out.push_back(s);
      }
      offset_ns = out.back().t_ns + period_ns;
    }
    return out;
  }();
  return samples;
}

// Every Step of the stream timed on its own: the slowest, the 99.9th percentile and the mean of
// the timed Steps (the last includes the clock reads, about a syscall each). The stream is
// replayed kReplays times from a fresh estimator (the same Steps each time: it is deterministic)
// and each Step's time is its least over the replays, so that an interrupt or a cache miss on a
// shared machine does not pass for the cost of a Step; the slowest single timing is reported
// beside it (max_raw_step_us).
void BM_WorstStep(benchmark::State& state) {
  constexpr int kReplays = 3;
  const auto& rec = RestMoveRest();
  core::EstimatorConfig config;
  config.bias.rest_window = static_cast<std::int32_t>(state.range(0));
  std::vector<double> step_ns(rec.size());
  std::int64_t max_raw_ns = 0;
  for (auto _ : state) {
    std::fill(step_ns.begin(), step_ns.end(), std::numeric_limits<double>::infinity());
    for (int replay = 0; replay < kReplays; ++replay) {
      state.PauseTiming();
      auto estimator = std::make_unique<core::DeviceEstimator>(config);
      state.ResumeTiming();
      for (std::size_t i = 0; i < rec.size(); ++i) {
        const std::int64_t t0 = ThreadCpuNs();
        estimator->Step(rec[i]);
        const std::int64_t dt = ThreadCpuNs() - t0;
        step_ns[i] = std::min(step_ns[i], static_cast<double>(dt));
        max_raw_ns = std::max(max_raw_ns, dt);
      }
      benchmark::DoNotOptimize(estimator->pose().p_nav_m.data());
    }
  }
  SetSampleCounters(state, rec.size() * kReplays);
  std::sort(step_ns.begin(), step_ns.end());
  state.counters["max_step_us"] = step_ns.back() * 1e-3;
  state.counters["max_raw_step_us"] = static_cast<double>(max_raw_ns) * 1e-3;
  state.counters["p999_step_us"] = ib::Quantile(step_ns, 0.999) * 1e-3;
  state.counters["recording_s"] = ib::RecordingSeconds(rec);
}

// N devices in one thread, as the service's worker holds them.
void BM_Devices(benchmark::State& state) {
  const auto& rec = Realistic();
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const std::int64_t period_ns = rec.back().t_ns - rec.front().t_ns + (rec[1].t_ns - rec[0].t_ns);
  constexpr std::size_t kSamplesPerIteration = 100;  // per device

  struct Device {
    std::unique_ptr<core::DeviceEstimator> estimator;
    std::size_t next = 0;
    std::int64_t offset_ns = 0;  // added to t_ns: the recording repeats, time goes on
  };
  const std::int64_t live_before = g_live_bytes.load();
  const std::size_t mallinfo_before = mallinfo2().uordblks + mallinfo2().hblkhd;
  std::vector<Device> devices(n);
  for (std::size_t d = 0; d < n; ++d) {
    devices[d].estimator = std::make_unique<core::DeviceEstimator>();
    devices[d].next = (d * 7919) % rec.size();  // spread over rest and motion
  }
  const double heap_per_device =
      static_cast<double>(g_live_bytes.load() - live_before) / static_cast<double>(n);
  const double mallinfo_per_device =
      static_cast<double>(mallinfo2().uordblks + mallinfo2().hblkhd - mallinfo_before) /
      static_cast<double>(n);

  core::ImuSample s;
  auto advance = [&](Device& dev) {
    s = rec[dev.next];
    s.t_ns += dev.offset_ns;
    if (++dev.next == rec.size()) {
      dev.next = 0;
      dev.offset_ns += period_ns;
    }
    dev.estimator->Step(s);
  };
  const std::uint64_t calls_before = g_alloc_calls.load();
  for (auto _ : state) {
    for (std::size_t k = 0; k < kSamplesPerIteration; ++k) {
      for (auto& dev : devices) advance(dev);
    }
  }
  const std::uint64_t calls = g_alloc_calls.load() - calls_before;
  SetSampleCounters(state, kSamplesPerIteration * n);
  state.counters["devices"] = static_cast<double>(n);
  state.counters["heap_bytes_per_device"] = heap_per_device;
  state.counters["mallinfo_bytes_per_device"] = mallinfo_per_device;
  state.counters["sizeof_estimator"] = static_cast<double>(sizeof(core::DeviceEstimator));
  state.counters["allocs_per_sample"] =
      static_cast<double>(calls) /
      static_cast<double>(state.iterations() * static_cast<std::int64_t>(kSamplesPerIteration * n));
}

// Collects every run (the median aggregate when there are repetitions) for the RESULT line.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;
  struct Figures {
    double cpu_ns_per_sample = 0.0;
    double real_ns_per_sample = 0.0;
    std::map<std::string, double> counters;
    bool from_median = false;
  };

  void ReportRuns(const std::vector<Run>& reports) override {
    benchmark::ConsoleReporter::ReportRuns(reports);
    for (const Run& run : reports) {
      if (run.error_occurred) continue;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (run.run_type == Run::RT_Aggregate && !median) continue;
      const std::string name =
          run.run_name.function_name + (run.run_name.args.empty() ? "" : "/" + run.run_name.args);
      Figures& f = figures_[name];
      if (f.from_median && !median) continue;
      const auto spi = run.counters.find("samples_per_iter");
      if (spi == run.counters.end() || spi->second.value <= 0.0) continue;
      // Adjusted times are per iteration in the run's unit (ns here).
      f.cpu_ns_per_sample = run.GetAdjustedCPUTime() / spi->second.value;
      f.real_ns_per_sample = run.GetAdjustedRealTime() / spi->second.value;
      f.counters.clear();
      for (const auto& [key, counter] : run.counters) f.counters[key] = counter.value;
      f.from_median = median;
    }
  }
  const std::map<std::string, Figures>& figures() const { return figures_; }

 private:
  std::map<std::string, Figures> figures_;
};

}  // namespace

int main(int argc, char** argv) {
  bool smoke = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      smoke = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  std::string min_time = smoke ? "--benchmark_min_time=0.01" : "--benchmark_min_time=0.3";
  std::string reps = smoke ? "--benchmark_repetitions=1" : "--benchmark_repetitions=5";
  std::string interleave = "--benchmark_enable_random_interleaving=true";
  std::string unit = "--benchmark_time_unit=ns";
  // Defaults first: arguments given on the command line come later and win.
  args.insert(args.begin() + 1, {min_time.data(), reps.data(), interleave.data(), unit.data()});
  int n_args = static_cast<int>(args.size());

  const std::vector<std::int64_t> windows =
      smoke ? std::vector<std::int64_t>{64, 65536}
            : std::vector<std::int64_t>{64, 256, 1024, 4096, 16384, 65536};
  const std::vector<std::int64_t> device_counts =
      smoke ? std::vector<std::int64_t>{1, 10} : std::vector<std::int64_t>{1, 10, 100, 1000};

  benchmark::RegisterBenchmark("estimator_step", BM_EstimatorStep)->Unit(benchmark::kNanosecond);
  benchmark::RegisterBenchmark("strapdown_baseline", BM_StrapdownBaseline)
      ->Unit(benchmark::kNanosecond);
  auto* mw = benchmark::RegisterBenchmark("rest_window", BM_RestWindow);
  for (auto w : windows) mw->Arg(w);
  mw->Unit(benchmark::kNanosecond);
  const std::vector<std::int64_t> worst_windows =
      smoke ? std::vector<std::int64_t>{4096} : std::vector<std::int64_t>{64, 4096, 65536};
  auto* ws = benchmark::RegisterBenchmark("worst_step", BM_WorstStep);
  for (auto w : worst_windows) ws->Arg(w);
  ws->Unit(benchmark::kNanosecond)->Iterations(1);
  auto* dv = benchmark::RegisterBenchmark("devices", BM_Devices);
  for (auto n : device_counts) dv->Arg(n);
  dv->Unit(benchmark::kNanosecond);
  if (smoke) {
    mw->Iterations(1);
  }

  benchmark::Initialize(&n_args, args.data());
  // Plain tabular output: no colour escape codes in logs (or before the RESULT line).
  CollectingReporter reporter(benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  const auto& f = reporter.figures();
  ib::Json result;
  result.Add("bench", "estimator").Add("smoke", smoke).Add("time", "cpu");
  const auto step = f.find("estimator_step");
  const auto base = f.find("strapdown_baseline");
  if (step != f.end()) {
    const double rec_s = step->second.counters.at("recording_s");
    const double n = step->second.counters.at("samples_per_iter");
    result.Add("recording_s", rec_s).Add("samples", static_cast<std::int64_t>(n));
    result.Add("ns_per_sample", step->second.cpu_ns_per_sample);
    result.Add("realtime_x", rec_s * 1e9 / (step->second.cpu_ns_per_sample * n));
    result.Add("allocs_per_sample", step->second.counters.at("allocs_per_sample"));
  }
  if (base != f.end()) {
    const double rec_s = base->second.counters.at("recording_s");
    const double n = base->second.counters.at("samples_per_iter");
    result.Add("baseline_ns_per_sample", base->second.cpu_ns_per_sample);
    result.Add("baseline_realtime_x", rec_s * 1e9 / (base->second.cpu_ns_per_sample * n));
  }
  // The baseline's ns per sample: every Step figure below is also given in its units (x
  // baseline), the only comparison a shared machine allows.
  const double base_ns = base != f.end() ? base->second.cpu_ns_per_sample : 0.0;
  if (step != f.end() && base != f.end()) {
    result.Add("ratio_vs_baseline",
               step->second.cpu_ns_per_sample / base->second.cpu_ns_per_sample);
    result.Add("mean_step_x_baseline", step->second.cpu_ns_per_sample / base_ns);
  }
  ib::Json window_ns, window_max_us, window_bias_us, window_updates, window_transitions;
  ib::Json window_max_x, window_bias_x;
  double first_window_ns = 0.0, last_window_ns = 0.0;
  for (auto w : windows) {
    const auto it = f.find("rest_window/" + std::to_string(w));
    if (it == f.end()) continue;
    window_ns.Add(std::to_string(w), it->second.cpu_ns_per_sample);
    window_max_us.Add(std::to_string(w), it->second.counters.at("max_step_us"));
    window_bias_us.Add(std::to_string(w), it->second.counters.at("bias_step_us"));
    window_updates.Add(std::to_string(w), it->second.counters.at("bias_updates"));
    window_transitions.Add(std::to_string(w), it->second.counters.at("transitions"));
    if (base_ns > 0.0) {
      window_max_x.Add(std::to_string(w), it->second.counters.at("max_step_us") * 1e3 / base_ns);
      window_bias_x.Add(std::to_string(w), it->second.counters.at("bias_step_us") * 1e3 / base_ns);
    }
    if (first_window_ns == 0.0) first_window_ns = it->second.cpu_ns_per_sample;
    last_window_ns = it->second.cpu_ns_per_sample;
  }
  result.Add("rest_window_ns_per_sample", window_ns);
  result.Add("rest_window_max_step_us", window_max_us);
  result.Add("rest_window_bias_step_us", window_bias_us);
  result.Add("rest_window_bias_updates", window_updates);
  result.Add("rest_window_transitions", window_transitions);
  result.Add("rest_window_max_step_x_baseline", window_max_x);
  result.Add("rest_window_bias_step_x_baseline", window_bias_x);
  ib::Json worst_us, worst_p999_us, worst_raw_us, worst_x;
  for (auto w : worst_windows) {
    const auto it = f.find("worst_step/" + std::to_string(w));
    if (it == f.end()) continue;
    worst_us.Add(std::to_string(w), it->second.counters.at("max_step_us"));
    worst_p999_us.Add(std::to_string(w), it->second.counters.at("p999_step_us"));
    worst_raw_us.Add(std::to_string(w), it->second.counters.at("max_raw_step_us"));
    if (base_ns > 0.0) {
      worst_x.Add(std::to_string(w), it->second.counters.at("max_step_us") * 1e3 / base_ns);
    }
  }
  result.Add("worst_step_us", worst_us);
  result.Add("worst_step_p999_us", worst_p999_us);
  result.Add("worst_step_raw_us", worst_raw_us);
  result.Add("worst_step_x_baseline", worst_x);
  if (first_window_ns > 0.0) {
    result.Add("rest_window_growth", last_window_ns / first_window_ns);
  }
  ib::Json dev_ns, dev_heap, dev_mallinfo;
  for (auto n : device_counts) {
    const auto it = f.find("devices/" + std::to_string(n));
    if (it == f.end()) continue;
    dev_ns.Add(std::to_string(n), it->second.cpu_ns_per_sample);
    dev_heap.Add(std::to_string(n), it->second.counters.at("heap_bytes_per_device"));
    dev_mallinfo.Add(std::to_string(n), it->second.counters.at("mallinfo_bytes_per_device"));
  }
  result.Add("devices_ns_per_sample", dev_ns);
  result.Add("devices_heap_bytes_per_device", dev_heap);
  result.Add("devices_mallinfo_bytes_per_device", dev_mallinfo);
  result.Add("sizeof_estimator", static_cast<std::int64_t>(sizeof(core::DeviceEstimator)));
  ib::PrintResult(result);
  return 0;
}
