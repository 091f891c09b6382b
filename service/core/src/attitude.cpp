#include "imupos/core/attitude.hpp"

#include <algorithm>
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

double AngleOverSine(double s_squared, double c) noexcept {
  // atan(x) / x = 1 - x^2/3 + x^4/5 - ...: below x^2 = 0.0025 the terms to x^12 leave out less
  // than x^14 / 15 < 5e-20, relatively.
  if (c > 0.0 && s_squared < 0.0025 * c * c) {
    const double inv_c = 1.0 / c;
    const double x2 = s_squared * inv_c * inv_c;
    const double atan_over_x =
        1.0 -
        x2 * ((1.0 / 3) -
              x2 * ((1.0 / 5) -
                    x2 * ((1.0 / 7) - x2 * ((1.0 / 9) - x2 * ((1.0 / 11) - x2 * (1.0 / 13))))));
    return atan_over_x * inv_c;  // atan(s / c) / s = (atan(x) / x) / c
  }
  const double s = std::sqrt(s_squared);
  return std::atan2(s, c) / s;
}

Eigen::Quaterniond RenormalizedNearUnit(const Eigen::Quaterniond& q) noexcept {
  // |q|^2 = 1 + d: 1 / |q| = 1 - d/2 + 3 d^2/8 - ..., and 3 d^2 / 8 < 4e-17 for |d| < 1e-8
  // (a product of two unit quaternions is off by a few 1e-16).
  const double d = q.squaredNorm() - 1.0;
  if (std::abs(d) < 1e-8) return Eigen::Quaterniond(q.coeffs() * (1.0 - 0.5 * d));
  return q.normalized();
}

double HalfChordToAngle(double x) noexcept {
  // asin(x) / x = 1 + x^2/6 + 3 x^4/40 + 5 x^6/112 + 35 x^8/1152 + 63 x^10/2816 + ...: below
  // x^2 = 0.0025 the terms to x^12 leave out less than 0.014 x^14 < 1e-20, relatively.
  if (x < 0.05) {
    const double x2 = x * x;
    const double asin_over_x =
        1.0 + x2 * ((1.0 / 6) +
                    x2 * ((3.0 / 40) +
                          x2 * ((5.0 / 112) + x2 * ((35.0 / 1152) +
                                                    x2 * ((63.0 / 2816) + x2 * (231.0 / 13312))))));
    return 2.0 * x * asin_over_x;
  }
  return 2.0 * std::asin(std::min(x, 1.0));
}

Eigen::Quaterniond PropagateBodyRate(const Eigen::Quaterniond& q, const Eigen::Vector3d& w,
                                     double dt_s) noexcept {
  return RenormalizedNearUnit(q * RotationVectorToQuaternion(w * dt_s));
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
  // The force in nav, unnormalised: its cross and dot products with nav z are |f| sin and
  // |f| cos of the tilt, and their ratio is all the angle needs.
  const Eigen::Vector3d f_nav = q_nav_body * f_body;
  const Eigen::Vector3d axis(f_nav.y(), -f_nav.x(), 0.0);  // f_nav x nav z
  const double s_squared = axis.squaredNorm();
  if (!(s_squared > 1e-30 * f_nav.squaredNorm())) return Eigen::Vector3d::Zero();
  return axis * AngleOverSine(s_squared, f_nav.z());
}

}  // namespace imupos::core
