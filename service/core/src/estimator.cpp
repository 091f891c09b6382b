#include "imupos/core/estimator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "imupos/core/attitude.hpp"
#include "imupos/core/force_gates.hpp"
#include "imupos/core/rest_detector.hpp"
#include "imupos/core/rest_window.hpp"
#include "imupos/core/sample_gate.hpp"

namespace imupos::core {
namespace {

// Motions shorter than this say too little about tilt drift to learn from.
constexpr double kMinMotionForDriftS = 0.5;
// Share of each new tilt-drift measurement taken into the carried estimate.
constexpr double kDriftGain = 0.5;

}  // namespace

class DeviceEstimator::Impl {
 public:
  explicit Impl(const EstimatorConfig& c)
      : config(c),
        gate(c.gate),
        detector(MakeRestDetector(c.stillness)),
        gates(c.stillness, detector->force_gates_apply()),
        rest(static_cast<std::size_t>(std::max(c.bias.median_window, 1))),
        history(static_cast<std::size_t>(
                    std::ceil((detector->lag_s() + c.integration.onset_margin_s) * kMaxRateHz)) +
                4) {
    Reset();
  }

  void Reset() noexcept {
    gate.Reset();
    detector->Reset();
    rest.Clear();
    hist_head = hist_count = 0;
    counters = SampleCounters{};
    pose = PoseEstimate{};
    bias = BiasEstimate{};
    still_info = StillnessInfo{};
    ever_aligned = false;
    accel_noise = gyro_noise = 0.0;
    gravity = 0.0;
    relevel_slowest_s = config.attitude.relevel_max_time_constant_s;
    gyro_bias_sigma_rad_s = 0.0;
    ClearMotionState();
    p.setZero();
    q_int.setIdentity();
    drift_rate_nav.setZero();
    tilt_drift_rate_rad_s = 0.0;
  }

  StepResult Step(const ImuSample& s) noexcept;

  // --- helpers ---
  void ClearMotionState() noexcept {
    state = MotionState::kUnaligned;
    v.setZero();
    a_prev.setZero();
    raw_still_since_ns = -1;
    state_since_ns = 0;
    last_zupt_ns = 0;
    motion_start_ns = 0;
    rest_start_ns = 0;
    rest_pushes_since_bias = 0;
    gates.Reset();
    have_prev = false;
    g_lowpass.setZero();
    tilt_corr.setZero();
    rest_compared = true;
    rest_has_estimate = false;
    last_motion_s = 0.0;
    q_rest_entry.setIdentity();
  }
  struct HistEntry {
    ImuSample s;
    double dt_s;
    Eigen::Quaterniond q_before;  // integration attitude before this sample was applied
  };
  void PushHistory(const ImuSample& s, double dt_s, const Eigen::Quaterniond& q_before) noexcept {
    history[hist_head] = HistEntry{s, dt_s, q_before};
    hist_head = (hist_head + 1) % history.size();
    if (hist_count < history.size()) ++hist_count;
  }
  // The rest's centre value per axis, by the configured estimator (bias.estimator).
  const Eigen::Vector3d& GyroBias(const RestStats& st) const noexcept {
    return config.bias.estimator == BiasEstimatorKind::kMedian ? st.gyro_median
                                                               : st.gyro_clipped_mean;
  }
  const Eigen::Vector3d& AccelCentre(const RestStats& st) const noexcept {
    return config.bias.estimator == BiasEstimatorKind::kMedian ? st.accel_median
                                                               : st.accel_clipped_mean;
  }
  Eigen::Vector3d ReferenceForceNav() const noexcept {
    return Eigen::Vector3d(0.0, 0.0, gravity) + bias.accel_nav_m_s2;
  }
  // One strapdown step with the current biases (moving state).
  void Integrate(const ImuSample& s, double dt_s) noexcept {
    const Eigen::Vector3d w_mid = 0.5 * (w_prev + s.gyro_rad_s) - bias.gyro_body_rad_s;
    q_int = PropagateBodyRate(q_int, w_mid, dt_s);
    if (config.attitude.learn_motion_tilt_drift && drift_rate_nav.squaredNorm() > 0.0) {
      q_int = (RotationVectorToQuaternion(drift_rate_nav * dt_s) * q_int).normalized();
    }
    const Eigen::Vector3d f_nav = q_int * s.accel_m_s2;
    const Eigen::Vector3d a = f_nav - ReferenceForceNav();
    const Eigen::Vector3d v_new = v + 0.5 * (a_prev + a) * dt_s;
    p += 0.5 * (v + v_new) * dt_s;
    v = v_new;
    a_prev = a;
    if (config.attitude.tilt_lowpass_time_constant_s > 0.0) {
      const double k = std::min(1.0, dt_s / config.attitude.tilt_lowpass_time_constant_s);
      g_lowpass += k * (f_nav - g_lowpass);
      // Published tilt correction: toward the rotation that brings the low-passed force back to
      // the rest's up direction, no faster than a gyro's tilt can drift.
      const Eigen::Vector3d up = g_lowpass.normalized();
      const Eigen::Vector3d ref = ReferenceForceNav().normalized();
      const Eigen::Vector3d axis = up.cross(ref);
      const double sin_angle = axis.norm();
      const Eigen::Vector3d target =
          sin_angle > 1e-15
              ? Eigen::Vector3d(axis * (std::atan2(sin_angle, up.dot(ref)) / sin_angle))
              : Eigen::Vector3d::Zero();
      Eigen::Vector3d step = target - tilt_corr;
      const double max_step = MaxTiltDriftRate(w_mid) * dt_s;
      if (step.norm() > max_step) step *= max_step / step.norm();
      tilt_corr += step;
    }
  }
  // How fast the gyro attitude's tilt may be drifting now, which bounds how fast the published
  // tilt may follow the accelerometer: the standard error of the gyro bias in use (its noise over
  // the bias's sample count), plus the rate errors a gyro's scale factor and axis misalignment
  // make of this angular rate, or the drift measured at this device's stops if that is larger.
  double MaxTiltDriftRate(const Eigen::Vector3d& w_body_rad_s) const noexcept {
    const double model =
        gyro_bias_sigma_rad_s + config.attitude.gyro_rate_error_fraction * w_body_rad_s.norm();
    return std::max({config.attitude.tilt_correction_max_rate_rad_s, model, tilt_drift_rate_rad_s});
  }
  // Puts a rest's gyro centre in use (estimate, detector) with its standard error.
  void UseGyroBias(const RestStats& st) noexcept {
    bias.gyro_body_rad_s = GyroBias(st);
    gyro_bias_sigma_rad_s = gyro_noise / std::sqrt(static_cast<double>(std::max(st.count, 1u)));
    detector->SetGyroBias(bias.gyro_body_rad_s);
  }
  void Align(const RestStats& st, std::int64_t t_ns) noexcept;
  // Books a new estimate from a rest's statistics (sequence, window, spreads) and applies the
  // spread checks; true when it may be used.
  bool RecordRestEstimate(const RestStats& st) noexcept;
  bool TakeBias(std::int64_t cutoff_ns) noexcept;
  void StartMotion(std::int64_t t_ns) noexcept;
  void EnterStill(std::int64_t t_ns) noexcept;
  // Pulls roll and pitch toward the window's force; levelled_s: how long this rest has been
  // levelled (its age less the hold after a stop).
  void Relevel(double dt_s, double levelled_s) noexcept;
  void CompareRest(std::int64_t t_ns) noexcept;
  void Publish(std::int64_t t_ns) noexcept;

  EstimatorConfig config;
  SampleGate gate;
  std::unique_ptr<RestDetector> detector;
  ForceGates gates;
  RestWindow rest;
  std::vector<HistEntry> history;
  std::size_t hist_head = 0, hist_count = 0;

  SampleCounters counters;
  PoseEstimate pose;
  BiasEstimate bias;
  StillnessInfo still_info;
  bool ever_aligned = false;
  double accel_noise = 0.0, gyro_noise = 0.0, gravity = 0.0;
  double relevel_slowest_s = 0.0;  // the slowest re-levelling time constant (set at alignment)
  // Standard error of the gyro bias in use: its noise over the sample count of the rest that
  // gave it (not bias.sample_count, which also books the tilt comparisons and rejected rests).
  double gyro_bias_sigma_rad_s = 0.0;

  MotionState state = MotionState::kUnaligned;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev = Eigen::Vector3d::Zero(), w_prev = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_int = Eigen::Quaterniond::Identity();  // position's attitude (gyro only)
  Eigen::Vector3d drift_rate_nav = Eigen::Vector3d::Zero();   // learned tilt drift (rad/s)
  Eigen::Vector3d g_lowpass = Eigen::Vector3d::Zero();        // published tilt's reference
  Eigen::Vector3d tilt_corr = Eigen::Vector3d::Zero();        // published tilt correction (rad)
  double tilt_drift_rate_rad_s = 0.0;  // measured at stops: gravity mismatch / motion time
  bool have_prev = false;
  std::int64_t raw_still_since_ns = -1, state_since_ns = 0, last_zupt_ns = 0;
  std::int64_t motion_start_ns = 0, rest_start_ns = 0;
  std::size_t rest_pushes_since_bias = 0;
  Eigen::Quaterniond q_rest_entry = Eigen::Quaterniond::Identity();  // attitude at the stop
  bool rest_compared = true;       // this rest's tilt comparison is done (or not wanted)
  bool rest_has_estimate = false;  // a bias estimate was taken in this rest
  double last_motion_s = 0.0;      // duration of the motion that ended at this rest
  StepResult result;
};

void DeviceEstimator::Impl::Align(const RestStats& st, std::int64_t t_ns) noexcept {
  const Eigen::Quaterniond level = LevelFromGravity(st.accel_mean);
  if (ever_aligned) {
    // Re-alignment after a gap: tilt from gravity, heading and position kept from before.
    q_int = (RotationVectorToQuaternion(TiltError(q_int, st.accel_mean)) * q_int).normalized();
    ++counters.realignments;
  } else {
    q_int = level;
    p.setZero();
    accel_noise = std::sqrt(st.accel_std.squaredNorm() / 3.0);
    gyro_noise = std::sqrt(st.gyro_std.squaredNorm() / 3.0);
    gravity = st.accel_mean.norm();
    // Where the level of a rest stops averaging (see Relevel): a level filter with white
    // accelerometer noise against a gyro random walk settles at a time constant of
    // sigma_a / (g sigma_w) (per-sample sigmas at one rate; 2.3 s STIM300-class, 1.4 s
    // phone-class). The configured maximum bounds the lag behind a residual gyro bias's drift.
    relevel_slowest_s = config.attitude.relevel_max_time_constant_s;
    if (gyro_noise > 0.0 && gravity > 0.0) {
      relevel_slowest_s = std::min(relevel_slowest_s, accel_noise / (gravity * gyro_noise));
    }
    detector->SetNoise(
        accel_noise, gyro_noise, gravity,
        rest.GyroBlockMeanStd(static_cast<std::int64_t>(config.stillness.window_s * kNsPerS)));
  }
  ever_aligned = true;
  // The recent history was taken before this attitude existed: it holds for all of it (rest).
  for (std::size_t i = 0; i < hist_count; ++i) {
    history[(hist_head + history.size() - 1 - i) % history.size()].q_before = q_int;
  }
  // The alignment rest gives the first biases.
  UseGyroBias(st);
  bias.accel_nav_m_s2 = q_int * AccelCentre(st) - Eigen::Vector3d(0.0, 0.0, gravity);
  bias.accel_spread_m_s2 = st.accel_spread;
  bias.gyro_spread_rad_s = st.gyro_spread;
  bias.gravity_m_s2 = gravity;
  bias.sample_count = st.count;
  bias.window_start_ns = st.first_t_ns;
  bias.window_end_ns = st.last_t_ns;
  bias.valid = bias.accepted = true;
  bias.reject_reason = "";
  ++bias.sequence;
  state = MotionState::kStill;
  state_since_ns = t_ns;
  last_zupt_ns = t_ns;
  rest_start_ns = st.first_t_ns;
  rest_pushes_since_bias = 0;
  gates.BeginRest();
  rest_has_estimate = true;  // the alignment rest gives the first estimate
  v.setZero();
  result.aligned_now = true;
  result.bias_updated = true;
}

bool DeviceEstimator::Impl::RecordRestEstimate(const RestStats& st) noexcept {
  const double ratio = config.bias.max_spread_ratio;
  const double accel_limit = ratio * std::max(accel_noise, config.stillness.accel_noise_floor_m_s2);
  const double gyro_limit = ratio * std::max(gyro_noise, config.stillness.gyro_noise_floor_rad_s);
  ++bias.sequence;
  bias.valid = true;
  bias.sample_count = st.count;
  bias.window_start_ns = st.first_t_ns;
  bias.window_end_ns = st.last_t_ns;
  bias.accel_spread_m_s2 = st.accel_spread;
  bias.gyro_spread_rad_s = st.gyro_spread;
  result.bias_updated = true;
  if (st.accel_spread.maxCoeff() > accel_limit) {
    bias.accepted = false;
    bias.reject_reason = "accelerometer spread above bias.max_spread_ratio x rest noise";
    return false;
  }
  if (st.gyro_spread.maxCoeff() > gyro_limit) {
    bias.accepted = false;
    bias.reject_reason = "gyro spread above bias.max_spread_ratio x rest noise";
    return false;
  }
  bias.accepted = true;
  bias.reject_reason = "";
  return true;
}

bool DeviceEstimator::Impl::TakeBias(std::int64_t cutoff_ns) noexcept {
  RestStats st;
  if (!rest.Compute(cutoff_ns, kMinRestSamples, &st)) return false;
  rest_pushes_since_bias = 0;
  rest_has_estimate = true;
  if (!RecordRestEstimate(st)) return false;
  UseGyroBias(st);
  // The paper's zero bias in the nav frame: the whole rest specific force less g, taken with
  // the attitude the motion will start from.
  bias.accel_nav_m_s2 = q_int * AccelCentre(st) - Eigen::Vector3d(0.0, 0.0, gravity);
  return true;
}

void DeviceEstimator::Impl::StartMotion(std::int64_t t_ns) noexcept {
  const std::int64_t lag_ns = static_cast<std::int64_t>(detector->lag_s() * kNsPerS);
  // The window test saw no motion before one lag ago, which bounds the bias cut-off. A smooth
  // start (acceleration rising from zero) has moved the device a little before that: the
  // integration restarts a margin earlier, where extra rest samples cost only their noise.
  const std::int64_t onset_ns = t_ns - lag_ns;
  const std::int64_t restart_ns =
      onset_ns - static_cast<std::int64_t>(config.integration.onset_margin_s * kNsPerS);
  const std::size_t cap = history.size();
  const std::size_t start = (hist_head + cap - hist_count) % cap;
  std::size_t first = 0;
  while (first < hist_count && history[(start + first) % cap].s.t_ns <= restart_ns) ++first;
  // The attitude at the restart: re-levelling during the detector lag already followed the
  // motion's acceleration, so the current one would turn part of it into a tilt and a bias.
  if (first < hist_count) q_int = history[(start + first) % cap].q_before;
  // Cut-off: the biases of this rest, from samples before the motion could have begun, taken
  // with the attitude the motion starts from.
  const double still_s = NsToS(t_ns - rest_start_ns);
  if (still_s >= config.stillness.t_stop_max_s) TakeBias(onset_ns);
  rest.Clear();
  // Re-integrate the recent samples that may already be motion, from the attitude before them.
  v.setZero();
  a_prev.setZero();
  g_lowpass = ReferenceForceNav();
  tilt_corr.setZero();
  if (first < hist_count) {
    const HistEntry& e0 = history[(start + first) % cap];
    w_prev = first > 0 ? history[(start + first - 1) % cap].s.gyro_rad_s : e0.s.gyro_rad_s;
    a_prev = (first > 0 ? q_int * history[(start + first - 1) % cap].s.accel_m_s2
                        : q_int * e0.s.accel_m_s2) -
             ReferenceForceNav();
    for (std::size_t i = first; i < hist_count; ++i) {
      const HistEntry& e = history[(start + i) % cap];
      Integrate(e.s, e.dt_s);
      w_prev = e.s.gyro_rad_s;
    }
  }
  motion_start_ns = std::min(restart_ns, t_ns);
  last_zupt_ns = motion_start_ns;
  state = MotionState::kMoving;
  state_since_ns = t_ns;
  ++still_info.transitions;
  result.state_changed = true;
}

void DeviceEstimator::Impl::EnterStill(std::int64_t t_ns) noexcept {
  const std::int64_t lag_ns = static_cast<std::int64_t>(detector->lag_s() * kNsPerS);
  // The motion ended about one detector lag before the test first said rest.
  const std::int64_t stop_ns = std::max(motion_start_ns, raw_still_since_ns - lag_ns);
  last_motion_s = NsToS(stop_ns - motion_start_ns);
  if (config.integration.dedrift_at_stop) {
    // Velocity error grew from 0 at the onset to v at the stop (linear model), then stayed.
    const double since_stop_s = NsToS(t_ns - stop_ns);
    p -= v * (0.5 * last_motion_s + since_stop_s);
  }
  // The tilt the motion left is measured once the rest's mean is good (CompareRest).
  q_rest_entry = q_int;
  rest_compared = false;
  rest_has_estimate = false;
  v.setZero();
  a_prev.setZero();
  state = MotionState::kStill;
  state_since_ns = t_ns;
  rest_start_ns = t_ns;
  rest_pushes_since_bias = 0;
  gates.BeginRest();
  last_zupt_ns = t_ns;
  ++still_info.transitions;
  result.state_changed = true;
}

void DeviceEstimator::Impl::Relevel(double dt_s, double levelled_s) noexcept {
  const Eigen::Vector3d e = TiltError(q_int, detector->mean_accel());
  // The level of a device at rest does not change: as the rest ages, the pull averages over more
  // of it (a running mean once levelled_s passes the base constant), until relevel_slowest_s,
  // where the gyro's own noise walks the attitude away faster than more averaging helps.
  const double tau =
      std::max(config.attitude.relevel_time_constant_s, std::min(levelled_s, relevel_slowest_s));
  const double k = tau > 0.0 ? std::min(1.0, dt_s / tau) : 1.0;
  q_int = (RotationVectorToQuaternion(k * e) * q_int).normalized();
}

void DeviceEstimator::Impl::CompareRest(std::int64_t t_ns) noexcept {
  rest_compared = true;
  RestStats st;
  if (!rest.Compute(t_ns, kMinRestSamples, &st)) return;
  const Eigen::Vector3d& f_mean = st.accel_mean;
  if (last_motion_s >= kMinMotionForDriftS) {
    // The tilt error the gyro attitude carried into this rest, against the rest's mean force
    // (not one noisy window): how fast this device's gyro tilt really drifts in motion (what is
    // left after the learned drift is removed). It bounds how fast the published tilt may follow
    // the accelerometer, and may be learned and removed.
    Eigen::Vector3d e = TiltError(q_rest_entry, f_mean);
    e.z() = 0.0;
    const double rate = e.norm() / last_motion_s;
    tilt_drift_rate_rad_s =
        tilt_drift_rate_rad_s == 0.0
            ? rate
            : tilt_drift_rate_rad_s + kDriftGain * (rate - tilt_drift_rate_rad_s);
    if (config.attitude.learn_motion_tilt_drift) drift_rate_nav += kDriftGain * e / last_motion_s;
  }
  // The nav-frame offset that goes with this rest, published as an estimate like the rest biases:
  // the vertical remainder of its mean force. A rest too short for the bias at t_stop_max
  // still starts the next motion with its own gravity, not the last long rest's.
  if (RecordRestEstimate(st)) {
    bias.accel_nav_m_s2 = Eigen::Vector3d(0.0, 0.0, f_mean.norm() - gravity);
  }
}

void DeviceEstimator::Impl::Publish(std::int64_t t_ns) noexcept {
  pose.t_ns = t_ns;
  pose.valid = state != MotionState::kUnaligned;
  pose.p_nav_m = p;
  pose.v_nav_m_s = v;
  pose.still =
      state == MotionState::kStill || (state == MotionState::kUnaligned && detector->still());
  pose.time_since_zupt_s = state == MotionState::kStill ? 0.0 : NsToS(t_ns - last_zupt_ns);
  pose.q_nav_body = q_int;
  if (state == MotionState::kMoving && config.attitude.tilt_lowpass_time_constant_s > 0.0 &&
      g_lowpass.squaredNorm() > 0.0) {
    // Published tilt: the gyro attitude turned by the rate-limited low-pass correction.
    pose.q_nav_body = (RotationVectorToQuaternion(tilt_corr) * q_int).normalized();
  }
  still_info.state = state;
  still_info.still = pose.still;
  still_info.statistic = detector->statistic();
  still_info.threshold = detector->threshold();
  still_info.time_in_state_s = NsToS(t_ns - state_since_ns);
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
    detector->Reset();
    rest.Clear();
    hist_count = 0;
    ClearMotionState();
    state_since_ns = s.t_ns;
  }
  if (d.first) state_since_ns = s.t_ns;
  const double dt = d.first || d.gap ? 0.0 : d.dt_s;
  if (!have_prev) w_prev = s.gyro_rad_s;
  const Eigen::Quaterniond q_before = q_int;

  detector->Update(s);
  const bool raw_still = gates.Confirm(*detector, state, s.t_ns, last_zupt_ns, q_int, gravity);
  if (raw_still) {
    if (raw_still_since_ns < 0) raw_still_since_ns = s.t_ns;
  } else {
    raw_still_since_ns = -1;
  }
  const double raw_still_s = raw_still ? NsToS(s.t_ns - raw_still_since_ns) : 0.0;

  switch (state) {
    case MotionState::kUnaligned: {
      if (raw_still) {
        rest.Push(s);
      } else {
        rest.Clear();
      }
      if (raw_still &&
          raw_still_s >= std::max(config.alignment.rest_s, config.stillness.min_still_s)) {
        RestStats st;
        if (rest.Compute(s.t_ns, kMinRestSamples, &st)) Align(st, s.t_ns);
      }
      break;
    }
    case MotionState::kStill: {
      if (!raw_still) {
        StartMotion(s.t_ns);  // re-integrates the history, this sample included below
        Integrate(s, dt);
        break;
      }
      // Zero-velocity update: velocity zero, position held, attitude by gyro plus re-levelling.
      q_int = PropagateBodyRate(q_int, 0.5 * (w_prev + s.gyro_rad_s) - bias.gyro_body_rad_s, dt);
      const double still_s = NsToS(s.t_ns - rest_start_ns);
      // The stillness window cannot see the tail of a smooth deceleration: the first part of a
      // rest carries force that is no tilt, and levelling to it would add one.
      if (still_s >= config.attitude.relevel_hold_s) {
        Relevel(dt, still_s - config.attitude.relevel_hold_s);
      }
      rest.Push(s);
      ++rest_pushes_since_bias;
      gates.AddRestForce(s.accel_m_s2);
      if (!rest_compared && still_s >= config.attitude.rest_compare_s &&
          rest.size() >= kMinRestSamples) {
        CompareRest(s.t_ns);
      }
      // A new estimate each time the rest has as many new samples as the last estimate had (its
      // window doubles), then every N: a long window must not leave the published bias at the
      // alignment's one second for a whole N.
      const std::size_t refresh = std::max<std::size_t>(
          kMinRestSamples,
          std::min<std::size_t>(static_cast<std::size_t>(config.bias.median_window),
                                bias.sample_count));
      if (still_s >= config.stillness.t_stop_max_s &&
          (!rest_has_estimate || rest_pushes_since_bias >= refresh)) {
        const std::int64_t lag_ns = static_cast<std::int64_t>(detector->lag_s() * kNsPerS);
        TakeBias(s.t_ns - lag_ns);
      }
      break;
    }
    case MotionState::kMoving: {
      Integrate(s, dt);
      const double dwell_s =
          v.norm() > config.stillness.fast_speed_m_s
              ? std::max(config.stillness.min_still_s, config.stillness.fast_min_still_s)
              : config.stillness.min_still_s;
      if (raw_still && raw_still_s >= dwell_s) EnterStill(s.t_ns);
      break;
    }
  }
  PushHistory(s, dt, q_before);
  w_prev = s.gyro_rad_s;
  have_prev = true;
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
const BiasEstimate& DeviceEstimator::bias() const noexcept { return impl_->bias; }
const StillnessInfo& DeviceEstimator::stillness() const noexcept { return impl_->still_info; }
const SampleCounters& DeviceEstimator::counters() const noexcept { return impl_->counters; }
const EstimatorConfig& DeviceEstimator::config() const noexcept { return impl_->config; }
double DeviceEstimator::accel_noise_m_s2() const noexcept { return impl_->accel_noise; }
double DeviceEstimator::gyro_noise_rad_s() const noexcept { return impl_->gyro_noise; }

}  // namespace imupos::core
