#include "imupos/core/velocity_dedrift.hpp"

namespace imupos::core {

Eigen::Vector3d VelocityDriftPositionError(const Eigen::Vector3d& v_stop_nav_m_s, double motion_s,
                                           double since_stop_s) noexcept {
  return v_stop_nav_m_s * (0.5 * motion_s + since_stop_s);
}

}  // namespace imupos::core
