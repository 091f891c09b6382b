// The velocity de-drift at a stop (integration.dedrift_at_stop). When a motion ends in rest the
// velocity error at that moment is known: the true velocity is zero. If it grew linearly from
// zero where the integration restarted, the position error it caused can be removed at once,
// causally, when the stop is detected (x-io Gait-Tracking, OpenShoe smoothing).
#pragma once

#include <Eigen/Core>

namespace imupos::core {

// The position error of a velocity error v_stop that grew linearly over the span_s from the
// integration's restart to the moment the stop is detected: v_stop * span_s / 2.
//
// Where in that span the motion ended is not known to better than the stillness test's lag and
// dwell: its window still holds the end of the motion (a hand's last deceleration, a foot's heel
// strike) until it says rest, so the error may still grow there. Holding the error constant from
// one lag before the first rest claim (v_stop * (T_motion / 2 + T_since_stop), the earlier model)
// removed too much: on the PyShoe walks the median error was 0.132 m, against 0.091 m with the
// ramp over the whole span (docs/accuracy.md).
Eigen::Vector3d VelocityDriftPositionError(const Eigen::Vector3d& v_stop_nav_m_s,
                                           double span_s) noexcept;

}  // namespace imupos::core
