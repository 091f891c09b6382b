// Shared by every benchmark: the simulated recordings they replay, and the few helpers that
// turn measurements into the `RESULT {json}` line each benchmark ends with.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::bench {

// The realistic input: a BMI-class (phone-grade) IMU at rate_hz through rests and every kind of
// motion the estimator meets (translation there and back, a vertical circle, a roll out and
// back, a steady yaw turn), 46 s, about half of it at rest. Deterministic for a seed.
std::vector<core::ImuSample> RealisticRecording(double rate_hz = 1000.0, std::uint64_t seed = 11);
// A long rest (the worst case for the bias medians: the window fills and is refreshed every
// rest_window samples). BMI-class, deterministic.
std::vector<core::ImuSample> RestRecording(double duration_s, double rate_hz = 1000.0,
                                           std::uint64_t seed = 12);

// Duration covered by a recording (last minus first time stamp plus one sample period).
double RecordingSeconds(const std::vector<core::ImuSample>& samples);

// q-quantile (0..1) of a sorted vector by the nearest-rank rule; 0 for an empty one.
double Quantile(const std::vector<double>& sorted, double q);

// A tiny JSON object builder, enough for flat RESULT lines with nested objects.
class Json {
 public:
  Json& Add(const std::string& key, double value);
  Json& Add(const std::string& key, std::int64_t value);
  Json& Add(const std::string& key, std::uint64_t value);
  Json& Add(const std::string& key, int value) {
    return Add(key, static_cast<std::int64_t>(value));
  }
  Json& Add(const std::string& key, const std::string& value);
  Json& Add(const std::string& key, const char* value) { return Add(key, std::string(value)); }
  Json& Add(const std::string& key, bool value);
  Json& Add(const std::string& key, const Json& object);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void Key(const std::string& key);
  std::string body_;
};

// Prints "RESULT <json>" on its own line to stdout and flushes.
void PrintResult(const Json& json);

}  // namespace imupos::bench
