#include "imupos/core/mount.hpp"

#include "imupos/core/attitude.hpp"

namespace imupos::core {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

}  // namespace

Mount::Mount(const MountConfig& c)
    : identity_(c.roll_deg == 0.0 && c.pitch_deg == 0.0 && c.yaw_deg == 0.0 && c.lever_x_m == 0.0 &&
                c.lever_y_m == 0.0 && c.lever_z_m == 0.0),
      q_imu_body_(Eigen::AngleAxisd(c.yaw_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(c.pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(c.roll_deg * kRadPerDeg, Eigen::Vector3d::UnitX())),
      lever_imu_m_(c.lever_x_m, c.lever_y_m, c.lever_z_m) {}

void Mount::Apply(PoseEstimate* pose) const noexcept {
  if (identity_) return;
  const Eigen::Matrix3d r_nav_imu = pose->q_nav_body.toRotationMatrix();
  pose->p_nav_m += r_nav_imu * lever_imu_m_;
  pose->v_nav_m_s += r_nav_imu * pose->w_body_rad_s.cross(lever_imu_m_);
  pose->w_body_rad_s = q_imu_body_.conjugate() * pose->w_body_rad_s;
  pose->q_nav_body = RenormalizedNearUnit(pose->q_nav_body * q_imu_body_);
  if (pose->valid) {
    // An attitude error e moves the body's origin by e x (R lever): on each axis at most
    // |lever| times the other two axes' errors.
    const Eigen::Vector3d& a = pose->covariance.att_var_nav_rad2;
    const double l2 = lever_imu_m_.squaredNorm();
    pose->covariance.p_var_nav_m2 +=
        l2 * Eigen::Vector3d(a.y() + a.z(), a.x() + a.z(), a.x() + a.y());
  }
}

}  // namespace imupos::core
