// Quaternion and vector operations written out term by term, so that their rounding does not
// depend on how Eigen vectorises a product on a given platform. Internal to imupos_sim.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "imupos/sim/det_math.hpp"

namespace imupos::sim::geom {

inline double Dot(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return a.x() * b.x() + a.y() * b.y() + a.z() * b.z();
}

inline double Norm(const Eigen::Vector3d& a) { return std::sqrt(Dot(a, a)); }

inline Eigen::Vector3d Cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return {a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
          a.x() * b.y() - a.y() * b.x()};
}

// Hamilton product a * b.
inline Eigen::Quaterniond Mul(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::Quaterniond(a.w() * b.w() - a.x() * b.x() - a.y() * b.y() - a.z() * b.z(),
                            a.w() * b.x() + a.x() * b.w() + a.y() * b.z() - a.z() * b.y(),
                            a.w() * b.y() - a.x() * b.z() + a.y() * b.w() + a.z() * b.x(),
                            a.w() * b.z() + a.x() * b.y() - a.y() * b.x() + a.z() * b.w());
}

// Rotation by angle_rad about a unit axis.
inline Eigen::Quaterniond FromAxisAngle(const Eigen::Vector3d& unit_axis, double angle_rad) {
  double s = 0.0;
  double c = 0.0;
  detmath::SinCos(0.5 * angle_rad, &s, &c);
  return Eigen::Quaterniond(c, s * unit_axis.x(), s * unit_axis.y(), s * unit_axis.z());
}

// The rotation matrix of a unit quaternion (v_nav = R v_body for q_nav_body).
inline Eigen::Matrix3d ToMatrix(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  Eigen::Matrix3d r;
  r(0, 0) = 1.0 - 2.0 * (y * y + z * z);
  r(0, 1) = 2.0 * (x * y - w * z);
  r(0, 2) = 2.0 * (x * z + w * y);
  r(1, 0) = 2.0 * (x * y + w * z);
  r(1, 1) = 1.0 - 2.0 * (x * x + z * z);
  r(1, 2) = 2.0 * (y * z - w * x);
  r(2, 0) = 2.0 * (x * z - w * y);
  r(2, 1) = 2.0 * (y * z + w * x);
  r(2, 2) = 1.0 - 2.0 * (x * x + y * y);
  return r;
}

// m * v, summed left to right.
inline Eigen::Vector3d MulMatVec(const Eigen::Matrix3d& m, const Eigen::Vector3d& v) {
  return {m(0, 0) * v.x() + m(0, 1) * v.y() + m(0, 2) * v.z(),
          m(1, 0) * v.x() + m(1, 1) * v.y() + m(1, 2) * v.z(),
          m(2, 0) * v.x() + m(2, 1) * v.y() + m(2, 2) * v.z()};
}

// m^T * v, summed left to right.
inline Eigen::Vector3d MulMatTVec(const Eigen::Matrix3d& m, const Eigen::Vector3d& v) {
  return {m(0, 0) * v.x() + m(1, 0) * v.y() + m(2, 0) * v.z(),
          m(0, 1) * v.x() + m(1, 1) * v.y() + m(2, 1) * v.z(),
          m(0, 2) * v.x() + m(1, 2) * v.y() + m(2, 2) * v.z()};
}

}  // namespace imupos::sim::geom
