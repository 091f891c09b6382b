#include "imupos/core/velocity_dedrift.hpp"

namespace imupos::core {

Eigen::Vector3d VelocityDriftPositionError(const Eigen::Vector3d& v_stop_nav_m_s,
                                           double span_s) noexcept {
  return v_stop_nav_m_s * (0.5 * span_s);
}

}  // namespace imupos::core
