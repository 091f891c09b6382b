// A naive strapdown baseline for the accuracy report: what double integration gives without any
// of the estimator's stillness handling. Aligns roll and pitch from the mean specific force over
// the first align_s (|g| measured from it, heading defined by body x as in the nav frame of
// conventions.hpp), takes the gyro bias as the mean rate over the same window, then propagates a
// quaternion, removes the measured gravity and integrates twice. No stillness test, no
// zero-velocity update, no bias re-estimation.
//
// For a short-horizon metric that starts at each motion onset, a baseline that has drifted for
// minutes is not a fair comparison: restarts (given times, e.g. the ground truth's motion onsets)
// start the same naive strapdown again from the rest just before them.
#pragma once

#include <vector>

#include "imupos/core/types.hpp"
#include "imupos/csv/csv.hpp"

namespace imupos::eval {

struct NaiveOptions {
  double align_s = 1.0;  // window of the (re-)alignment, s
  // At each time: velocity set to zero and, when realign_at_restarts, roll/pitch, |g| and the gyro
  // bias taken again from the align_s of samples before it (the heading is kept). Sorted.
  std::vector<double> restart_times_s;
  bool realign_at_restarts = true;
};

// One row per usable sample (finite, time increasing); rows carry still = false. Empty when no
// sample is usable.
std::vector<csv::TrajRow> NaiveStrapdown(const std::vector<core::ImuSample>& samples,
                                         const NaiveOptions& options = {});

}  // namespace imupos::eval
