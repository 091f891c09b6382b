#include "headset/source.hpp"

#include <cstdint>
#include <stdexcept>

#include "imupos/core/conventions.hpp"
#include "imupos/csv/csv.hpp"

namespace imupos::headset {

Source::Source(const Options& options, std::size_t devices) {
  if (!options.csv.empty()) {
    LoadRecording(options.csv);
    return;
  }
  sim::SimulatorOptions sim_options;
  sim_options.rate_hz = options.rate_hz;
  const sim::SensorModel model = *sim::SensorByName(options.sensor);
  for (std::size_t d = 0; d < devices; ++d) {
    simulators_.emplace_back(sim::MakeScenario(options.scenario), model, options.seed + d,
                             sim_options);
  }
  const sim::ImuSimulator& first = simulators_.front();
  total_per_device_ = first.sample_count();
  span_s_ = total_per_device_ == 0
                ? 0.0
                : core::NsToS(sim::SampleOffsetNs(first.rate_hz(), total_per_device_ - 1));
}

void Source::LoadRecording(const std::string& path) {
  std::string error;
  if (!csv::ReadImuCsv(path, &recording_, &error)) throw std::runtime_error(error);
  if (recording_.empty()) throw std::runtime_error(path + ": no samples");
  total_per_device_ = recording_.size();
  std::int64_t first = INT64_MIN, last = INT64_MIN;
  for (const auto& r : recording_) {
    if (r.t_ns == INT64_MIN) continue;  // a time the reader could not parse
    if (first == INT64_MIN) first = r.t_ns;
    last = r.t_ns;
  }
  span_s_ = first == INT64_MIN ? 0.0 : core::NsToS(last - first);
}

bool Source::Next(std::size_t d, std::size_t k, core::ImuSample* sample, sim::TruthState* truth) {
  if (!simulated()) {
    if (k >= recording_.size()) return false;
    *sample = recording_[k];
    return true;
  }
  return simulators_[d].Next(sample, d == 0 ? truth : nullptr);
}

}  // namespace imupos::headset
