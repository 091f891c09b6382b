#include "headset/pacer.hpp"

#include <algorithm>
#include <thread>

#include "imupos/core/conventions.hpp"

namespace imupos::headset {

void Pacer::WaitFor(std::int64_t t_ns) {
  if (t_ns == INT64_MIN) return;
  if (!have_t0_) {
    have_t0_ = true;
    t0_ns_ = t_ns;
  }
  sent_s_ = std::max(sent_s_, core::NsToS(t_ns - t0_ns_));
  if (speed_ > 0.0) {
    pace_s_ = std::max(pace_s_, sent_s_ / speed_);
    std::this_thread::sleep_until(start_ + std::chrono::duration<double>(pace_s_));
  }
}

}  // namespace imupos::headset
