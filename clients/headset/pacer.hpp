// imupos-headset's pacing: each reading is sent at its own time stamp's offset from the first,
// divided by the speed, on the wall clock from the start.
#pragma once

#include <chrono>
#include <cstdint>

namespace imupos::headset {

using Clock = std::chrono::steady_clock;

class Pacer {
 public:
  // speed: times real time; 0 sends as fast as possible.
  Pacer(double speed, Clock::time_point start) : speed_(speed), start_(start) {}

  // Waits until the reading at t_ns is due. A bad time stamp (INT64_MIN, a recording's cell the
  // reader could not parse) is sent as it is but does not move the pace; nor does a time going
  // back.
  void WaitFor(std::int64_t t_ns);
  // Device time sent so far (the largest offset from the first reading), s.
  double sent_s() const { return sent_s_; }

 private:
  double speed_;
  Clock::time_point start_;
  bool have_t0_ = false;
  std::int64_t t0_ns_ = 0;
  double pace_s_ = 0.0;  // wall time offset of the current reading, never going back
  double sent_s_ = 0.0;
};

}  // namespace imupos::headset
