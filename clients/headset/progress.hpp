// imupos-headset's progress on stderr: a bar redrawn in place on a terminal, else a plain line
// now and then.
#pragma once

#include <cstddef>
#include <cstdint>

namespace imupos::headset {

class Progress {
 public:
  // total: readings to send over all devices; span_s: the device time they cover.
  Progress(std::size_t total, double span_s);

  // done readings of total, sent_s of device time, samples written, after elapsed_s; shown when
  // its period has passed, or when final.
  void Update(std::size_t done, double sent_s, std::uint64_t samples, double elapsed_s, bool final);

 private:
  std::size_t total_;
  double span_s_;
  bool tty_;
  double last_s_ = -1e9;
};

}  // namespace imupos::headset
