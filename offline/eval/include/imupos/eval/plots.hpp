// The accuracy plots of imupos-eval, as SVG text (see svg.hpp): trajectory against the reference,
// error against time, and the stillness timeline (detector statistic on a log scale, its
// threshold, the estimated and the reference still periods).
#pragma once

#include <string>
#include <vector>

#include "imupos/eval/metrics.hpp"

namespace imupos::eval {

// Top view (x-y) and side view (x-z); truth may be empty.
std::string TrajectoryPlot(const std::string& title, const Estimate& est,
                           const std::vector<csv::TrajRow>& truth);
// Position error per axis and attitude error against time (simulator truth).
std::string SimErrorPlot(const std::string& title, const Estimate& est,
                         const std::vector<csv::TrajRow>& truth);
// Statistic and threshold (log scale) with the estimated still state; reference_still (times and
// flags, may be empty) is shown as a second band.
std::string StillnessPlot(const std::string& title, const Estimate& est,
                          const std::vector<double>& reference_t_s,
                          const std::vector<bool>& reference_still);
// BROAD: for every onset, the ground-truth and the yaw-aligned estimated displacement over the
// first 5 s (top view), and the displacement error against time since onset plus the
// inclination error against time.
std::string BroadTrajectoryPlot(const std::string& title, const Estimate& est,
                                const std::vector<GroundTruthRow>& gt, const BroadMetrics& m);
std::string BroadErrorPlot(const std::string& title, const Estimate& est,
                           const std::vector<GroundTruthRow>& gt, const BroadMetrics& m);

}  // namespace imupos::eval
