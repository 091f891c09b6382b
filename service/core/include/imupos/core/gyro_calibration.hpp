// GyroCalibration: what the rests after motions say about the gyro, learned and removed in later
// motions (attitude.learn_motion_tilt_drift with attitude.motion_tilt_model: gyro_errors).
//
// A gyro's tilt drift over a hand-held motion is mostly not a rate error at no rate: on BROAD's
// trials it is 0.05-0.3 % of the angle turned through (1-20 degrees after 20-37 s motions that
// turned through 600-12 000 degrees), the signature of scale-factor and axis-misalignment error.
// Both are modelled: the measured rate is (I + K) times the true one, and the gyro attitude
// also drifts at a constant nav rate d (what a bias error, Earth rate or a slow temperature
// change leave). To first order a motion's tilt error is
//     phi = A vec(K) + T d,    A[i][3j + k] = integral of R_nav_body[i][j] w_k dt,
// over the time T since the attitude was last levelled, of which the rest after the motion
// measures the horizontal part (the yaw is no tilt). Each rest adds those two equations to a
// least-squares estimate of the 11 parameters whose prior is the sensor class's bounds: K's
// entries within attitude.gyro_rate_error_fraction / sqrt(3) each (so that |K w| is about that
// fraction of |w|), d within attitude.tilt_drift_prior_rad_s.
// A motion that turned one way teaches the entries it excited; one that did not turn teaches d.
// Evidence that contradicts the model (a tilt beyond the budget, Levelling) drops all of it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace imupos::core {

class GyroCalibration {
 public:
  static constexpr int kParameters = 11;  // K row-major (9), then d_x, d_y
  // Motions shorter than this say too little to learn from (Levelling's own limit).
  static constexpr double kMinMotionS = 0.5;
  // One standard deviation of what the first-order model leaves of a motion's tilt: lever arms,
  // g-sensitivity, nonlinear scale, the second-order terms. It weighs each rest against the prior.
  static constexpr double kModelErrorRad = 0.01745329251994330;  // 1 degree

  // rate_error_fraction: attitude.gyro_rate_error_fraction (|K w| within it of |w|: each of K's
  // nine entries has a third of its square as variance); drift_prior_rad_s:
  // attitude.tilt_drift_prior_rad_s; learn: whether anything is learned.
  GyroCalibration(double rate_error_fraction, double drift_prior_rad_s, bool learn);

  // Nothing learned.
  void Reset() noexcept;
  // The attitude was levelled: the motion's integrals start over.
  void Levelled() noexcept {
    rotation_rate_integral_.setZero();
    unlevelled_s_ = 0.0;
  }
  // dt_s more of gyro-only attitude: the rate turned by (bias removed, before this correction)
  // and the attitude after the step.
  void Unlevelled(const Eigen::Vector3d& w_body_rad_s, const Eigen::Quaterniond& q_nav_body,
                  double dt_s) noexcept;
  // A stop: the integrals of the motion before it are kept for the comparison at its rest.
  void EnterRest() noexcept {
    rest_integral_ = rotation_rate_integral_;
    rest_unlevelled_s_ = unlevelled_s_;
  }
  // The rest's tilt correction (nav, the rotation that levels the stop's attitude; z ignored).
  // drift_removed_nav_rad_s: the nav rotation rate the motion's steps added besides K (the
  // learned drift of Levelling), so that the estimate sees the tilt the gyro itself left.
  void Learn(const Eigen::Vector3d& tilt_correction_nav_rad,
             const Eigen::Vector3d& drift_removed_nav_rad_s) noexcept;
  // Evidence against the model: what was learned is dropped.
  void Forget() noexcept { Reset(); }

  // What a moving step subtracts from the bias-corrected rate, and the nav rotation rate it adds
  // to the attitude (both zero until something is learned).
  const Eigen::Matrix3d& rate_error() const noexcept { return k_; }
  const Eigen::Vector3d& drift_correction_nav_rad_s() const noexcept { return drift_correction_; }
  bool learned() const noexcept { return learned_; }
  // Whether it learns at all (attitude.learn_motion_tilt_drift with motion_tilt_model
  // gyro_errors): when not, nothing need be accumulated.
  bool active() const noexcept { return learn_; }
  std::uint64_t rests_learned_from() const noexcept { return rests_; }

 private:
  using Rows = Eigen::Matrix<double, 2, kParameters>;
  // The two observed rows [A | T I] of the rest's integrals.
  Rows Observation() const noexcept;

  bool learn_;
  Eigen::Matrix<double, 2, 9> rotation_rate_integral_ = Eigen::Matrix<double, 2, 9>::Zero();
  double unlevelled_s_ = 0.0;
  Eigen::Matrix<double, 2, 9> rest_integral_ = Eigen::Matrix<double, 2, 9>::Zero();
  double rest_unlevelled_s_ = 0.0;
  Eigen::Matrix<double, kParameters, kParameters> prior_information_;
  Eigen::Matrix<double, kParameters, kParameters> information_;
  Eigen::Matrix<double, kParameters, 1> information_vector_;
  Eigen::Matrix<double, kParameters, 1> estimate_;
  Eigen::Matrix3d k_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d drift_correction_ = Eigen::Vector3d::Zero();
  bool learned_ = false;
  std::uint64_t rests_ = 0;
};

}  // namespace imupos::core
