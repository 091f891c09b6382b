// The velocity de-drift at a stop (integration.dedrift_at_stop). When a motion ends in rest the
// velocity error at that moment is known: the true velocity is zero. If it grew linearly from
// zero at the onset and has stayed since the stop, the position error it caused can be removed
// at once, causally, when the stop is detected (x-io Gait-Tracking, OpenShoe smoothing).
#pragma once

#include <Eigen/Core>

namespace imupos::core {

// The position error of a velocity error v_stop that grew linearly over motion_s and then held
// for since_stop_s: v_stop * (motion_s / 2 + since_stop_s).
Eigen::Vector3d VelocityDriftPositionError(const Eigen::Vector3d& v_stop_nav_m_s, double motion_s,
                                           double since_stop_s) noexcept;

}  // namespace imupos::core
