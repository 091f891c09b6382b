// Attitude helpers: quaternion propagation and levelling from gravity. Pure functions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imupos::core {

// exp of a rotation vector (rad) as a unit quaternion; exact for any angle.
Eigen::Quaterniond RotationVectorToQuaternion(const Eigen::Vector3d& rotation_rad) noexcept;

// The angle whose sine and cosine are proportional to s >= 0 and c, over s: atan2(s, c) / s,
// given s^2 (and 1 / c at s = 0). It scales a cross product of two vectors of the same length
// (|cross|^2 = s^2, dot = c) into the rotation vector between them. Small angles (s / c < 0.05)
// take a series exact to double precision, with neither atan2 nor the square root.
double AngleOverSine(double s_squared, double c) noexcept;

// q / |q|. Near unit length (|q|^2 within 1e-8 of 1: a product of unit quaternions) by one
// Newton step of 1 / sqrt, exact to double precision there, without the square root and the
// division; farther from it, by them.
Eigen::Quaterniond RenormalizedNearUnit(const Eigen::Quaterniond& q) noexcept;

// 2 asin(min(x, 1)) for x >= 0: the angle of a rotation whose quaternion's vector part has norm
// x. Small x (< 0.05) take a series exact to double precision, without asin.
double HalfChordToAngle(double x) noexcept;

// Propagates q_nav_body by a body rate held over dt: q * exp(w dt).
Eigen::Quaterniond PropagateBodyRate(const Eigen::Quaterniond& q_nav_body,
                                     const Eigen::Vector3d& gyro_rad_s, double dt_s) noexcept;

// The attitude at rest from the measured specific force (body): nav z along it, nav x the
// horizontal projection of body x (yaw 0). Falls back to body y when body x is near vertical.
Eigen::Quaterniond LevelFromGravity(const Eigen::Vector3d& specific_force_body) noexcept;

// The small nav-frame rotation vector that turns the measured up direction
// (q_nav_body * f_body) onto nav z: the tilt error of q_nav_body (horizontal, rad).
Eigen::Vector3d TiltError(const Eigen::Quaterniond& q_nav_body,
                          const Eigen::Vector3d& specific_force_body) noexcept;

}  // namespace imupos::core
