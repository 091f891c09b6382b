// RestEstimates: what the rests give, and where each estimate came from. It holds the rest
// window, the noise and |g| of the first rest, and the biases in use (BiasEstimate), booked
// under one rule: every estimate gets a new sequence number, its window, sample count and
// spreads; one whose spread exceeds bias.max_spread_ratio x the first-rest noise is published
// as not accepted, with the reason, and not used.
//
// The estimates: at alignment, the first biases; once still for stillness.t_stop_max_s, the gyro
// bias (body) and the accelerometer bias in nav (the paper's zero bias: the rest force in nav
// less (0, 0, g)) from the rest's centre (bias.estimator), refreshed as the rest grows and taken a
// last time at the motion's onset from samples before it; and rest_compare_s into each rest,
// that rest's own vertical force, so that a pause shorter than t_stop_max_s does not start the
// next motion with the gravity of the last long rest.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "imupos/core/estimator_config.hpp"
#include "imupos/core/learned_state.hpp"
#include "imupos/core/rest_window.hpp"
#include "imupos/core/types.hpp"

namespace imupos::core {

// Measured at the first rest.
struct RestNoise {
  double accel_m_s2 = 0.0;    // per-axis standard deviation, pooled over the axes
  double gyro_rad_s = 0.0;    // likewise
  double gravity_m_s2 = 0.0;  // |g|
};

class RestEstimates {
 public:
  // lag_ns: the detector's lag, how far back of the newest sample every statistic is cut off.
  RestEstimates(const BiasConfig& bias, const StillnessConfig& stillness, std::int64_t lag_ns);

  // No estimate, no noise, no rest.
  void Reset() noexcept;
  // No rest (before alignment, after a gap): the window is emptied.
  void ForgetRest() noexcept;
  // A rest starts. has_estimate: its samples already gave one (the alignment rest).
  void BeginRest(bool has_estimate) noexcept;
  // A sample of the rest.
  void Add(const ImuSample& s) noexcept {
    window_.Push(s);
    ++pushes_since_estimate_;
  }
  void ClearWindow() noexcept { window_.Clear(); }
  const RestWindow& window() const noexcept { return window_; }
  // The window's statistics up to cutoff_ns; false with fewer than kMinRestSamples.
  bool Stats(std::int64_t cutoff_ns, RestStats* out) noexcept {
    return window_.Compute(cutoff_ns, kMinRestSamples, out);
  }

  // The first rest's noise and |g| (st: its statistics).
  void MeasureNoise(const RestStats& st) noexcept;
  // A longer rest measures the sensor noise again; |g| stays that of the alignment (the
  // accelerometer bias in use is relative to it).
  void RefineNoise(const RestStats& st) noexcept;
  const RestNoise& noise() const noexcept { return noise_; }

  // The alignment rest gives the first biases, with the attitude just aligned (always accepted:
  // its spread is the noise the others are judged by).
  void TakeAlignment(const RestStats& st, const Eigen::Quaterniond& q_nav_body) noexcept;
  // Whether a rest of rest_age_s is due a new bias: once at t_stop_max_s, then each time the
  // rest has as many new samples as the last estimate had (its window doubles), then every
  // bias.rest_window: a long window must not leave the published bias at the alignment's one
  // second for a whole window.
  bool RefreshDue(double rest_age_s) const noexcept {
    const std::size_t refresh = std::max<std::size_t>(
        kMinRestSamples,
        std::min<std::size_t>(static_cast<std::size_t>(config_.rest_window), bias_.sample_count));
    return rest_age_s >= stillness_.t_stop_max_s &&
           (!rest_has_estimate_ || pushes_since_estimate_ >= refresh);
  }
  // The biases from the window's samples up to cutoff_ns, with the attitude the motion will
  // start from (or the rest goes on with).
  void TakeBias(std::int64_t cutoff_ns, const Eigen::Quaterniond& q_nav_body) noexcept;
  // The rest ends at onset_ns: its last biases (if it lasted t_stop_max_s) from samples before
  // the motion could have begun; the window is emptied.
  void EndRest(double rest_age_s, std::int64_t onset_ns,
               const Eigen::Quaterniond& q_nav_body) noexcept;
  // The rest's own vertical force (st: its statistics), published as an estimate.
  void TakeRestGravity(const RestStats& st) noexcept;

  // What a previous run learned (checked by WhyNotPlausible): its noise, |g| and biases, booked
  // as an accepted estimate taken from no sample of this run.
  void Restore(const LearnedState& learned) noexcept;
  // The first rest after Restore: tilt and accelerometer centre as at any alignment. Its gyro
  // centre, within 3 standard errors of the difference from the restored bias, is the same bias
  // seen again and is combined with it by their standard errors (a short rest's centre is worth
  // less than a long one's). Further away, the turn-on bias changed (a power cycle): this rest's
  // centre, as at a first alignment.
  void TakeResumedAlignment(const RestStats& st, const Eigen::Quaterniond& q_nav_body) noexcept;

  // A command: while frozen, rests are still booked (their spreads, why not used) but the biases
  // in use stay; an alignment takes its accelerometer centre (the level needs it), not its gyro.
  void Freeze(bool frozen) noexcept { bias_.frozen = frozen; }
  // A command: the gyro bias a client knows (a factory calibration), with its standard error,
  // booked as an accepted estimate taken from no sample. Later rests replace it unless frozen.
  void SeedGyro(const Eigen::Vector3d& gyro_body_rad_s, double sigma_rad_s) noexcept;

  // The force a motion starts from, in nav: (0, 0, g) plus the nav-frame accelerometer bias.
  Eigen::Vector3d ReferenceForceNav() const noexcept {
    return Eigen::Vector3d(0.0, 0.0, noise_.gravity_m_s2) + bias_.accel_nav_m_s2;
  }
  const BiasEstimate& bias() const noexcept { return bias_; }
  // Standard error of the gyro bias in use: its noise over the sample count of the rest that
  // gave it (not bias().sample_count, which also books the rest gravities and rejected rests).
  double gyro_bias_sigma_rad_s() const noexcept { return gyro_bias_sigma_rad_s_; }

 private:
  // The rest's centre value per axis, by bias.estimator.
  const Eigen::Vector3d& GyroCentre(const RestStats& st) const noexcept;
  const Eigen::Vector3d& AccelCentre(const RestStats& st) const noexcept;
  // Books a new estimate from st (sequence, window, spreads).
  void Book(const RestStats& st) noexcept;
  // The spread checks of a booked estimate: true (accepted) when it may be used.
  bool Accept(const RestStats& st) noexcept;
  // After Accept, for the gyro centre: within bias.max_gyro_change_rad_s of the bias in use.
  bool AcceptGyroChange(const RestStats& st) noexcept;
  // The standard error of a gyro centre from st.
  double GyroCentreSigma(const RestStats& st) const noexcept;
  void UseCentres(const RestStats& st, const Eigen::Quaterniond& q_nav_body) noexcept;

  BiasConfig config_;
  StillnessConfig stillness_;
  RestWindow window_;
  RestNoise noise_;
  BiasEstimate bias_;
  double gyro_bias_sigma_rad_s_ = 0.0;
  std::size_t pushes_since_estimate_ = 0;  // rest samples since the last estimate was taken
  bool rest_has_estimate_ = false;         // an estimate was taken in this rest
};

}  // namespace imupos::core
