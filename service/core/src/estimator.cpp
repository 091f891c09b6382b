// DeviceEstimator: the zero-velocity state machine (unaligned, still, moving) with its timers,
// composing the parts that do the work:
//   SampleGate       which samples enter (sample_gate.hpp)
//   RestDetector     whether the recent samples look like rest (rest_detector.hpp)
//   ForceGates       whether that claim is physically plausible (force_gates.hpp)
//   RestEstimates    the rest window, the first rest's noise, the biases (rest_estimates.hpp)
//   Levelling        re-levelling at rest and the tilt drift of motions (levelling.hpp)
//   Strapdown        attitude, position, velocity and the onset history (strapdown.hpp)
//   PublishedTilt    the published attitude's tilt correction during motion (published_tilt.hpp)
//   the de-drift     of position at a stop (velocity_dedrift.hpp)
//   DriftCovariance  the pose's uncertainty (drift_covariance.hpp)
//   Mount            the IMU's pose to the body's it is mounted on (mount.hpp)
#include "imupos/core/estimator.hpp"

#include <algorithm>
#include <cmath>

#include "imupos/core/drift_covariance.hpp"
#include "imupos/core/force_gates.hpp"
#include "imupos/core/gyro_calibration.hpp"
#include "imupos/core/levelling.hpp"
#include "imupos/core/mount.hpp"
#include "imupos/core/published_tilt.hpp"
#include "imupos/core/rest_detector.hpp"
#include "imupos/core/rest_estimates.hpp"
#include "imupos/core/sample_gate.hpp"
#include "imupos/core/strapdown.hpp"
#include "imupos/core/velocity_dedrift.hpp"
#include "imupos/core/window_statistic_detector.hpp"

namespace imupos::core {
namespace {

// A rest this long measures the noise fully (the gyro's window means included).
constexpr double kCalibrationRestS = 1.0;

// The state machine lives in this file only (internal linkage), so that the compiler may fold each
// of its steps, most called from one place, into Step as one function: the per-sample cost stays
// that of the single function it replaced.
class StateMachine {
 public:
  explicit StateMachine(const EstimatorConfig& c)
      : config_(c),
        gate_(c.gate),
        detector_(MakeRestDetector(c.stillness)),
        gates_(c.stillness, detector_->force_gates_apply()),
        estimates_(c.bias, c.stillness, SToNs(detector_->lag_s())),
        levelling_(c.attitude, c.stillness.tilt_drift_allowance_rad_s),
        gyro_cal_(c.attitude.gyro_rate_error_fraction, c.attitude.tilt_drift_prior_rad_s,
                  c.attitude.learn_motion_tilt_drift &&
                      c.attitude.motion_tilt_model == MotionTiltModel::kGyroErrors),
        tilt_(c.attitude),
        mount_(c.mount),
        covariance_(c.uncertainty, c.attitude.gyro_rate_error_fraction,
                    c.stillness.horizontal_accel_limit_m_s2, detector_->lag_s()),
        strapdown_(Strapdown::HistoryCapacity(detector_->lag_s(), c.integration.onset_margin_s)),
        lag_ns_(SToNs(detector_->lag_s())),
        onset_margin_ns_(SToNs(c.integration.onset_margin_s)) {
    Reset();
  }

  void Reset() noexcept;
  bool Resume(const LearnedState& learned) noexcept;
  bool Learned(LearnedState* out) const noexcept;
  StepResult Step(const ImuSample& s) noexcept;
  void NoteLostReadings(std::uint64_t count) noexcept {
    if (count == 0 || state_ != MotionState::kMoving) return;
    ++counters_.motions_lost;
    ForgetMotion();
    still_info_.state = state_;
    pose_.valid = false;
  }

  const char* Recenter() noexcept;
  void FreezeBias(bool frozen) noexcept { estimates_.Freeze(frozen); }
  const char* SeedGyroBias(const Eigen::Vector3d& gyro_body_rad_s, double sigma_rad_s) noexcept;

  const EstimatorConfig& config() const noexcept { return config_; }
  const PoseEstimate& pose() const noexcept { return pose_; }
  const StillnessInfo& stillness() const noexcept { return still_info_; }
  const SampleCounters& counters() const noexcept { return counters_; }
  const RestEstimates& estimates() const noexcept { return estimates_; }

 private:
  // The state machine's times (t_ns of samples).
  struct Times {
    std::int64_t rest_claimed_since_ns = -1;  // the detector and the gates say rest; -1: not now
    std::int64_t state_since_ns = 0;          // the current state began
    std::int64_t rest_start_ns = 0;           // first sample of this rest
    std::int64_t motion_start_ns = 0;         // where this motion's integration restarted
    std::int64_t last_zupt_ns = 0;            // the last zero-velocity update
  };

  // Forgets the motion and the rest (after a gap, and on Reset): unaligned again.
  void ForgetMotion() noexcept;
  // Whether the detector, confirmed by the force gates, says rest; times the claim.
  bool UpdateRestClaim(std::int64_t t_ns) noexcept;
  // How long rest has been claimed, on a sample that claims it.
  double RestClaimAge(std::int64_t t_ns) const noexcept {
    return NsToS(t_ns - times_.rest_claimed_since_ns);
  }
  void StepUnaligned(const ImuSample& s, bool rest_claimed) noexcept;
  void StepStill(const ImuSample& s, double dt_s, bool rest_claimed) noexcept;
  void StepMoving(const ImuSample& s, double dt_s, bool rest_claimed) noexcept;
  void Align(const RestStats& st, std::int64_t t_ns) noexcept;
  // The noise the detector and the levelling are scaled by, from the rest window.
  void Calibrate() noexcept;
  // The same from the noise in estimates_ and the gyro's window-mean spread (0: not measured).
  void ApplyNoise(double window_mean_sigma_rad_s) noexcept;
  // The still state from t_ns, for a rest whose first sample is rest_start_ns.
  void EnterRest(std::int64_t t_ns, std::int64_t rest_start_ns, bool has_estimate) noexcept;
  void StartMotion(std::int64_t t_ns) noexcept;
  // Whether this moving sample is a turn in place before the motion has translated
  // (stillness.zero_velocity_while_turning); called after its integration step.
  bool TurningInPlace() noexcept;
  // A zero-velocity update inside a motion: the integration restarts here at zero velocity.
  void RestartAtZeroVelocity(std::int64_t t_ns) noexcept;
  void EnterStill(std::int64_t t_ns) noexcept;
  void CompareRest(std::int64_t t_ns) noexcept;
  StrapdownModel Model() const noexcept {
    return StrapdownModel{estimates_.bias().gyro_body_rad_s, estimates_.ReferenceForceNav(),
                          DriftRemovedNav(), gyro_cal_.rate_error(), gyro_cal_.learned()};
  }
  // The nav rotation rate a moving step adds against the learned tilt drift: the motion tilt
  // model's (attitude.motion_tilt_model).
  const Eigen::Vector3d& DriftRemovedNav() const noexcept {
    return gyro_cal_.active() ? gyro_cal_.drift_correction_nav_rad_s()
                              : levelling_.drift_rate_nav_rad_s();
  }
  // A moving step of the strapdown, followed by the published tilt.
  void MovingStep(const ImuSample& s, double dt_s) noexcept;
  void FollowTilt(const StrapdownStep& step, double dt_s, const StrapdownModel& model) noexcept {
    tilt_.Update(
        step.f_nav_m_s2, step.w_body_rad_s, dt_s, model.reference_force_nav_m_s2,
        TiltDriftEvidence{estimates_.gyro_bias_sigma_rad_s(), levelling_.tilt_drift_rate_rad_s()});
  }
  void GrowCovariance(double dt_s) noexcept {
    covariance_.Moving(dt_s, strapdown_.attitude(), strapdown_.velocity(),
                       strapdown_.position() - motion_start_p_nav_m_);
  }
  void Publish(const ImuSample& s) noexcept;
  // The recentred frame (Recenter), applied to the published pose last.
  void ApplyRecenter() noexcept;

  EstimatorConfig config_;
  SampleGate gate_;
  std::unique_ptr<RestDetector> detector_;
  ForceGates gates_;
  RestEstimates estimates_;
  Levelling levelling_;
  GyroCalibration gyro_cal_;
  PublishedTilt tilt_;
  Mount mount_;
  // Recenter's frame: the published pose is q_out = yaw0^-1 q, p_out = yaw0^-1 (p - p0); the
  // variances count from the recentring.
  struct Recentred {
    bool active = false;
    Eigen::Quaterniond yaw0_inv = Eigen::Quaterniond::Identity();
    Eigen::Vector3d p0_nav_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_var0_nav_m2 = Eigen::Vector3d::Zero();
    double heading_var0_rad2 = 0.0;
  } recentred_;
  DriftCovariance covariance_;
  Eigen::Vector3d motion_start_p_nav_m_ = Eigen::Vector3d::Zero();
  Strapdown strapdown_;  // sized by the detector's lag: after detector_
  // The detector's lag and the restart margin before it, in the samples' time.
  const std::int64_t lag_ns_;
  const std::int64_t onset_margin_ns_;

  SampleCounters counters_;
  PoseEstimate pose_;
  StillnessInfo still_info_;
  StepResult result_;

  MotionState state_ = MotionState::kUnaligned;
  bool ever_aligned_ = false;  // a re-alignment after a gap keeps heading and position
  // The first alignment's rest was too short to measure the gyro's window-mean noise: measured
  // again at the first rest of kCalibrationRestS.
  bool calibration_pending_ = false;
  double window_mean_sigma_rad_s_ = 0.0;           // measured at a calibration; 0 while pending
  double restored_window_mean_sigma_rad_s_ = 0.0;  // Resume's, applied at the resumed alignment
  // Resumed from a previous run's LearnedState: the next rest (of stillness.min_still_s, the
  // noise being known) re-aligns the tilt, keeping heading and position.
  bool resumed_ = false;
  bool restored_bias_unpublished_ = false;  // the restored bias goes out with the first sample
  Times times_;
  // This motion's estimated speed has exceeded stillness.turning_max_speed_m_s: it translates,
  // and no turn in place is taken for a zero-velocity update until the next rest.
  bool translated_ = false;
  // The height of the last stop or the alignment (a stop always follows one), for
  // integration.level_floor_step_m.
  double floor_z_m_ = 0.0;
  // At a stop: a height within level_floor_step_m of the last stop's is put at it.
  void KeepLevelFloor() noexcept;
};

void StateMachine::Reset() noexcept {
  gate_.Reset();
  estimates_.Reset();
  levelling_.Reset();
  gyro_cal_.Reset();
  strapdown_.Reset();
  covariance_.Reset();
  recentred_ = Recentred{};
  counters_ = SampleCounters{};
  pose_ = PoseEstimate{};
  still_info_ = StillnessInfo{};
  ever_aligned_ = false;
  calibration_pending_ = false;
  window_mean_sigma_rad_s_ = 0.0;
  restored_window_mean_sigma_rad_s_ = 0.0;
  resumed_ = false;
  restored_bias_unpublished_ = false;
  ForgetMotion();
}

bool StateMachine::Resume(const LearnedState& learned) noexcept {
  if (counters_.received != 0 || WhyNotPlausible(learned) != nullptr) return false;
  // The detector keeps its bootstrap limits until the resumed alignment: a gyro's turn-on bias
  // changes at each power-up, and judged against the restored bias every rest could look like a
  // turn (and a restored noise far below a warmer sensor's could look like motion).
  estimates_.Restore(learned);
  restored_window_mean_sigma_rad_s_ = learned.gyro_window_mean_sigma_rad_s;
  strapdown_.Restore(learned.p_nav_m, learned.q_nav_body);
  pose_.p_nav_m = strapdown_.position();
  pose_.q_nav_body = strapdown_.attitude();
  ever_aligned_ = true;
  resumed_ = true;
  restored_bias_unpublished_ = true;
  return true;
}

bool StateMachine::Learned(LearnedState* out) const noexcept {
  if (!ever_aligned_) return false;
  const RestNoise& n = estimates_.noise();
  out->accel_noise_m_s2 = n.accel_m_s2;
  out->gyro_noise_rad_s = n.gyro_rad_s;
  out->gravity_m_s2 = n.gravity_m_s2;
  out->gyro_window_mean_sigma_rad_s =
      resumed_ ? restored_window_mean_sigma_rad_s_ : window_mean_sigma_rad_s_;
  out->gyro_bias_body_rad_s = estimates_.bias().gyro_body_rad_s;
  out->gyro_bias_sigma_rad_s = estimates_.gyro_bias_sigma_rad_s();
  out->accel_bias_nav_m_s2 = estimates_.bias().accel_nav_m_s2;
  out->p_nav_m = strapdown_.position();
  out->q_nav_body = strapdown_.attitude();
  out->t_ns = pose_.t_ns;
  return true;
}

void StateMachine::ForgetMotion() noexcept {
  detector_->Reset();
  gates_.Reset();
  estimates_.ForgetRest();
  levelling_.ForgetRest();
  gyro_cal_.Levelled();
  strapdown_.ForgetMotion();
  covariance_.Stop();  // the position kept carries what the motion cut short added
  tilt_.Reset();
  state_ = MotionState::kUnaligned;
  times_ = Times{};
}

bool StateMachine::UpdateRestClaim(std::int64_t t_ns) noexcept {
  const bool claimed = gates_.Confirm(*detector_, state_, t_ns, levelling_.tilt_budget_rad(),
                                      strapdown_.attitude(), estimates_.noise().gravity_m_s2);
  if (!claimed) {
    times_.rest_claimed_since_ns = -1;
  } else if (times_.rest_claimed_since_ns < 0) {
    times_.rest_claimed_since_ns = t_ns;
  }
  return claimed;
}

void StateMachine::StepUnaligned(const ImuSample& s, bool rest_claimed) noexcept {
  if (!rest_claimed) {
    estimates_.ClearWindow();
    return;
  }
  estimates_.Add(s);
  const double rest_needed_s =
      resumed_ ? config_.stillness.min_still_s
               : std::max(config_.alignment.rest_s, config_.stillness.min_still_s);
  if (RestClaimAge(s.t_ns) >= rest_needed_s) {
    // The whole window, the detector lag's samples included (cutting them off, as the biases
    // are, was tried: mixed on the recordings).
    RestStats st;
    if (estimates_.Stats(s.t_ns, &st)) Align(st, s.t_ns);
  }
}

void StateMachine::StepStill(const ImuSample& s, double dt_s, bool rest_claimed) noexcept {
  if (!rest_claimed) {
    StartMotion(s.t_ns);  // re-integrates the history, this sample included below
    MovingStep(s, dt_s);
    return;
  }
  // Zero-velocity update: velocity zero, position held, attitude by gyro plus re-levelling.
  strapdown_.HoldStill(s, dt_s, estimates_.bias().gyro_body_rad_s);
  covariance_.Still(dt_s, strapdown_.attitude());
  const double still_s = NsToS(s.t_ns - times_.rest_start_ns);
  if (!levelling_.Relevels(still_s)) {
    const Eigen::Vector3d w_body = s.gyro_rad_s - estimates_.bias().gyro_body_rad_s;
    levelling_.Unlevelled(w_body, dt_s);
    if (gyro_cal_.active()) gyro_cal_.Unlevelled(w_body, strapdown_.attitude(), dt_s);
  } else {
    levelling_.Levelled(s.t_ns);
    gyro_cal_.Levelled();
    strapdown_.SetAttitude(
        levelling_.Relevel(strapdown_.attitude(), detector_->mean_accel(), dt_s, still_s));
    covariance_.Levelled(strapdown_.attitude(), levelling_.RelevelGain(dt_s, still_s));
  }
  estimates_.Add(s);
  gates_.AddRestForce(s.accel_m_s2);
  if (levelling_.ComparisonDue(still_s) && estimates_.window().size() >= kMinRestSamples) {
    CompareRest(s.t_ns);
  }
  if (estimates_.RefreshDue(still_s)) estimates_.TakeBias(s.t_ns - lag_ns_, strapdown_.attitude());
  if (calibration_pending_ && still_s >= kCalibrationRestS) {
    RestStats st;
    if (estimates_.Stats(s.t_ns - lag_ns_, &st)) {
      estimates_.RefineNoise(st);
      Calibrate();
      // Once only: a gyro whose window means do not move at all (a constant or coarsely
      // quantised output) measures 0 again, and retrying cost a whole-window pass per sample
      // (450 us instead of 1 us) for as long as the rest lasted.
      calibration_pending_ = false;
    }
  }
}

void StateMachine::StepMoving(const ImuSample& s, double dt_s, bool rest_claimed) noexcept {
  MovingStep(s, dt_s);
  if (TurningInPlace()) RestartAtZeroVelocity(s.t_ns);
  const StillnessConfig& c = config_.stillness;
  const double dwell_s = strapdown_.velocity().norm() > c.fast_speed_m_s
                             ? std::max(c.min_still_s, c.fast_min_still_s)
                             : c.min_still_s;
  if (rest_claimed && RestClaimAge(s.t_ns) >= dwell_s) EnterStill(s.t_ns);
}

bool StateMachine::TurningInPlace() noexcept {
  const StillnessConfig& c = config_.stillness;
  if (strapdown_.velocity().norm() >= c.turning_max_speed_m_s) translated_ = true;
  if (!c.zero_velocity_while_turning || translated_ || !detector_->force_gates_apply() ||
      !detector_->TurningInPlace(c.turning_max_rate_rad_s)) {
    return false;
  }
  return gates_.ForceNearVertical(*detector_, levelling_.tilt_budget_rad(), strapdown_.attitude(),
                                  estimates_.noise().gravity_m_s2);
}

void StateMachine::RestartAtZeroVelocity(std::int64_t t_ns) noexcept {
  // The velocity is known (zero) again; the position keeps what the motion added, the attitude
  // and its tilt budget go on (nothing is levelled while the device turns).
  strapdown_.Stop();
  covariance_.Stop();
  covariance_.StartMotion();
  motion_start_p_nav_m_ = strapdown_.position();
  times_.last_zupt_ns = t_ns;
  ++still_info_.turning_zero_velocity_updates;
}

void StateMachine::Calibrate() noexcept {
  // The spread of the gyro's window means (below the per-sample noise over sqrt(n) when the
  // gyro wanders).
  ApplyNoise(estimates_.window().GyroBlockMeanStd(SToNs(config_.stillness.window_s)));
}

void StateMachine::ApplyNoise(double window_mean_sigma_rad_s) noexcept {
  const RestNoise& n = estimates_.noise();
  levelling_.SetNoise(n.accel_m_s2, n.gyro_rad_s, n.gravity_m_s2);
  // A rest too short for the window means gives none: until a longer rest measures it, the
  // window mean is judged against the per-sample noise, a loose bound that still sees a turn.
  window_mean_sigma_rad_s_ = window_mean_sigma_rad_s > 0.0 ? window_mean_sigma_rad_s : 0.0;
  calibration_pending_ = window_mean_sigma_rad_s_ <= 0.0;
  detector_->SetNoise(n.accel_m_s2, n.gyro_rad_s, n.gravity_m_s2,
                      calibration_pending_ ? n.gyro_rad_s : window_mean_sigma_rad_s_);
}

void StateMachine::Align(const RestStats& st, std::int64_t t_ns) noexcept {
  const bool first = !ever_aligned_;
  if (first) {
    estimates_.MeasureNoise(st);
    Calibrate();
  } else if (resumed_) {
    ApplyNoise(restored_window_mean_sigma_rad_s_);  // the restored noise, now that it is at rest
  } else {
    ++counters_.realignments;
  }
  strapdown_.Align(st.accel_mean, first);
  ever_aligned_ = true;
  if (resumed_) {
    estimates_.TakeResumedAlignment(st, strapdown_.attitude());
    resumed_ = false;
  } else {
    estimates_.TakeAlignment(st, strapdown_.attitude());
  }
  const RestNoise& noise = estimates_.noise();
  covariance_.Align(first, noise.accel_m_s2, noise.gyro_rad_s, noise.gravity_m_s2, st.count,
                    estimates_.gyro_bias_sigma_rad_s(), strapdown_.attitude());
  levelling_.Levelled(t_ns);
  gyro_cal_.Levelled();
  floor_z_m_ = strapdown_.position().z();
  EnterRest(t_ns, st.first_t_ns, true);
  result_.aligned_now = true;
}

void StateMachine::EnterRest(std::int64_t t_ns, std::int64_t rest_start_ns,
                             bool has_estimate) noexcept {
  state_ = MotionState::kStill;
  times_.state_since_ns = t_ns;
  times_.rest_start_ns = rest_start_ns;
  times_.last_zupt_ns = t_ns;
  strapdown_.Stop();
  estimates_.BeginRest(has_estimate);
  gates_.BeginRest();
}

void StateMachine::StartMotion(std::int64_t t_ns) noexcept {
  // The window test saw no motion before one lag ago, which bounds the bias cut-off. A smooth
  // start (acceleration rising from zero) has moved the device a little before that: the
  // integration restarts a margin earlier, where extra rest samples cost only their noise.
  const std::int64_t onset_ns = t_ns - lag_ns_;
  const std::int64_t restart_ns = onset_ns - onset_margin_ns_;
  // The attitude at the restart: re-levelling during the detector lag already followed the
  // motion's acceleration, so the current one would turn part of it into a tilt and a bias.
  const std::size_t first = strapdown_.Rewind(restart_ns);
  estimates_.EndRest(NsToS(t_ns - times_.rest_start_ns), onset_ns, strapdown_.attitude());
  // Re-integrate the recent samples that may already be motion, from the attitude before them.
  const StrapdownModel model = Model();
  tilt_.Restart(model.reference_force_nav_m_s2);
  covariance_.StartMotion();
  motion_start_p_nav_m_ = strapdown_.position();
  strapdown_.Reintegrate(first, model, [this, &model](const StrapdownStep& step, double dt_s) {
    FollowTilt(step, dt_s, model);
    GrowCovariance(dt_s);
  });
  times_.motion_start_ns = std::min(restart_ns, t_ns);
  translated_ = false;
  times_.last_zupt_ns = times_.motion_start_ns;
  state_ = MotionState::kMoving;
  times_.state_since_ns = t_ns;
  ++still_info_.transitions;
  result_.state_changed = true;
}

void StateMachine::EnterStill(std::int64_t t_ns) noexcept {
  // The motion ended about one detector lag before the test first said rest.
  const std::int64_t stop_ns =
      std::max(times_.motion_start_ns, times_.rest_claimed_since_ns - lag_ns_);
  if (config_.integration.dedrift_at_stop) {
    // The velocity error grew from the last zero-velocity update: the motion's restart, or a
    // turn in place since.
    strapdown_.RemovePositionError(
        VelocityDriftPositionError(strapdown_.velocity(), NsToS(t_ns - times_.last_zupt_ns)));
  }
  KeepLevelFloor();
  // The tilt the motion left is measured once the rest's mean is good (CompareRest). It grew
  // since the attitude was last levelled: a rest too short to re-level (a pause, a false stop)
  // stopped the velocity but not the tilt drift.
  levelling_.EnterRest(strapdown_.attitude(), levelling_.UnlevelledS(stop_ns));
  gyro_cal_.EnterRest();
  covariance_.Stop();
  EnterRest(t_ns, t_ns, false);
  ++still_info_.transitions;
  result_.state_changed = true;
}

void StateMachine::KeepLevelFloor() noexcept {
  const double step_m = config_.integration.level_floor_step_m;
  if (step_m > 0.0) {
    // Less than a stair's riser from the last stop: the same floor, and the difference what the
    // motion's integration left in height.
    const double dz_m = strapdown_.position().z() - floor_z_m_;
    if (std::abs(dz_m) < step_m) {
      strapdown_.RemovePositionError(Eigen::Vector3d(0.0, 0.0, dz_m));
      ++still_info_.level_floor_stops;
    }
  }
  floor_z_m_ = strapdown_.position().z();
}

void StateMachine::CompareRest(std::int64_t t_ns) noexcept {
  levelling_.MarkCompared();
  RestStats st;
  if (!estimates_.Stats(t_ns, &st)) return;
  const Eigen::Vector3d drift_removed_nav_rad_s = DriftRemovedNav();  // before it learns
  if (!levelling_.LearnTiltDrift(st.accel_mean)) {
    gyro_cal_.Forget();
  } else if (levelling_.measured_tilt()) {
    gyro_cal_.Learn(levelling_.rest_tilt_correction_nav_rad(), drift_removed_nav_rad_s);
  }
  estimates_.TakeRestGravity(st);
}

void StateMachine::MovingStep(const ImuSample& s, double dt_s) noexcept {
  const StrapdownModel model = Model();
  const StrapdownStep step = strapdown_.Integrate(s, dt_s, model);
  levelling_.Unlevelled(step.w_body_rad_s, dt_s);
  if (gyro_cal_.active()) gyro_cal_.Unlevelled(step.w_body_rad_s, strapdown_.attitude(), dt_s);
  FollowTilt(step, dt_s, model);
  GrowCovariance(dt_s);
}

void StateMachine::Publish(const ImuSample& s) noexcept {
  const std::int64_t t_ns = s.t_ns;
  pose_.t_ns = t_ns;
  pose_.w_body_rad_s = s.gyro_rad_s - estimates_.bias().gyro_body_rad_s;
  pose_.valid = state_ != MotionState::kUnaligned;
  pose_.p_nav_m = strapdown_.position();
  pose_.v_nav_m_s = strapdown_.velocity();
  pose_.still =
      state_ == MotionState::kStill || (state_ == MotionState::kUnaligned && detector_->still());
  pose_.time_since_zupt_s = state_ == MotionState::kStill ? 0.0 : NsToS(t_ns - times_.last_zupt_ns);
  pose_.q_nav_body =
      state_ == MotionState::kMoving ? tilt_.Apply(strapdown_.attitude()) : strapdown_.attitude();
  pose_.covariance =
      pose_.valid ? covariance_.Get(state_ == MotionState::kMoving) : PoseCovariance{};
  mount_.Apply(&pose_);  // the body's pose, from here on
  ApplyRecenter();
  still_info_.state = state_;
  still_info_.still = pose_.still;
  still_info_.statistic = detector_->statistic();
  still_info_.threshold = detector_->threshold();
  still_info_.threshold_raised = detector_->threshold_raised();
  still_info_.time_in_state_s = NsToS(t_ns - times_.state_since_ns);
  still_info_.implausible_tilt_drifts = levelling_.implausible_drifts();
}

void StateMachine::ApplyRecenter() noexcept {
  if (!recentred_.active || !pose_.valid) return;
  const Eigen::Matrix3d r = recentred_.yaw0_inv.toRotationMatrix();
  pose_.p_nav_m = r * (pose_.p_nav_m - recentred_.p0_nav_m);
  pose_.v_nav_m_s = r * pose_.v_nav_m_s;
  pose_.q_nav_body = (recentred_.yaw0_inv * pose_.q_nav_body).normalized();
  // Variances since the recentring (the errors' growth from there), turned with the frame: a
  // diagonal's x and y mix by the yaw.
  PoseCovariance& c = pose_.covariance;
  const Eigen::Vector3d dp = (c.p_var_nav_m2 - recentred_.p_var0_nav_m2).cwiseMax(1e-12);
  const double c2 = r(0, 0) * r(0, 0), s2 = r(0, 1) * r(0, 1);
  c.p_var_nav_m2 = Eigen::Vector3d(c2 * dp.x() + s2 * dp.y(), s2 * dp.x() + c2 * dp.y(), dp.z());
  const Eigen::Vector3d& v = c.v_var_nav_m2_s2;
  c.v_var_nav_m2_s2 = Eigen::Vector3d(c2 * v.x() + s2 * v.y(), s2 * v.x() + c2 * v.y(), v.z());
  const Eigen::Vector3d& a = c.att_var_nav_rad2;
  c.att_var_nav_rad2 = Eigen::Vector3d(c2 * a.x() + s2 * a.y(), s2 * a.x() + c2 * a.y(),
                                       std::max(a.z() - recentred_.heading_var0_rad2, 0.0));
}

const char* StateMachine::Recenter() noexcept {
  if (!pose_.valid) return "not aligned yet: a device is recentred once its pose is valid";
  // pose_ is what was last published (recentred already, when it was): recentre it again.
  const Eigen::Vector3d x = pose_.q_nav_body * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = pose_.q_nav_body * Eigen::Vector3d::UnitY();
  // The heading of body x, or of body y when x points (nearly) up or down.
  const double yaw =
      std::hypot(x.x(), x.y()) > 1e-3 ? std::atan2(x.y(), x.x()) : std::atan2(-y.x(), y.y());
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()));
  Recentred next;
  next.active = true;
  // Composed with the frame already in use, from the estimator's own (unrecentred) pose.
  const Eigen::Quaterniond prev_inv =
      recentred_.active ? recentred_.yaw0_inv : Eigen::Quaterniond::Identity();
  const Eigen::Vector3d prev_p0 = recentred_.active ? recentred_.p0_nav_m : Eigen::Vector3d::Zero();
  next.yaw0_inv = (turn * prev_inv).normalized();
  // p_out = yaw0^-1 (p - p0) is zero now: p0 is the estimator's own position of the pose.
  next.p0_nav_m = prev_p0 + prev_inv.conjugate() * pose_.p_nav_m;
  // The variances at this moment, the estimator's own (the published ones are the growth since
  // the previous recentring; x and y mixed by its yaw, which a diagonal cannot undo exactly).
  next.p_var0_nav_m2 = recentred_.p_var0_nav_m2 + pose_.covariance.p_var_nav_m2;
  next.heading_var0_rad2 = recentred_.heading_var0_rad2 + pose_.covariance.att_var_nav_rad2.z();
  recentred_ = next;
  pose_.p_nav_m.setZero();
  pose_.v_nav_m_s = turn * pose_.v_nav_m_s;
  pose_.q_nav_body = (turn * pose_.q_nav_body).normalized();
  return nullptr;
}

const char* StateMachine::SeedGyroBias(const Eigen::Vector3d& gyro_body_rad_s,
                                       double sigma_rad_s) noexcept {
  if (!gyro_body_rad_s.allFinite() || !std::isfinite(sigma_rad_s)) {
    return "a bias or its standard error is not a finite number";
  }
  if (gyro_body_rad_s.cwiseAbs().maxCoeff() > config_.gate.gyro_range_rad_s) {
    return "the bias is beyond gate.gyro_range_rad_s";
  }
  if (!(sigma_rad_s > 0.0)) return "the bias's standard error must be above 0";
  estimates_.SeedGyro(gyro_body_rad_s, sigma_rad_s);
  detector_->SetGyroBias(gyro_body_rad_s);
  covariance_.NewBias(sigma_rad_s, 0, strapdown_.attitude());
  return nullptr;
}

StepResult StateMachine::Step(const ImuSample& s) noexcept {
  result_ = StepResult{};
  ++counters_.received;
  const GateDecision d = gate_.Check(s);
  result_.verdict = d.verdict;
  if (d.verdict != SampleVerdict::kAccepted) {
    ++counters_.rejected[static_cast<std::size_t>(d.verdict)];
    return result_;
  }
  ++counters_.accepted;
  if (d.gap) {
    // The integration cannot bridge the gap: forget the motion state, re-align at the next rest.
    ++counters_.gaps;
    result_.gap = true;
    ForgetMotion();
  }
  if (d.first || d.gap) times_.state_since_ns = s.t_ns;
  const double dt = d.first || d.gap ? 0.0 : d.dt_s;
  const std::uint64_t bias_sequence = estimates_.bias().sequence;
  strapdown_.BeginSample(s);
  detector_->Update(s);
  const bool rest_claimed = UpdateRestClaim(s.t_ns);
  switch (state_) {
    case MotionState::kUnaligned:
      StepUnaligned(s, rest_claimed);
      break;
    case MotionState::kStill:
      StepStill(s, dt, rest_claimed);
      break;
    case MotionState::kMoving:
      StepMoving(s, dt, rest_claimed);
      break;
  }
  if (estimates_.bias().sequence != bias_sequence || restored_bias_unpublished_) {
    restored_bias_unpublished_ = false;
    // A new estimate was booked; the detector judges the gyro against the bias in use.
    result_.bias_updated = true;
    detector_->SetGyroBias(estimates_.bias().gyro_body_rad_s);
    // A booked estimate that was not used (rejected, frozen) changed no force offset.
    covariance_.NewBias(estimates_.gyro_bias_sigma_rad_s(),
                        estimates_.bias().accepted ? estimates_.bias().sample_count : 0,
                        strapdown_.attitude());
  }
  strapdown_.EndSample(s, dt);
  Publish(s);
  return result_;
}

}  // namespace

std::size_t EstimatorMemoryBytes(const EstimatorConfig& config) {
  const double lag_s = MakeRestDetector(config.stillness)->lag_s();  // the detector's own
  std::size_t bytes = sizeof(StateMachine);
  if (config.stillness.detector == DetectorKind::kStatistical) {
    bytes += WindowStatisticDetector::MemoryBytes(config.stillness);
  }
  bytes += RestWindow::MemoryBytes(static_cast<std::size_t>(std::max(config.bias.rest_window, 1)),
                                   SToNs(lag_s));
  bytes +=
      Strapdown::MemoryBytes(Strapdown::HistoryCapacity(lag_s, config.integration.onset_margin_s));
  return bytes;
}

class DeviceEstimator::Impl : public StateMachine {
 public:
  using StateMachine::StateMachine;
};

DeviceEstimator::DeviceEstimator(const EstimatorConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
DeviceEstimator::~DeviceEstimator() = default;
DeviceEstimator::DeviceEstimator(DeviceEstimator&&) noexcept = default;
DeviceEstimator& DeviceEstimator::operator=(DeviceEstimator&&) noexcept = default;

StepResult DeviceEstimator::Step(const ImuSample& sample) noexcept { return impl_->Step(sample); }
bool DeviceEstimator::Resume(const LearnedState& learned) noexcept {
  return impl_->Resume(learned);
}
bool DeviceEstimator::Learned(LearnedState* out) const noexcept { return impl_->Learned(out); }
const char* DeviceEstimator::Recenter() noexcept { return impl_->Recenter(); }
void DeviceEstimator::FreezeBias(bool frozen) noexcept { impl_->FreezeBias(frozen); }
const char* DeviceEstimator::SeedGyroBias(const Eigen::Vector3d& gyro_body_rad_s,
                                          double sigma_rad_s) noexcept {
  return impl_->SeedGyroBias(gyro_body_rad_s, sigma_rad_s);
}
void DeviceEstimator::Reset() noexcept { impl_->Reset(); }
void DeviceEstimator::NoteLostReadings(std::uint64_t count) noexcept {
  impl_->NoteLostReadings(count);
}
const PoseEstimate& DeviceEstimator::pose() const noexcept { return impl_->pose(); }
const BiasEstimate& DeviceEstimator::bias() const noexcept { return impl_->estimates().bias(); }
const StillnessInfo& DeviceEstimator::stillness() const noexcept { return impl_->stillness(); }
const SampleCounters& DeviceEstimator::counters() const noexcept { return impl_->counters(); }
const EstimatorConfig& DeviceEstimator::config() const noexcept { return impl_->config(); }
double DeviceEstimator::accel_noise_m_s2() const noexcept {
  return impl_->estimates().noise().accel_m_s2;
}
double DeviceEstimator::gyro_noise_rad_s() const noexcept {
  return impl_->estimates().noise().gyro_rad_s;
}

}  // namespace imupos::core
