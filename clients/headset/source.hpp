// Where imupos-headset's readings come from: one simulator per device (its own seed), or one
// recording that every device sends.
#pragma once

#include <cstddef>
#include <vector>

#include "headset/options.hpp"
#include "imupos/core/types.hpp"
#include "imupos/sim/sim.hpp"

namespace imupos::headset {

class Source {
 public:
  // Throws std::runtime_error (file) or std::invalid_argument (simulator options).
  Source(const Options& options, std::size_t devices);

  std::size_t total_per_device() const { return total_per_device_; }
  // Device time from the first to the last reading, s.
  double span_s() const { return span_s_; }
  bool simulated() const { return !simulators_.empty(); }

  // Reading k of device d, in order (k = 0, 1, ... for every d). truth: filled for device 0 of a
  // simulation when not null. False after the last reading.
  bool Next(std::size_t d, std::size_t k, core::ImuSample* sample, sim::TruthState* truth);

 private:
  void LoadRecording(const std::string& path);

  std::vector<core::ImuSample> recording_;
  std::vector<sim::ImuSimulator> simulators_;
  std::size_t total_per_device_ = 0;
  double span_s_ = 0.0;
};

}  // namespace imupos::headset
