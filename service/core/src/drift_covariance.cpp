#include "imupos/core/drift_covariance.hpp"

#include <algorithm>
#include <cmath>

#include "imupos/core/attitude.hpp"

namespace imupos::core {
namespace {

// Floors, so that a client's filter always gets a positive-definite matrix: a slow creep the
// stillness test cannot see (1 mm/s), and 1 um.
constexpr double kVelocityFloorVar = 1e-3 * 1e-3;
constexpr double kPositionFloorVar = 1e-6 * 1e-6;

double Sq(double x) { return x * x; }

}  // namespace

DriftCovariance::DriftCovariance(const UncertaintyConfig& uncertainty,
                                 double gyro_rate_error_fraction, double unseen_accel_m_s2,
                                 double lag_s)
    : config_(uncertainty),
      gyro_scale_(gyro_rate_error_fraction),
      // A motion starting under the test's nose: a force up to its limit for its lag.
      rest_p_var_(std::max(Sq(0.5 * unseen_accel_m_s2 * lag_s * lag_s), kPositionFloorVar)),
      rest_v_var_(std::max(Sq(unseen_accel_m_s2 * lag_s), kVelocityFloorVar)) {}

void DriftCovariance::Reset() noexcept {
  const double p = rest_p_var_, v = rest_v_var_;
  *this = DriftCovariance(config_, gyro_scale_, 0.0, 0.0);
  rest_p_var_ = p;
  rest_v_var_ = v;
}

void DriftCovariance::Align(bool first, double accel_noise_m_s2, double gyro_noise_rad_s,
                            double gravity_m_s2, double rest_samples, double gyro_bias_sigma_rad_s,
                            const Eigen::Quaterniond& q_nav_body) noexcept {
  if (first || !aligned_) {
    p_base_.setZero();
    heading_base_ = 0.0;
    white_heading_ = 0.0;
  } else {
    // After a gap or a resume the heading and the position are kept, with what they carried
    // (a motion cut short was folded in by Stop()).
    heading_base_ = HeadingVar();
    white_heading_ = 0.0;
  }
  aligned_ = true;
  accel_noise_ = accel_noise_m_s2;
  gyro_noise_ = gyro_noise_rad_s;
  gravity_ = gravity_m_s2 > 0.0 ? gravity_m_s2 : 9.80665;
  const double n = std::max(rest_samples, 1.0);
  bias_sigma_ = gyro_bias_sigma_rad_s;
  offset_sigma_ = accel_noise_ / std::sqrt(n);
  level_var_ = Sq(offset_sigma_ / gravity_);
  white_h_.setZero();
  white_h_(2, 2) = level_var_;
  white_z_.setZero();
  bias_heading_ = 0.0;
  turned_heading_ = 0.0;
  chord_bias_ = 0.0;
  q_bias_ = q_nav_body;
  q_offset_ = q_nav_body;
  Levelled(q_nav_body);
  StartMotion();
  moving_ = false;
}

void DriftCovariance::NewBias(double gyro_bias_sigma_rad_s, double rest_samples,
                              const Eigen::Quaterniond& q_nav_body) noexcept {
  heading_base_ += Sq(bias_sigma_ * bias_heading_) + Sq(gyro_scale_ * turned_heading_);
  bias_heading_ = 0.0;
  turned_heading_ = 0.0;
  q_bias_ = q_nav_body;
  bias_sigma_ = gyro_bias_sigma_rad_s;
  if (rest_samples > 0.0) {  // the rest's force offset was taken too, at this attitude
    chord_bias_ = 0.0;
    q_offset_ = q_nav_body;
    offset_sigma_ = accel_noise_ / std::sqrt(rest_samples);
  }
}

void DriftCovariance::Levelled(const Eigen::Quaterniond& q_nav_body, double gain) noexcept {
  // What is left of the tilt's error (all its parts, now one constant) and the level's part.
  const double left = Sq(1.0 - gain) * (white_h_(2, 2) + Sq(bias_sigma_ * bias_tilt_.angle) +
                                        Sq(gyro_scale_ * turned_tilt_));
  white_h_.row(2).setZero();
  white_h_.col(2).setZero();
  white_h_(2, 2) = left + Sq(gain) * level_var_;
  bias_tilt_ = Reach{};
  scale_tilt_ = Reach{};
  q_levelled_ = q_nav_body;
  turned_tilt_ = 0.0;
}

void DriftCovariance::Turned(const Eigen::Quaterniond& q) noexcept {
  // |vec| of the relative rotation is sin(angle / 2): the chord is twice it.
  turned_tilt_ = HalfChordToAngle((q * q_levelled_.conjugate()).vec().norm());
  turned_heading_ = HalfChordToAngle((q * q_bias_.conjugate()).vec().norm());
  chord_bias_ = 2.0 * std::min((q * q_offset_.conjugate()).vec().norm(), 1.0);
}

void DriftCovariance::StartMotion() noexcept {
  moving_ = true;
  heading_at_start_ = HeadingVar();
  tilt_at_start_ = TiltVar();
  leak_v_ = leak_p_ = 0.0;
  offset_v_ = offset_p_ = 0.0;
  v_nav_m_s_.setZero();
  displacement_nav_m_.setZero();
  bias_tilt_.v = bias_tilt_.p = 0.0;
  scale_tilt_.v = scale_tilt_.p = 0.0;
}

void DriftCovariance::Moving(double dt_s, const Eigen::Quaterniond& q_nav_body,
                             const Eigen::Vector3d& v_nav_m_s,
                             const Eigen::Vector3d& displacement_nav_m) noexcept {
  const double dt = dt_s;
  const double g = gravity_;
  const double ga = Sq(gyro_noise_ * dt);
  const double aa = Sq(accel_noise_ * dt);
  // White noise, horizontal chain p' = v, v' = g tilt, tilt' = noise: P = A P A^T + Q with
  // A = I + dt E01 + g dt E12, written out (A is sparse; this runs on every moving sample).
  Eigen::Matrix3d& m = white_h_;
  const double gdt = g * dt;
  // A P: row 0 += dt row 1 (the old row 1: row 0 goes first), row 1 += g dt row 2.
  for (int c = 0; c < 3; ++c) {
    m(0, c) += dt * m(1, c);
    m(1, c) += gdt * m(2, c);
  }
  // (A P) A^T: the same on the columns.
  for (int r = 0; r < 3; ++r) {
    m(r, 0) += dt * m(r, 1);
    m(r, 1) += gdt * m(r, 2);
  }
  m(1, 1) += aa;
  m(2, 2) += ga;
  // Vertical chain p' = v, v' = noise.
  white_z_(0, 0) += dt * (2.0 * white_z_(0, 1) + dt * white_z_(1, 1));
  white_z_(0, 1) += dt * white_z_(1, 1);
  white_z_(1, 0) = white_z_(0, 1);
  white_z_(1, 1) += aa;
  white_heading_ += ga;

  Turned(q_nav_body);
  bias_tilt_.angle += dt;
  bias_heading_ += dt;
  // Random constants: position first (it integrates the velocity before this step's change).
  bias_tilt_.p += bias_tilt_.v * dt;
  bias_tilt_.v += g * bias_tilt_.angle * dt;
  scale_tilt_.p += scale_tilt_.v * dt;
  scale_tilt_.v += g * turned_tilt_ * dt;
  // The accelerometer's bias, fixed in body axes, was taken into the reference force at the last
  // bias (and, horizontally, into the tilt at levelling, which a short rest does only in part):
  // it leaks by the chord of the rotation since.
  leak_p_ += leak_v_ * dt;
  leak_v_ += chord_bias_ * dt;
  offset_p_ += offset_v_ * dt;
  offset_v_ += dt;
  v_nav_m_s_ = v_nav_m_s;
  displacement_nav_m_ = displacement_nav_m;
}

void DriftCovariance::Still(double dt_s, const Eigen::Quaterniond& q_nav_body) noexcept {
  const double ga = Sq(gyro_noise_ * dt_s);
  white_h_(2, 2) += ga;
  white_heading_ += ga;
  bias_tilt_.angle += dt_s;
  bias_heading_ += dt_s;
  Turned(q_nav_body);
}

void DriftCovariance::Stop() noexcept {
  if (moving_) p_base_ += MotionP();
  const double tilt = white_h_(2, 2);
  white_h_.setZero();
  white_h_(2, 2) = tilt;
  white_z_.setZero();
  StartMotion();
  moving_ = false;
}

double DriftCovariance::LeakVar() const noexcept {
  // The bias, and the scale error on gravity as it moves to other body axes.
  return Sq(config_.horizontal_accel_bias_m_s2) + Sq(config_.accel_scale_error * gravity_);
}

Eigen::Vector3d DriftCovariance::FixedErrorsVar(const Eigen::Vector3d& u) const noexcept {
  // A small rotation error r turns u by r x u; the scale error stretches each axis.
  const double t = tilt_at_start_, h = heading_at_start_;
  const double x2 = Sq(u.x()), y2 = Sq(u.y()), z2 = Sq(u.z());
  const double scale = Sq(config_.accel_scale_error) * (x2 + y2 + z2);
  return Eigen::Vector3d(t * z2 + h * y2, h * x2 + t * z2, t * (x2 + y2)).array() + scale;
}

Eigen::Vector3d DriftCovariance::MotionP() const noexcept {
  const double h =
      white_h_(0, 0) + Sq(bias_sigma_ * bias_tilt_.p) + Sq(gyro_scale_ * scale_tilt_.p);
  // rest_p_var_: what the stillness test could not see at the start (re-integrated, mostly).
  const double common = LeakVar() * Sq(leak_p_) + Sq(offset_sigma_ * offset_p_) + rest_p_var_;
  return Eigen::Vector3d(h, h, white_z_(0, 0)).array() + common +
         FixedErrorsVar(displacement_nav_m_).array();
}

Eigen::Vector3d DriftCovariance::MotionV() const noexcept {
  const double h =
      white_h_(1, 1) + Sq(bias_sigma_ * bias_tilt_.v) + Sq(gyro_scale_ * scale_tilt_.v);
  // Not rest_v_var_: the restart before the test's lag re-integrates the start it could not see,
  // and what it leaves of the velocity is below that bound (measured: docs/estimator.md).
  const double common = LeakVar() * Sq(leak_v_) + Sq(offset_sigma_ * offset_v_);
  return Eigen::Vector3d(h, h, white_z_(1, 1)).array() + common +
         FixedErrorsVar(v_nav_m_s_).array();
}

double DriftCovariance::TiltVar() const noexcept {
  // The absolute tilt: at rest a horizontal accelerometer bias, and the accelerometer's axis
  // misalignment, cannot be told from a tilt.
  return Sq(config_.horizontal_accel_bias_m_s2 / gravity_) + Sq(config_.accel_scale_error) +
         white_h_(2, 2) + Sq(bias_sigma_ * bias_tilt_.angle) + Sq(gyro_scale_ * turned_tilt_);
}

double DriftCovariance::HeadingVar() const noexcept {
  return heading_base_ + white_heading_ + Sq(bias_sigma_ * bias_heading_) +
         Sq(gyro_scale_ * turned_heading_);
}

PoseCovariance DriftCovariance::Get(bool moving) const noexcept {
  PoseCovariance c;
  if (!aligned_) return c;
  if (moving && moving_) {
    c.p_var_nav_m2 = (p_base_ + MotionP()).cwiseMax(kPositionFloorVar);
    c.v_var_nav_m2_s2 = MotionV().cwiseMax(kVelocityFloorVar);
  } else {
    c.p_var_nav_m2 = p_base_.array() + rest_p_var_;
    c.v_var_nav_m2_s2.setConstant(rest_v_var_);
  }
  const double tilt = TiltVar();
  c.att_var_nav_rad2 = Eigen::Vector3d(tilt, tilt, HeadingVar());
  return c;
}

}  // namespace imupos::core
