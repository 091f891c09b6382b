#include "imupos/core/gyro_calibration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace imupos::core {

GyroCalibration::GyroCalibration(double rate_error_fraction, double drift_prior_rad_s, bool learn)
    : learn_(learn) {
  // The prior: K's entries and d's components independent with zero mean, the sensor class's
  // bounds as one standard deviation (floored: a zero bound must not make it singular).
  // Each component of K w sums three entries times the rate's components: entries of standard
  // deviation fraction / sqrt(3) give |K w| about fraction |w|.
  const double k_sigma = std::max(rate_error_fraction, 1e-6) / std::sqrt(3.0);
  const double d_sigma = std::max(drift_prior_rad_s, 1e-9);
  prior_information_.setZero();
  for (int i = 0; i < 9; ++i) prior_information_(i, i) = 1.0 / (k_sigma * k_sigma);
  for (int i = 9; i < kParameters; ++i) prior_information_(i, i) = 1.0 / (d_sigma * d_sigma);
  Reset();
}

void GyroCalibration::Reset() noexcept {
  Levelled();
  rest_integral_.setZero();
  rest_unlevelled_s_ = 0.0;
  information_ = prior_information_;
  information_vector_.setZero();
  estimate_.setZero();
  k_.setZero();
  drift_correction_.setZero();
  learned_ = false;
  rests_ = 0;
}

void GyroCalibration::Unlevelled(const Eigen::Vector3d& w_body_rad_s,
                                 const Eigen::Quaterniond& q_nav_body, double dt_s) noexcept {
  // The horizontal rows of R_nav_body, each entry times the rate: 18 products a step.
  const Eigen::Matrix3d r = q_nav_body.toRotationMatrix();
  const Eigen::RowVector3d wd = (w_body_rad_s * dt_s).transpose();
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) rotation_rate_integral_.block<1, 3>(i, 3 * j) += r(i, j) * wd;
  }
  unlevelled_s_ += dt_s;
}

GyroCalibration::Rows GyroCalibration::Observation() const noexcept {
  Rows h;
  h.leftCols<9>() = rest_integral_;
  h.rightCols<2>() = rest_unlevelled_s_ * Eigen::Matrix2d::Identity();
  return h;
}

void GyroCalibration::Learn(const Eigen::Vector3d& tilt_correction_nav_rad,
                            const Eigen::Vector3d& drift_removed_nav_rad_s) noexcept {
  if (!learn_ || rest_unlevelled_s_ < kMinMotionS) return;
  const Rows h = Observation();
  // The tilt the motion would have left without the correction in use during it: the residual
  // (the levelling correction undoes it, hence the sign) plus what the estimate removed.
  const Eigen::Vector2d observed = -tilt_correction_nav_rad.head<2>() +
                                   h.leftCols<9>() * estimate_.head<9>() -
                                   rest_unlevelled_s_ * drift_removed_nav_rad_s.head<2>();
  constexpr double kWeight = 1.0 / (kModelErrorRad * kModelErrorRad);
  information_ += kWeight * h.transpose() * h;
  information_vector_ += kWeight * h.transpose() * observed;
  estimate_ = information_.ldlt().solve(information_vector_);
  if (!estimate_.allFinite()) {
    Reset();
    return;
  }
  for (int j = 0; j < 3; ++j) k_.row(j) = estimate_.segment<3>(3 * j).transpose();
  drift_correction_ = Eigen::Vector3d(-estimate_(9), -estimate_(10), 0.0);
  learned_ = true;
  ++rests_;
}

}  // namespace imupos::core
