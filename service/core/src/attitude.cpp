#include "imupos/core/attitude.hpp"

#include <cmath>

namespace imupos::core {

Eigen::Quaterniond RotationVectorToQuaternion(const Eigen::Vector3d& r) noexcept {
  // h = angle / 2. Below h = 0.05 (an angle of 0.1 rad: 100 rad/s over a 1 kHz step) the series
  // of cos h and of sin h / h to h^8 are exact to double precision (the first term left out,
  // h^10 / 10!, is below 3e-20), and need neither the square root nor sin and cos.
  const double h2 = 0.25 * r.squaredNorm();
  if (h2 < 0.0025) {
    // Products with the constants' reciprocals (folded at compile time), not divisions.
    const double c =
        1.0 - h2 * (1.0 / 2) *
                  (1.0 - h2 * (1.0 / 12) * (1.0 - h2 * (1.0 / 30) * (1.0 - h2 * (1.0 / 56))));
    const double sinc =
        1.0 - h2 * (1.0 / 6) *
                  (1.0 - h2 * (1.0 / 20) * (1.0 - h2 * (1.0 / 42) * (1.0 - h2 * (1.0 / 72))));
    const double k = 0.5 * sinc;  // sin(h) / angle
    return Eigen::Quaterniond(c, k * r.x(), k * r.y(), k * r.z());
  }
  const double angle = r.norm();
  const double half = 0.5 * angle;
  const Eigen::Vector3d axis_sin = r * (std::sin(half) / angle);
  return Eigen::Quaterniond(std::cos(half), axis_sin.x(), axis_sin.y(), axis_sin.z());
}

Eigen::Quaterniond PropagateBodyRate(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                     double dt_s) noexcept {
  return (q * RotationVectorToQuaternion(w * dt_s)).normalized();
}

Eigen::Quaterniond LevelFromGravity(const Eigen::Vector3d& f_body) noexcept {
  const Eigen::Vector3d up = f_body.normalized();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX() - up.x() * up;
  if (x.norm() < 1e-3) x = Eigen::Vector3d::UnitY() - up.y() * up;
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Matrix3d r_nav_body;  // rows: nav axes expressed in body
  r_nav_body.row(0) = x.transpose();
  r_nav_body.row(1) = y.transpose();
  r_nav_body.row(2) = up.transpose();
  return Eigen::Quaterniond(r_nav_body).normalized();
}

Eigen::Vector3d TiltError(const Eigen::Quaterniond& q_nav_body,
                          const Eigen::Vector3d& f_body) noexcept {
  const Eigen::Vector3d up_nav = (q_nav_body * f_body).normalized();
  const Eigen::Vector3d axis = up_nav.cross(Eigen::Vector3d::UnitZ());
  const double s = axis.norm();
  if (s < 1e-15) return Eigen::Vector3d::Zero();
  const double angle = std::atan2(s, up_nav.z());
  return axis * (angle / s);
}

}  // namespace imupos::core
