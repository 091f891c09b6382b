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
#include "imupos/core/estimator.hpp"

#include <algorithm>

#include "imupos/core/force_gates.hpp"
#include "imupos/core/levelling.hpp"
#include "imupos/core/published_tilt.hpp"
#include "imupos/core/rest_detector.hpp"
#include "imupos/core/rest_estimates.hpp"
#include "imupos/core/sample_gate.hpp"
#include "imupos/core/strapdown.hpp"
#include "imupos/core/velocity_dedrift.hpp"

namespace imupos::core {

class DeviceEstimator::Impl {
 public:
  explicit Impl(const EstimatorConfig& c)
      : config(c),
        gate(c.gate),
        detector(MakeRestDetector(c.stillness)),
        gates(c.stillness, detector->force_gates_apply()),
        estimates(c.bias, c.stillness),
        levelling(c.attitude),
        tilt(c.attitude),
        strapdown(Strapdown::HistoryCapacity(detector->lag_s(), c.integration.onset_margin_s)),
        lag_ns(static_cast<std::int64_t>(detector->lag_s() * kNsPerS)),
        onset_margin_ns(static_cast<std::int64_t>(c.integration.onset_margin_s * kNsPerS)) {
    Reset();
  }

  void Reset() noexcept;
  StepResult Step(const ImuSample& s) noexcept;

  EstimatorConfig config;
  SampleGate gate;
  std::unique_ptr<RestDetector> detector;
  ForceGates gates;
  RestEstimates estimates;
  Levelling levelling;
  PublishedTilt tilt;
  Strapdown strapdown;
  // The detector's lag and the restart margin before it, in the samples' time.
  const std::int64_t lag_ns;
  const std::int64_t onset_margin_ns;

  SampleCounters counters;
  PoseEstimate pose;
  StillnessInfo still_info;
  StepResult result;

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
  bool UpdateRestClaim(std::int64_t t_ns) noexcept;
  double RestClaimAge(std::int64_t t_ns) const noexcept {
    return NsToS(t_ns - times_.rest_claimed_since_ns);
  }
  void StepUnaligned(const ImuSample& s, bool rest_claimed) noexcept;
  void StepStill(const ImuSample& s, double dt_s, bool rest_claimed) noexcept;
  void StepMoving(const ImuSample& s, double dt_s, bool rest_claimed) noexcept;
  void Align(const RestStats& st, std::int64_t t_ns) noexcept;
  // The still state from t_ns, for a rest whose first sample is rest_start_ns.
  void EnterRest(std::int64_t t_ns, std::int64_t rest_start_ns, bool has_estimate) noexcept;
  void StartMotion(std::int64_t t_ns) noexcept;
  void EnterStill(std::int64_t t_ns) noexcept;
  void CompareRest(std::int64_t t_ns) noexcept;
  StrapdownModel Model() const noexcept {
    return StrapdownModel{estimates.bias().gyro_body_rad_s, estimates.ReferenceForceNav(),
                          levelling.drift_rate_nav_rad_s()};
  }
  // A moving step of the strapdown, followed by the published tilt.
  void MovingStep(const ImuSample& s, double dt_s) noexcept;
  void FollowTilt(const StrapdownStep& step, double dt_s, const StrapdownModel& model) noexcept {
    tilt.Update(
        step.f_nav_m_s2, step.w_body_rad_s, dt_s, model.reference_force_nav_m_s2,
        TiltDriftEvidence{estimates.gyro_bias_sigma_rad_s(), levelling.tilt_drift_rate_rad_s()});
  }
  void Publish(std::int64_t t_ns) noexcept;

  MotionState state_ = MotionState::kUnaligned;
  bool ever_aligned_ = false;  // a re-alignment after a gap keeps heading and position
  Times times_;
};

void DeviceEstimator::Impl::Reset() noexcept {
  gate.Reset();
  estimates.Reset();
  levelling.Reset();
  strapdown.Reset();
  counters = SampleCounters{};
  pose = PoseEstimate{};
  still_info = StillnessInfo{};
  ever_aligned_ = false;
  ForgetMotion();
}

void DeviceEstimator::Impl::ForgetMotion() noexcept {
  detector->Reset();
  gates.Reset();
  estimates.ForgetRest();
  levelling.ForgetRest();
  strapdown.ForgetMotion();
  tilt.Reset();
  state_ = MotionState::kUnaligned;
  times_ = Times{};
}

bool DeviceEstimator::Impl::UpdateRestClaim(std::int64_t t_ns) noexcept {
  const bool claimed = gates.Confirm(*detector, state_, t_ns, times_.last_zupt_ns,
                                     strapdown.attitude(), estimates.noise().gravity_m_s2);
  if (!claimed) {
    times_.rest_claimed_since_ns = -1;
  } else if (times_.rest_claimed_since_ns < 0) {
    times_.rest_claimed_since_ns = t_ns;
  }
  return claimed;
}

void DeviceEstimator::Impl::StepUnaligned(const ImuSample& s, bool rest_claimed) noexcept {
  if (!rest_claimed) {
    estimates.ClearWindow();
    return;
  }
  estimates.Add(s);
  if (RestClaimAge(s.t_ns) >= std::max(config.alignment.rest_s, config.stillness.min_still_s)) {
    RestStats st;
    if (estimates.Stats(s.t_ns, &st)) Align(st, s.t_ns);
  }
}

void DeviceEstimator::Impl::StepStill(const ImuSample& s, double dt_s, bool rest_claimed) noexcept {
  if (!rest_claimed) {
    StartMotion(s.t_ns);  // re-integrates the history, this sample included below
    MovingStep(s, dt_s);
    return;
  }
  // Zero-velocity update: velocity zero, position held, attitude by gyro plus re-levelling.
  strapdown.HoldStill(s, dt_s, estimates.bias().gyro_body_rad_s);
  const double still_s = NsToS(s.t_ns - times_.rest_start_ns);
  if (levelling.Relevels(still_s)) {
    strapdown.SetAttitude(
        levelling.Relevel(strapdown.attitude(), detector->mean_accel(), dt_s, still_s));
  }
  estimates.Add(s);
  gates.AddRestForce(s.accel_m_s2);
  if (levelling.ComparisonDue(still_s) && estimates.window().size() >= kMinRestSamples) {
    CompareRest(s.t_ns);
  }
  if (estimates.RefreshDue(still_s)) estimates.TakeBias(s.t_ns - lag_ns, strapdown.attitude());
}

void DeviceEstimator::Impl::StepMoving(const ImuSample& s, double dt_s,
                                       bool rest_claimed) noexcept {
  MovingStep(s, dt_s);
  const StillnessConfig& c = config.stillness;
  const double dwell_s = strapdown.velocity().norm() > c.fast_speed_m_s
                             ? std::max(c.min_still_s, c.fast_min_still_s)
                             : c.min_still_s;
  if (rest_claimed && RestClaimAge(s.t_ns) >= dwell_s) EnterStill(s.t_ns);
}

void DeviceEstimator::Impl::Align(const RestStats& st, std::int64_t t_ns) noexcept {
  const bool first = !ever_aligned_;
  if (first) {
    estimates.MeasureNoise(st);
    const RestNoise& n = estimates.noise();
    levelling.SetNoise(n.accel_m_s2, n.gyro_rad_s, n.gravity_m_s2);
    detector->SetNoise(n.accel_m_s2, n.gyro_rad_s, n.gravity_m_s2,
                       estimates.window().GyroBlockMeanStd(
                           static_cast<std::int64_t>(config.stillness.window_s * kNsPerS)));
  } else {
    ++counters.realignments;
  }
  strapdown.Align(st.accel_mean, first);
  ever_aligned_ = true;
  estimates.TakeAlignment(st, strapdown.attitude());
  EnterRest(t_ns, st.first_t_ns, true);
  result.aligned_now = true;
}

void DeviceEstimator::Impl::EnterRest(std::int64_t t_ns, std::int64_t rest_start_ns,
                                      bool has_estimate) noexcept {
  state_ = MotionState::kStill;
  times_.state_since_ns = t_ns;
  times_.rest_start_ns = rest_start_ns;
  times_.last_zupt_ns = t_ns;
  strapdown.Stop();
  estimates.BeginRest(has_estimate);
  gates.BeginRest();
}

void DeviceEstimator::Impl::StartMotion(std::int64_t t_ns) noexcept {
  // The window test saw no motion before one lag ago, which bounds the bias cut-off. A smooth
  // start (acceleration rising from zero) has moved the device a little before that: the
  // integration restarts a margin earlier, where extra rest samples cost only their noise.
  const std::int64_t onset_ns = t_ns - lag_ns;
  const std::int64_t restart_ns = onset_ns - onset_margin_ns;
  // The attitude at the restart: re-levelling during the detector lag already followed the
  // motion's acceleration, so the current one would turn part of it into a tilt and a bias.
  const std::size_t first = strapdown.Rewind(restart_ns);
  estimates.EndRest(NsToS(t_ns - times_.rest_start_ns), onset_ns, strapdown.attitude());
  // Re-integrate the recent samples that may already be motion, from the attitude before them.
  const StrapdownModel model = Model();
  tilt.Restart(model.reference_force_nav_m_s2);
  strapdown.Reintegrate(first, model, [this, &model](const StrapdownStep& step, double dt_s) {
    FollowTilt(step, dt_s, model);
  });
  times_.motion_start_ns = std::min(restart_ns, t_ns);
  times_.last_zupt_ns = times_.motion_start_ns;
  state_ = MotionState::kMoving;
  times_.state_since_ns = t_ns;
  ++still_info.transitions;
  result.state_changed = true;
}

void DeviceEstimator::Impl::EnterStill(std::int64_t t_ns) noexcept {
  // The motion ended about one detector lag before the test first said rest.
  const std::int64_t stop_ns =
      std::max(times_.motion_start_ns, times_.rest_claimed_since_ns - lag_ns);
  const double motion_s = NsToS(stop_ns - times_.motion_start_ns);
  if (config.integration.dedrift_at_stop) {
    strapdown.RemovePositionError(
        VelocityDriftPositionError(strapdown.velocity(), motion_s, NsToS(t_ns - stop_ns)));
  }
  // The tilt the motion left is measured once the rest's mean is good (CompareRest).
  levelling.EnterRest(strapdown.attitude(), motion_s);
  EnterRest(t_ns, t_ns, false);
  ++still_info.transitions;
  result.state_changed = true;
}

void DeviceEstimator::Impl::CompareRest(std::int64_t t_ns) noexcept {
  levelling.MarkCompared();
  RestStats st;
  if (!estimates.Stats(t_ns, &st)) return;
  levelling.LearnTiltDrift(st.accel_mean);
  estimates.TakeRestGravity(st);
}

void DeviceEstimator::Impl::MovingStep(const ImuSample& s, double dt_s) noexcept {
  const StrapdownModel model = Model();
  FollowTilt(strapdown.Integrate(s, dt_s, model), dt_s, model);
}

void DeviceEstimator::Impl::Publish(std::int64_t t_ns) noexcept {
  pose.t_ns = t_ns;
  pose.valid = state_ != MotionState::kUnaligned;
  pose.p_nav_m = strapdown.position();
  pose.v_nav_m_s = strapdown.velocity();
  pose.still =
      state_ == MotionState::kStill || (state_ == MotionState::kUnaligned && detector->still());
  pose.time_since_zupt_s = state_ == MotionState::kStill ? 0.0 : NsToS(t_ns - times_.last_zupt_ns);
  pose.q_nav_body =
      state_ == MotionState::kMoving ? tilt.Apply(strapdown.attitude()) : strapdown.attitude();
  still_info.state = state_;
  still_info.still = pose.still;
  still_info.statistic = detector->statistic();
  still_info.threshold = detector->threshold();
  still_info.time_in_state_s = NsToS(t_ns - times_.state_since_ns);
}

StepResult DeviceEstimator::Impl::Step(const ImuSample& s) noexcept {
  result = StepResult{};
  ++counters.received;
  const GateDecision d = gate.Check(s);
  result.verdict = d.verdict;
  if (d.verdict != SampleVerdict::kAccepted) {
    ++counters.rejected[static_cast<std::size_t>(d.verdict)];
    return result;
  }
  ++counters.accepted;
  if (d.gap) {
    // The integration cannot bridge the gap: forget the motion state, re-align at the next rest.
    ++counters.gaps;
    result.gap = true;
    ForgetMotion();
  }
  if (d.first || d.gap) times_.state_since_ns = s.t_ns;
  const double dt = d.first || d.gap ? 0.0 : d.dt_s;
  const std::uint64_t bias_sequence = estimates.bias().sequence;
  strapdown.BeginSample(s);
  detector->Update(s);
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
  if (estimates.bias().sequence != bias_sequence) {
    // A new estimate was booked; the detector judges the gyro against the bias in use.
    result.bias_updated = true;
    detector->SetGyroBias(estimates.bias().gyro_body_rad_s);
  }
  strapdown.EndSample(s, dt);
  Publish(s.t_ns);
  return result;
}

DeviceEstimator::DeviceEstimator(const EstimatorConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
DeviceEstimator::~DeviceEstimator() = default;
DeviceEstimator::DeviceEstimator(DeviceEstimator&&) noexcept = default;
DeviceEstimator& DeviceEstimator::operator=(DeviceEstimator&&) noexcept = default;

StepResult DeviceEstimator::Step(const ImuSample& sample) noexcept { return impl_->Step(sample); }
void DeviceEstimator::Reset() noexcept { impl_->Reset(); }
const PoseEstimate& DeviceEstimator::pose() const noexcept { return impl_->pose; }
const BiasEstimate& DeviceEstimator::bias() const noexcept { return impl_->estimates.bias(); }
const StillnessInfo& DeviceEstimator::stillness() const noexcept { return impl_->still_info; }
const SampleCounters& DeviceEstimator::counters() const noexcept { return impl_->counters; }
const EstimatorConfig& DeviceEstimator::config() const noexcept { return impl_->config; }
double DeviceEstimator::accel_noise_m_s2() const noexcept {
  return impl_->estimates.noise().accel_m_s2;
}
double DeviceEstimator::gyro_noise_rad_s() const noexcept {
  return impl_->estimates.noise().gyro_rad_s;
}

}  // namespace imupos::core
