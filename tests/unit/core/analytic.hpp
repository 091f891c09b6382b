// Small analytic IMU inputs for unit tests (the full simulator lives in imupos::sim).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "imupos/core/types.hpp"

namespace imupos::test {

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;

struct Noise {
  double accel_sigma_m_s2 = 0.0;
  double gyro_sigma_rad_s = 0.0;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  std::uint32_t seed = 1;
};

// Minimum-jerk 1D move of `distance_m` over `duration_s`: acceleration at time t in [0, T].
inline double MinJerkAccel(double distance_m, double duration_s, double t) {
  const double s = t / duration_s;
  return distance_m / (duration_s * duration_s) * (60.0 * s - 180.0 * s * s + 120.0 * s * s * s);
}

// Level body (identity attitude): rest, a move along nav `dir` by distance, rest.
// Body rate is `gyro_body` throughout (zero for a pure translation).
inline std::vector<core::ImuSample> RestMoveRest(double rate_hz, double rest1_s, double move_s,
                                                 double rest2_s, const Eigen::Vector3d& move_m,
                                                 const Noise& noise) {
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<core::ImuSample> out;
  const double total_s = rest1_s + move_s + rest2_s;
  const auto n = static_cast<std::int64_t>(std::llround(total_s * rate_hz));
  const double dist = move_m.norm();
  const Eigen::Vector3d dir = dist > 0 ? Eigen::Vector3d(move_m / dist) : Eigen::Vector3d::Zero();
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    double a = 0.0;
    if (t > rest1_s && t < rest1_s + move_s) a = MinJerkAccel(dist, move_s, t - rest1_s);
    core::ImuSample s;
    s.t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    s.accel_m_s2 = a * dir + Eigen::Vector3d(0, 0, kG) + noise.accel_bias_m_s2;
    s.gyro_rad_s = noise.gyro_bias_rad_s;
    for (int i = 0; i < 3; ++i) {
      s.accel_m_s2[i] += noise.accel_sigma_m_s2 * n01(rng);
      s.gyro_rad_s[i] += noise.gyro_sigma_rad_s * n01(rng);
    }
    out.push_back(s);
  }
  return out;
}

// Rest, then a steady rotation about body z at `rate_rad_s` (level), for duration_s.
inline std::vector<core::ImuSample> RestThenSpin(double rate_hz, double rest_s, double spin_s,
                                                 double rate_rad_s, const Noise& noise) {
  std::mt19937 rng(noise.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<core::ImuSample> out;
  const auto n = static_cast<std::int64_t>(std::llround((rest_s + spin_s) * rate_hz));
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    core::ImuSample s;
    s.t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    s.accel_m_s2 = Eigen::Vector3d(0, 0, kG);
    s.gyro_rad_s = Eigen::Vector3d(0, 0, t > rest_s ? rate_rad_s : 0.0) + noise.gyro_bias_rad_s;
    for (int i = 0; i < 3; ++i) {
      s.accel_m_s2[i] += noise.accel_sigma_m_s2 * n01(rng);
      s.gyro_rad_s[i] += noise.gyro_sigma_rad_s * n01(rng);
    }
    out.push_back(s);
  }
  return out;
}

// Typical phone-grade noise at 400 Hz.
inline Noise MemsNoise(std::uint32_t seed = 1) {
  Noise n;
  n.accel_sigma_m_s2 = 0.02;
  n.gyro_sigma_rad_s = 0.003;
  n.gyro_bias_rad_s = Eigen::Vector3d(0.004, -0.006, 0.003);
  n.accel_bias_m_s2 = Eigen::Vector3d(0.03, -0.02, 0.05);
  n.seed = seed;
  return n;
}

}  // namespace imupos::test
