// The key table: every key of the configuration, declared once, with its binding to a member of
// Config, its range, unit and sentence. Defaults are not written here: they are read from a
// default-constructed Config, whose structs declare them.
#include "spec.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "imupos/cli/parse.hpp"
#include "ros2_names.hpp"
#include "values.hpp"

namespace imupos::config::detail {
namespace {

struct Range {
  std::optional<Bound> min;
  std::optional<Bound> max;
};

Range Above(double value) { return {Bound{value, false}, std::nullopt}; }
Range AtLeast(double value) { return {Bound{value, true}, std::nullopt}; }
Range Between(double min, double max) { return {Bound{min, true}, Bound{max, true}}; }

bool InRange(double value, const Range& range) {
  if (range.min && (range.min->inclusive ? value < range.min->value : value <= range.min->value)) {
    return false;
  }
  if (range.max && (range.max->inclusive ? value > range.max->value : value >= range.max->value)) {
    return false;
  }
  return true;
}

Entry Describe(const char* key, ValueType type, const char* unit, const char* text) {
  Entry entry;
  entry.spec.key = key;
  entry.spec.type = type;
  entry.spec.unit = unit;
  entry.spec.text = text;
  return entry;
}

void SetRange(const Range& range, Entry* entry) {
  entry->spec.min = range.min;
  entry->spec.max = range.max;
  entry->own_range = RangeText(range.min, range.max);
  entry->spec.range = entry->own_range;
}

// `section` maps a Config (const or not) to the struct that holds `member`.
template <class SectionOf, class S>
Entry Real(const char* key, SectionOf section, double S::*member, const Range& range,
           const char* unit, const char* text) {
  Entry entry = Describe(key, ValueType::kReal, unit, text);
  SetRange(range, &entry);
  entry.type_rule = "must be a number";
  const std::string range_rule = RangeRule(range.min, range.max, unit);
  entry.parse = [section, member, range, range_rule](const std::string& value, bool quoted,
                                                     Config& config) -> std::optional<std::string> {
    const RealText real = quoted ? RealText{} : ParseReal(value);
    if (real.kind == RealText::Kind::kNotANumber) return "must be a number";
    if (real.kind == RealText::Kind::kOutOfDouble || !std::isfinite(real.value)) {
      return "must be a finite number";
    }
    if (!InRange(real.value, range)) return range_rule;
    section(config).*member = real.value;
    return std::nullopt;
  };
  entry.format = [section, member](const Config& config) {
    return FormatReal(section(config).*member);
  };
  entry.equal = [section, member](const Config& a, const Config& b) {
    return section(a).*member == section(b).*member;
  };
  return entry;
}

template <class SectionOf, class S>
Entry Integer(const char* key, SectionOf section, std::int32_t S::*member, const Range& range,
              const char* unit, const char* text) {
  Entry entry = Describe(key, ValueType::kInteger, unit, text);
  SetRange(range, &entry);
  entry.type_rule = "must be an integer";
  const std::string range_rule = RangeRule(range.min, range.max, unit);
  entry.parse = [section, member, range, range_rule](const std::string& value, bool quoted,
                                                     Config& config) -> std::optional<std::string> {
    bool overflow = false;
    const std::optional<std::int64_t> integer =
        quoted ? std::nullopt : ParseInteger(value, &overflow);
    if (overflow) return range_rule;
    if (!integer) return "must be an integer";
    constexpr auto kLowest = std::numeric_limits<std::int32_t>::min();
    constexpr auto kHighest = std::numeric_limits<std::int32_t>::max();
    if (*integer < kLowest || *integer > kHighest ||
        !InRange(static_cast<double>(*integer), range)) {
      return range_rule;
    }
    section(config).*member = static_cast<std::int32_t>(*integer);
    return std::nullopt;
  };
  entry.format = [section, member](const Config& config) {
    return std::to_string(section(config).*member);
  };
  entry.equal = [section, member](const Config& a, const Config& b) {
    return section(a).*member == section(b).*member;
  };
  return entry;
}

template <class SectionOf, class S>
Entry Bool(const char* key, SectionOf section, bool S::*member, const char* text) {
  Entry entry = Describe(key, ValueType::kBool, "", text);
  entry.own_range = "true | false";
  entry.spec.range = entry.own_range;
  entry.type_rule = "must be true or false";
  entry.parse = [section, member](const std::string& value, bool quoted,
                                  Config& config) -> std::optional<std::string> {
    const std::optional<bool> flag = quoted ? std::nullopt : ParseBool(value);
    if (!flag) return "must be true or false";
    section(config).*member = *flag;
    return std::nullopt;
  };
  entry.format = [section, member](const Config& config) -> std::string {
    return section(config).*member ? "true" : "false";
  };
  entry.equal = [section, member](const Config& a, const Config& b) {
    return section(a).*member == section(b).*member;
  };
  return entry;
}

// Free text; `range` says what the text is ("a file path, or empty").
template <class SectionOf, class S>
Entry Text(const char* key, SectionOf section, std::string S::*member, const char* range,
           const char* text) {
  Entry entry = Describe(key, ValueType::kString, "", text);
  entry.own_range = range;
  entry.spec.range = entry.own_range;
  entry.type_rule = "must be text";
  entry.parse = [section, member](const std::string& value, bool /*quoted*/,
                                  Config& config) -> std::optional<std::string> {
    section(config).*member = value;
    return std::nullopt;
  };
  entry.format = [section, member](const Config& config) {
    return QuoteString(section(config).*member);
  };
  entry.equal = [section, member](const Config& a, const Config& b) {
    return section(a).*member == section(b).*member;
  };
  return entry;
}

// A name: lower-case letters, digits and '_', not empty (it becomes part of another name, e.g.
// a Fast DDS profile name).
template <class SectionOf, class S>
Entry Identifier(const char* key, SectionOf section, std::string S::*member, const char* text) {
  Entry entry = Text(key, section, member, "a name of a-z, 0-9 and _", text);
  entry.parse = [section, member](const std::string& value, bool /*quoted*/,
                                  Config& config) -> std::optional<std::string> {
    const bool ok =
        !value.empty() &&
        value.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
    if (!ok) return "must be a name of a-z, 0-9 and _";
    section(config).*member = value;
    return std::nullopt;
  };
  return entry;
}

// Text that must pass `valid` (which returns the rule broken, or nullopt).
template <class SectionOf, class S, class Valid>
Entry CheckedText(const char* key, SectionOf section, std::string S::*member, const char* range,
                  Valid valid, const char* text) {
  Entry entry = Text(key, section, member, range, text);
  entry.parse = [section, member, valid](const std::string& value, bool /*quoted*/,
                                         Config& config) -> std::optional<std::string> {
    if (std::optional<std::string> broken = valid(value)) return broken;
    section(config).*member = value;
    return std::nullopt;
  };
  return entry;
}

// One of a fixed set of names, each standing for a value of the member's type.
template <class SectionOf, class S, class T>
Entry Choice(const char* key, SectionOf section, T S::*member,
             std::vector<std::pair<std::string, T>> options, const char* text) {
  Entry entry = Describe(key, ValueType::kChoice, "", text);
  for (const auto& option : options) {
    if (!entry.spec.choices.empty()) entry.own_range += " | ";
    entry.own_range += option.first;
    entry.spec.choices.push_back(option.first);
  }
  entry.spec.range = entry.own_range;
  entry.type_rule = "must be one of " + entry.own_range;
  entry.parse = [section, member, options, rule = entry.type_rule](
                    const std::string& value, bool /*quoted*/,
                    Config& config) -> std::optional<std::string> {
    for (const auto& option : options) {
      if (option.first == value) {
        section(config).*member = option.second;
        return std::nullopt;
      }
    }
    return rule;
  };
  entry.format = [section, member, options](const Config& config) -> std::string {
    for (const auto& option : options) {
      if (option.second == section(config).*member) return option.first;
    }
    return "(not one of the choices)";  // set in code to a value no name stands for
  };
  entry.equal = [section, member](const Config& a, const Config& b) {
    return section(a).*member == section(b).*member;
  };
  return entry;
}

std::vector<std::pair<std::string, std::string>> Names(std::vector<std::string> names) {
  std::vector<std::pair<std::string, std::string>> options;
  for (auto& name : names) options.emplace_back(name, name);
  return options;
}

constexpr auto kGate = [](auto& config) -> auto& { return config.estimator.gate; };
constexpr auto kStillness = [](auto& config) -> auto& { return config.estimator.stillness; };
constexpr auto kAlignment = [](auto& config) -> auto& { return config.estimator.alignment; };
constexpr auto kBias = [](auto& config) -> auto& { return config.estimator.bias; };
constexpr auto kAttitude = [](auto& config) -> auto& { return config.estimator.attitude; };
constexpr auto kIntegration = [](auto& config) -> auto& { return config.estimator.integration; };
constexpr auto kUncertainty = [](auto& config) -> auto& { return config.estimator.uncertainty; };
constexpr auto kMount = [](auto& config) -> auto& { return config.estimator.mount; };
constexpr auto kService = [](auto& config) -> auto& { return config.service; };
constexpr auto kRos2 = [](auto& config) -> auto& { return config.ros2; };
constexpr auto kSecurity = [](auto& config) -> auto& { return config.security; };
constexpr auto kHealth = [](auto& config) -> auto& { return config.health; };
constexpr auto kMetrics = [](auto& config) -> auto& { return config.metrics; };
constexpr auto kFleet = [](auto& config) -> auto& { return config.fleet; };

using core::AlignmentConfig;
using core::AttitudeConfig;
using core::BiasConfig;
using core::BiasEstimatorKind;
using core::DetectorKind;
using core::GateConfig;
using core::IntegrationConfig;
using core::MotionTiltModel;
using core::MountConfig;
using core::StillnessConfig;
using core::UncertaintyConfig;

std::vector<Entry> MakeEntries() {
  std::vector<Entry> entries = {
      // --- gate: which samples are accepted at all ---
      Real("gate.accel_range_m_s2", kGate, &GateConfig::accel_range_m_s2, Between(10.0, 10000.0),
           "m/s^2",
           "Largest accepted |component| of a specific-force sample; beyond it the sensor "
           "saturated or the value is corrupt."),
      Real("gate.gyro_range_rad_s", kGate, &GateConfig::gyro_range_rad_s, Between(0.1, 1000.0),
           "rad/s",
           "Largest accepted |component| of an angular-rate sample; beyond it the sensor "
           "saturated or the value is corrupt."),
      Real("gate.max_gap_s", kGate, &GateConfig::max_gap_s, Between(0.0001, 10.0), "s",
           "A time step longer than this is a gap that integration cannot bridge: the device is "
           "re-aligned at its next rest."),

      // --- stillness: when the device is at rest ---
      Choice("stillness.detector", kStillness, &StillnessConfig::detector,
             std::vector<std::pair<std::string, DetectorKind>>{
                 {core::ToString(DetectorKind::kStatistical), DetectorKind::kStatistical},
                 {core::ToString(DetectorKind::kPaper), DetectorKind::kPaper}},
             "Which stillness test decides rest: statistical (accelerometer and gyro over a "
             "window, relative to the measured noise) or paper (the seed paper's step-mean "
             "test)."),
      Real("stillness.a_dot_max_m_s2", kStillness, &StillnessConfig::a_dot_max_m_s2, Above(0),
           "m/s^2",
           "Paper detector: motion when the mean specific force of a step differs from that of "
           "the step before by more than this (the paper's nonmoving limit)."),
      Real("stillness.step_s", kStillness, &StillnessConfig::step_s, Between(0.001, 10.0), "s",
           "Paper detector: length of the steps over which the specific force is averaged "
           "before two steps are compared."),
      Bool("stillness.raise_a_dot_max_to_noise", kStillness,
           &StillnessConfig::raise_a_dot_max_to_noise,
           "Paper detector: when a_dot_max_m_s2 is below the noise of a step difference on this "
           "sensor (the 99th percentile, measured at the first rest), use that noise level "
           "instead and say so on the stillness topic; false uses the limit as configured."),
      Real("stillness.window_s", kStillness, &StillnessConfig::window_s, Between(0.001, 10.0), "s",
           "Statistical detector: length of the sliding window over which the noise-normalised "
           "accelerometer and gyro energy is averaged."),
      Real("stillness.threshold", kStillness, &StillnessConfig::threshold, Above(0), "",
           "Statistical detector: rest while the window's normalised energy stays below this "
           "multiple of its rest average (rest averages 1)."),
      Real("stillness.gyro_mean_sigmas", kStillness, &StillnessConfig::gyro_mean_sigmas, Above(0),
           "",
           "Statistical detector: the window's mean angular rate must also stay within this "
           "many standard errors of the gyro bias, so that a slow steady turn is not rest."),
      Real("stillness.gait_threshold_fraction", kStillness,
           &StillnessConfig::gait_threshold_fraction, Between(0.0, 1.0), "",
           "Statistical detector: the threshold is at least this fraction of the statistic's "
           "peak over the last stride (2 s, decaying), so that a running foot's stance, as far "
           "above a walking one's as its swing is, still counts; 0: the fixed threshold only."),
      Real("stillness.accel_noise_floor_m_s2", kStillness, &StillnessConfig::accel_noise_floor_m_s2,
           Above(0), "m/s^2",
           "Statistical detector: smallest accelerometer noise sigma used, so that a quantised "
           "or very quiet sensor does not give a zero sigma."),
      Real("stillness.gyro_noise_floor_rad_s", kStillness, &StillnessConfig::gyro_noise_floor_rad_s,
           Above(0), "rad/s",
           "Statistical detector: smallest gyro noise sigma used, so that a quantised or very "
           "quiet sensor does not give a zero sigma."),
      Real("stillness.bootstrap_accel_std_m_s2", kStillness,
           &StillnessConfig::bootstrap_accel_std_m_s2, Above(0), "m/s^2",
           "Statistical detector, before the first rest is measured: largest accelerometer "
           "standard deviation over the window that counts as rest."),
      Real("stillness.bootstrap_gyro_rad_s", kStillness, &StillnessConfig::bootstrap_gyro_rad_s,
           Above(0), "rad/s",
           "Statistical detector, before the first rest is measured: largest angular rate that "
           "counts as rest."),
      Real("stillness.min_still_s", kStillness, &StillnessConfig::min_still_s, Between(0.0, 60.0),
           "s",
           "After a motion, how long the test (either detector) must say rest before the "
           "device counts as still, so that brief pauses inside a move are not rests."),
      Real("stillness.fast_speed_m_s", kStillness, &StillnessConfig::fast_speed_m_s, Above(0),
           "m/s",
           "Estimated speed above which a claimed rest must hold for fast_min_still_s instead, "
           "since an accelerometer cannot tell constant velocity from rest."),
      Real("stillness.fast_min_still_s", kStillness, &StillnessConfig::fast_min_still_s,
           Between(0.0, 60.0), "s",
           "How long a rest claimed above fast_speed_m_s must hold before the device counts as "
           "still, so that the middle of a smooth move is not a stop."),
      Real("stillness.horizontal_accel_limit_m_s2", kStillness,
           &StillnessConfig::horizontal_accel_limit_m_s2, Above(0), "m/s^2",
           "Statistical detector: largest horizontal part of the window-mean specific force, "
           "rotated to nav by the gyro attitude, that still counts as rest."),
      Real("stillness.tilt_drift_allowance_rad_s", kStillness,
           &StillnessConfig::tilt_drift_allowance_rad_s, AtLeast(0), "rad/s",
           "Tilt drift rate the gyro attitude may have at no angular rate. With "
           "attitude.gyro_rate_error_fraction of the rates turned through it makes the tilt "
           "budget: the most tilt the gyro may have drifted since the attitude was last levelled. "
           "The statistical detector's horizontal limit grows by g sin(budget); a stop whose "
           "tilt is larger than the budget teaches no motion tilt drift."),
      Real("stillness.steady_force_still_s", kStillness, &StillnessConfig::steady_force_still_s,
           Between(0.001, 60.0), "s",
           "Statistical detector: during motion, a window test that says rest while the "
           "horizontal force stays constant this long is believed (a rest seen through a tilt "
           "error)."),
      Bool("stillness.zero_velocity_while_turning", kStillness,
           &StillnessConfig::zero_velocity_while_turning,
           "Statistical detector: until a motion's estimated speed first exceeds "
           "turning_max_speed_m_s, a sample on which the gyro shows a turn below "
           "turning_max_rate_rad_s while the accelerometer alone looks like rest and the force is "
           "near vertical in nav is a zero-velocity update (a hand turning the device before it "
           "moves it)."),
      Real("stillness.turning_max_rate_rad_s", kStillness, &StillnessConfig::turning_max_rate_rad_s,
           Above(0), "rad/s",
           "Largest window-mean angular rate (less the gyro bias) of a turn in place that is "
           "taken as zero velocity."),
      Real("stillness.turning_max_speed_m_s", kStillness, &StillnessConfig::turning_max_speed_m_s,
           Above(0), "m/s",
           "Once a motion's estimated speed exceeds this, it translates: no turn in place is "
           "taken as zero velocity until the next rest."),
      Real("stillness.t_stop_max_s", kStillness, &StillnessConfig::t_stop_max_s,
           Between(0.001, 3600.0), "s",
           "Time still before a bias is taken (the paper's t_stopMax)."),

      // --- alignment: the first roll, pitch and |g| ---
      Real("alignment.rest_s", kAlignment, &AlignmentConfig::rest_s, Between(0.01, 60.0), "s",
           "Rest needed before the first alignment, which takes roll, pitch and |g| from the "
           "mean specific force over it, and the sensor noise the stillness thresholds are "
           "scaled by. Short, so that a device moved soon after it starts (a headset put on, a "
           "foot already walking) aligns from the little rest it has; the biases are refined at "
           "every later rest of t_stop_max_s."),

      // --- bias: taken at each rest ---
      Integer("bias.rest_window", kBias, &BiasConfig::rest_window, Between(1, 1000000), "samples",
              "Number of most recent still samples that give the biases, by median or clipped "
              "mean (the paper's N)."),
      Choice("bias.estimator", kBias, &BiasConfig::estimator,
             std::vector<std::pair<std::string, BiasEstimatorKind>>{
                 {core::ToString(BiasEstimatorKind::kClippedMean), BiasEstimatorKind::kClippedMean},
                 {core::ToString(BiasEstimatorKind::kMedian), BiasEstimatorKind::kMedian}},
             "How a rest's samples give the biases: clipped_mean (the mean of the samples within "
             "4 robust spreads of the median) or median (the seed paper's)."),
      Real("bias.max_spread_ratio", kBias, &BiasConfig::max_spread_ratio, Above(0), "",
           "A rest whose robust spread exceeds this multiple of the first-rest noise is not "
           "trusted for a bias."),
      Real("bias.max_gyro_change_rad_s", kBias, &BiasConfig::max_gyro_change_rad_s,
           Between(0.0, 10.0), "rad/s",
           "A rest whose gyro centre differs from the bias in use by more than this (beyond both "
           "estimates' standard errors) is a slow rotation, not a bias change, and is not taken "
           "for the gyro bias."),

      // --- attitude ---
      Real("attitude.relevel_time_constant_s", kAttitude, &AttitudeConfig::relevel_time_constant_s,
           Between(0.0, 3600.0), "s",
           "While still, time constant with which roll and pitch are pulled toward gravity (0: "
           "reset at once)."),
      Real("attitude.relevel_hold_s", kAttitude, &AttitudeConfig::relevel_hold_s,
           Between(0.0, 10.0), "s",
           "After a stop, roll and pitch are left to the gyro this long before the pull toward "
           "gravity starts."),
      Real("attitude.relevel_max_time_constant_s", kAttitude,
           &AttitudeConfig::relevel_max_time_constant_s, Between(0.0, 3600.0), "s",
           "As a rest ages, the pull toward gravity slows from relevel_time_constant_s, at most "
           "to this time constant."),
      Real("attitude.tilt_lowpass_time_constant_s", kAttitude,
           &AttitudeConfig::tilt_lowpass_time_constant_s, Between(0.0, 3600.0), "s",
           "During motion, time constant of the accelerometer low-pass in a gyro-stabilised "
           "frame that the published tilt follows (0: off; position never uses it)."),
      Real("attitude.gyro_rate_error_fraction", kAttitude,
           &AttitudeConfig::gyro_rate_error_fraction, Between(0.0, 1.0), "",
           "During motion, the published tilt may move away from the gyro attitude as fast as "
           "the gyro's tilt can drift: the standard error of its bias plus this fraction of the "
           "angular rate (scale-factor and axis-misalignment error)."),
      Real("attitude.tilt_correction_max_rate_rad_s", kAttitude,
           &AttitudeConfig::tilt_correction_max_rate_rad_s, AtLeast(0), "rad/s",
           "The published tilt may always move away from the gyro attitude at least this fast."),
      Bool("attitude.learn_motion_tilt_drift", kAttitude, &AttitudeConfig::learn_motion_tilt_drift,
           "Learn from the tilt each motion leaves at the next rest (the gravity mismatch) and "
           "remove it during later motions, as motion_tilt_model takes it."),
      Choice("attitude.motion_tilt_model", kAttitude, &AttitudeConfig::motion_tilt_model,
             std::vector<std::pair<std::string, MotionTiltModel>>{
                 {core::ToString(MotionTiltModel::kDrift), MotionTiltModel::kDrift},
                 {core::ToString(MotionTiltModel::kGyroErrors), MotionTiltModel::kGyroErrors}},
             "What that tilt is taken for: drift (a drift rate in nav, the tilt over the motion's "
             "duration) or gyro_errors (the gyro's scale-factor and axis-misalignment error, seen "
             "through the rates turned, and a drift at no rate, learned together by least squares "
             "over the rests)."),
      Real("attitude.tilt_drift_prior_rad_s", kAttitude, &AttitudeConfig::tilt_drift_prior_rad_s,
           Between(1e-6, 1.0), "rad/s",
           "motion_tilt_model gyro_errors: prior standard deviation of the drift at no rate (the "
           "rate errors' prior is gyro_rate_error_fraction)."),
      Real("attitude.rest_compare_s", kAttitude, &AttitudeConfig::rest_compare_s,
           Between(0.001, 60.0), "s",
           "After a motion, the rest must last this long before the tilt the motion left is "
           "measured against the rest's mean force, which also gives the rest's gravity."),

      // --- integration ---
      Bool("integration.dedrift_at_stop", kIntegration, &IntegrationConfig::dedrift_at_stop,
           "At a stop, where the true velocity is zero, remove the position error implied by the "
           "velocity error, assuming it grew linearly from the motion's restart to the moment "
           "the stop is detected."),
      Real("integration.onset_margin_s", kIntegration, &IntegrationConfig::onset_margin_s,
           Between(0.0, 1.0), "s",
           "At motion start, the integration restarts this long before the stillness test's own "
           "lag (window_s, or two step_s for the paper detector)."),
      Real("integration.level_floor_step_m", kIntegration, &IntegrationConfig::level_floor_step_m,
           Between(0.0, 1.0), "m",
           "At a stop, a height within this of the previous stop's is taken for the same level "
           "floor and the position put at that height (0: off)."),

      // --- uncertainty: what the pose's covariance grows with beside the measured noise ---
      Real("uncertainty.horizontal_accel_bias_m_s2", kUncertainty,
           &UncertaintyConfig::horizontal_accel_bias_m_s2, Between(0.0, 10.0), "m/s^2",
           "One standard deviation of a horizontal accelerometer bias, which at rest cannot be "
           "told from a tilt: the absolute tilt's uncertainty (bias / g), and an acceleration "
           "error as the device turns away from the rest's attitude. 0.1: consumer MEMS after "
           "factory trim."),
      Real("uncertainty.accel_scale_error", kUncertainty, &UncertaintyConfig::accel_scale_error,
           Between(0.0, 1.0), "",
           "One standard deviation of the accelerometer's scale-factor and axis-misalignment "
           "error, as a fraction of the acceleration. The gyro's is "
           "attitude.gyro_rate_error_fraction."),

      // --- mount: the pose published is that of the body the IMU is mounted on ---
      Real("mount.roll_deg", kMount, &MountConfig::roll_deg, Between(-180.0, 180.0), "deg",
           "The body's axes in the IMU's axes, R_imu_body = Rz(yaw) Ry(pitch) Rx(roll): roll."),
      Real("mount.pitch_deg", kMount, &MountConfig::pitch_deg, Between(-90.0, 90.0), "deg",
           "The body's axes in the IMU's axes: pitch."),
      Real("mount.yaw_deg", kMount, &MountConfig::yaw_deg, Between(-180.0, 180.0), "deg",
           "The body's axes in the IMU's axes: yaw."),
      Real("mount.lever_x_m", kMount, &MountConfig::lever_x_m, Between(-100.0, 100.0), "m",
           "The body's origin from the IMU, along the IMU's x axis."),
      Real("mount.lever_y_m", kMount, &MountConfig::lever_y_m, Between(-100.0, 100.0), "m",
           "The body's origin from the IMU, along the IMU's y axis."),
      Real("mount.lever_z_m", kMount, &MountConfig::lever_z_m, Between(-100.0, 100.0), "m",
           "The body's origin from the IMU, along the IMU's z axis."),

      // --- service: the DDS service only ---
      Integer("service.domain_id", kService, &ServiceConfig::domain_id,
              Between(0, cli::kMaxDomainId), "", "DDS domain the service joins."),
      Text("service.qos_profile_file", kService, &ServiceConfig::qos_profile_file,
           "a file path, or empty",
           "Fast DDS XML QoS profile file; empty: the shipped config/imupos_qos.xml."),
      Identifier("service.dds_profile", kService, &ServiceConfig::dds_profile,
                 "Where the service's DDS traffic may go: the participant profile "
                 "imupos_participant_<name> of the QoS file. Shipped: network (shared memory and "
                 "UDP on every interface), network_udp (UDP only, for containers), loopback and "
                 "loopback_udp (this host only: tests, benchmarks, a one-machine demo)."),
      CheckedText(
          "service.dds_interfaces", kService, &ServiceConfig::dds_interfaces,
          "IPv4 addresses of this host, comma-separated, or empty",
          [](const std::string& value) -> std::optional<std::string> {
            std::vector<std::string> addresses;
            const std::string broken = cli::ParseInterfaceAddresses(value, &addresses);
            if (broken.empty()) return std::nullopt;
            return "must be " + cli::InterfaceAddressesRule() + ": " + broken;
          },
          "The only interfaces the service's DDS traffic over UDP may use, by address "
          "(192.168.1.20, 127.0.0.1): no UDP socket is bound, no multicast group joined and no "
          "locator announced on any other; shared memory is not affected. Applies to a profile "
          "whose UDPv4 transport has no allow-list of its own (network, network_udp); each "
          "address must be on an interface of this host when the service starts. Empty: the "
          "profile's own choice (network: every interface)."),
      Integer("service.ownership_strength", kService, &ServiceConfig::ownership_strength,
              Between(0, 1000000), "",
              "DDS ownership strength of the service's pose, bias and stillness writers: of "
              "several services on one domain, subscribers take each device's outputs from the "
              "strongest one alive (hot standby; equal strengths: the lower writer GUID)."),
      Real("service.liveliness_lease_s", kService, &ServiceConfig::liveliness_lease_s,
           Between(0.02, 3600.0), "s",
           "Liveliness lease the service's pose, bias and stillness writers promise, asserted "
           "every quarter of it: a service that dies is passed over for the next strongest once "
           "the subscribers' own lease runs out; the service refuses a lease longer than its QoS "
           "file's reader profiles ask for, whose readers would not match."),
      Integer("service.queue_capacity", kService, &ServiceConfig::queue_capacity,
              Between(16, 4194304), "readings",
              "Readings the hand-over queue between the DDS threads and the worker holds; a device "
              "may hold an equal share of it (capacity / (devices with readings queued + 1))."),
      Integer(
          "service.worker_spin_us", kService, &ServiceConfig::worker_spin_us, Between(0, 10000),
          "us",
          "When the hand-over queue is empty the worker keeps polling it this long before it "
          "sleeps: a reading that comes meanwhile is taken without a thread wake-up (lower "
          "latency), at the cost of a core busy for up to this long after each pass. It helps only "
          "when it covers the gap between readings (1000 at 1 kHz: docs/performance.md); a "
          "shorter spin runs out and takes CPU from the DDS threads. 0: it sleeps at once."),
      Bool("service.step_on_receive", kService, &ServiceConfig::step_on_receive,
           "When the worker is idle (between passes, nothing queued or in its hands), a reading of "
           "a device already held is stepped on the DDS receive thread that brought it and its "
           "pose written from there: no thread hand-off, so no wake-up on the way (lower latency "
           "for a few devices). Whenever the worker is busy, and for a new device, a reading is "
           "queued as without it, so under load nothing changes. false: every reading goes through "
           "the hand-over queue."),
      Integer("service.max_devices", kService, &ServiceConfig::max_devices, Between(1, 100000),
              "devices", "Largest number of devices served at once, each with its own estimator."),
      Real("service.device_memory_mb", kService, &ServiceConfig::device_memory_mb,
           Between(0.01, 4096.0), "MiB",
           "Memory one device's estimator may hold: its windows (stillness.window_s, "
           "bias.rest_window) are sized at start and checked against it, so that max_devices "
           "estimators fit the host."),
      Real("service.writer_takeover_s", kService, &ServiceConfig::writer_takeover_s,
           Between(0.0, 86400.0), "s",
           "A device's readings come from one writer, its owner: another writer's readings are "
           "refused and counted while the owner has sent within this long; after that (or at once "
           "when the owner's writer left DDS) the other writer takes the device over."),
      Text("service.state_dir", kService, &ServiceConfig::state_dir, "a directory path, or empty",
           "Where each device's learned state (noise, biases, heading, position, last sequence "
           "number) is kept across restarts, one file per device written atomically; a restarted "
           "service resumes a device from it. Empty: nothing is kept."),
      Real("service.state_save_period_s", kService, &ServiceConfig::state_save_period_s,
           Between(0.05, 3600.0), "s",
           "A device's learned state is written at most this often (and when it is released or "
           "the service stops)."),
      Real("service.state_max_age_s", kService, &ServiceConfig::state_max_age_s, Between(0.0, 1e6),
           "s", "A saved state older than this is not used: the device starts over."),
      Real("service.stale_after_s", kService, &ServiceConfig::stale_after_s, Between(0.01, 86400.0),
           "s", "A device silent this long is reported stale."),
      Real("service.release_after_s", kService, &ServiceConfig::release_after_s,
           Between(0.01, 604800.0), "s",
           "A device silent this long is released and its estimator freed."),
      Real("service.pose_rate_hz", kService, &ServiceConfig::pose_rate_hz, Between(0.0, 4000.0),
           "Hz",
           "Poses published per second and device (0: a pose for every accepted sample; else at "
           "least 0.01)."),
      Choice("service.pose_output", kService, &ServiceConfig::pose_output,
             Names({"pose", "pose_batch", "both"}),
             "Where poses go: pose (imupos/pose, a message per pose), pose_batch "
             "(imupos/pose_batch, a device's consecutive poses per message: far fewer messages "
             "for many devices at high rates) or both."),
      Integer("service.pose_batch_max", kService, &ServiceConfig::pose_batch_max, Between(1, 64),
              "",
              "Poses per imupos/pose_batch message at most; a batch also goes out as soon as "
              "the service has no more readings queued, so it never waits for readings."),
      Real("service.status_period_s", kService, &ServiceConfig::status_period_s,
           Between(0.01, 3600.0), "s", "Period of the status topic."),
      Choice("service.log_level", kService, &ServiceConfig::log_level,
             Names({"error", "warn", "info", "debug"}),
             "Least severe log messages written: error, warn, info or debug."),

      // --- ros2: ROS 2 interoperability of the service (docs/ros2.md) ---
      Bool("ros2.enabled", kRos2, &Ros2Config::enabled,
           "Whether the service also reads sensor_msgs/Imu and writes nav_msgs/Odometry and "
           "geometry_msgs/PoseStamped on ROS 2 topic and type names, for the devices of "
           "ros2.devices (which must then name at least one)."),
      CheckedText(
          "ros2.namespace", kRos2, &Ros2Config::ros_namespace,
          "a ROS name (tokens of letters, digits and _ joined by /), or empty",
          [](const std::string& value) -> std::optional<std::string> {
            if (IsRosNamespace(value)) return std::nullopt;
            return "must be a ROS name (tokens of letters, digits and _ joined by /), or empty";
          },
          "ROS namespace of the topics: a device's are /<namespace>/<device>/imu, .../odom and "
          ".../pose (empty: /<device>/...)."),
      CheckedText(
          "ros2.devices", kRos2, &Ros2Config::devices,
          "device ids, comma-separated, each optionally =<ROS topic>",
          [](const std::string& value) -> std::optional<std::string> {
            Ros2Config probe;
            probe.ros_namespace = "";
            probe.devices = value;
            std::string error;
            Ros2Devices(probe, &error);
            if (error.empty()) return std::nullopt;
            return "must be device ids, comma-separated, each optionally =<ROS topic>: " + error;
          },
          "The devices served over ROS 2, comma-separated (imu0, imu1): each reads "
          "sensor_msgs/Imu from /<namespace>/<device>/imu, or from the topic given as "
          "imu0=/camera/imu (a relative one is under the namespace), and writes its odom and "
          "pose; a device may also be fed on imupos/imu."),
      CheckedText(
          "ros2.frame_id", kRos2, &Ros2Config::frame_id, "text without white space, not empty",
          [](const std::string& value) -> std::optional<std::string> {
            if (IsFrameId(value)) return std::nullopt;
            return "must be text without white space, not empty";
          },
          "header.frame_id of the odom and pose outputs: the nav frame (z up, x the start "
          "heading); {device} is replaced by the device id."),
      CheckedText(
          "ros2.child_frame_id", kRos2, &Ros2Config::child_frame_id,
          "text without white space, not empty",
          [](const std::string& value) -> std::optional<std::string> {
            if (IsFrameId(value)) return std::nullopt;
            return "must be text without white space, not empty";
          },
          "child_frame_id of the odom output: the body (sensor) frame, in which its twist is "
          "given; {device} is replaced by the device id."),
      Real("ros2.angular_rate_var_rad2_s2", kRos2, &Ros2Config::angular_rate_var_rad2_s2,
           Between(0.0, 100.0), "rad^2/s^2",
           "Variance of each axis of the angular rate in the odom output's twist covariance "
           "(the estimator models no rate uncertainty): 1e-4 is a 0.01 rad/s standard deviation, "
           "an uncalibrated MEMS gyro's bias."),

      // --- security: DDS Security of the service's participant (docs/security.md) ---
      Bool("security.enabled", kSecurity, &SecurityConfig::enabled,
           "Whether the service's participant uses DDS Security (authentication, access control "
           "and encryption with the files below, which must then all be readable): only "
           "participants with a certificate of the identity CA and permissions signed by the "
           "permissions CA match it."),
      Text("security.identity_ca", kSecurity, &SecurityConfig::identity_ca, "a file path, or empty",
           "PEM certificate of the CA that signs the participants' identities "
           "(scripts/security.sh: DIR/identity_ca.pem)."),
      Text("security.identity_certificate", kSecurity, &SecurityConfig::identity_certificate,
           "a file path, or empty",
           "PEM certificate of the service's identity, signed by the identity CA "
           "(DIR/service/cert.pem)."),
      Text("security.private_key", kSecurity, &SecurityConfig::private_key, "a file path, or empty",
           "PEM private key of that certificate, without passphrase (DIR/service/key.pem): the "
           "service's secret."),
      Text("security.permissions_ca", kSecurity, &SecurityConfig::permissions_ca,
           "a file path, or empty",
           "PEM certificate of the CA that signs the governance and the permissions "
           "(DIR/permissions_ca.pem); Fast DDS 2.9.1 wants it apart from the identity CA."),
      Text("security.governance", kSecurity, &SecurityConfig::governance, "a file path, or empty",
           "S/MIME-signed governance document: what the domain protects (DIR/governance.p7s)."),
      Text("security.permissions", kSecurity, &SecurityConfig::permissions, "a file path, or empty",
           "S/MIME-signed permissions of the service: the topics it may publish and read "
           "(DIR/service/permissions.p7s)."),
      Bool("security.bind_device_ids", kSecurity, &SecurityConfig::bind_device_ids,
           "Whether, with security.enabled, a reading on imupos/imu or imupos/imu_batch is "
           "refused (and counted in the status) unless its device_id is the one its writer's "
           "partition device/<id> names: scripts/security.sh grants each device identity its own "
           "partition only, so a device cannot write another's readings. A writer in no "
           "device/ partition is not bound (only an identity granted such a partition can make "
           "one)."),

      // --- health: liveness and readiness files for a health check (docs/operations.md) ---
      Text("health.heartbeat_file", kHealth, &HealthConfig::heartbeat_file, "a file path, or empty",
           "Liveness: the worker thread rewrites this file every health.heartbeat_period_s with "
           "the time (CLOCK_BOOTTIME, ms) and the service's pid, and removes it at a clean stop; "
           "a stale file means the worker is stuck or the service gone. Empty: none."),
      Real("health.heartbeat_period_s", kHealth, &HealthConfig::heartbeat_period_s,
           Between(0.05, 60.0), "s", "How often the worker rewrites health.heartbeat_file."),
      Text("health.ready_file", kHealth, &HealthConfig::ready_file, "a file path, or empty",
           "Readiness: written (with the pid) once the DDS participant is up and the first "
           "status is published, removed at a clean stop. Empty: none."),

      // --- metrics: a Prometheus endpoint (docs/operations.md) ---
      Bool("metrics.enabled", kMetrics, &MetricsConfig::enabled,
           "Whether the service serves Prometheus metrics over HTTP at metrics.listen: the "
           "status counters per device and service-wide, queue depth, the worker's latency "
           "histogram and publish errors."),
      CheckedText(
          "metrics.listen", kMetrics, &MetricsConfig::listen, "address:port",
          [](const std::string& value) -> std::optional<std::string> {
            const std::size_t colon = value.rfind(':');
            long port = 0;
            if (colon == std::string::npos || colon == 0 ||
                !cli::ParseInt(value.substr(colon + 1), 0, 65535, &port)) {
              return "must be address:port (port in [0, 65535])";
            }
            return std::nullopt;
          },
          "Where the metrics endpoint listens (HTTP, path /metrics): 127.0.0.1:9464 (loopback, "
          "the default) keeps it on this host; 0.0.0.0:9464 serves every interface; port 0: one "
          "the "
          "system picks (logged)."),

      // --- fleet: many services sharing the devices (docs/scaling.md) ---
      Bool("fleet.enabled", kFleet, &FleetConfig::enabled,
           "Whether this service shares the devices with the other members of its fleet: each "
           "reads only the readings of the device-id buckets it owns (a content-filtered topic), "
           "the owners chosen by rendezvous hashing over the live members' service ids; off: it "
           "serves every device."),
      CheckedText(
          "fleet.name", kFleet, &FleetConfig::name, "1 to 31 characters",
          [](const std::string& value) -> std::optional<std::string> {
            if (value.empty() || value.size() > 31) return "must be 1 to 31 characters";
            return std::nullopt;
          },
          "The fleet this service is a member of: heartbeats of another fleet's members on the "
          "same domain are ignored."),
      Integer("fleet.buckets", kFleet, &FleetConfig::buckets, Between(1, 256), "buckets",
              "Buckets the device ids are hashed into, the unit of ownership: every member must "
              "use the same number (a member announcing another is logged and left out); a few "
              "times the most members expected keeps the shares even."),
      Real("fleet.heartbeat_period_s", kFleet, &FleetConfig::heartbeat_period_s,
           Between(0.02, 10.0), "s", "How often the service announces itself on imupos/fleet."),
      Real("fleet.lease_s", kFleet, &FleetConfig::lease_s, Between(0.05, 60.0), "s",
           "A member with no heartbeat for this long is gone and its buckets go to the others: "
           "the longest a killed member's devices go unserved, besides the takeover itself."),
      Real("fleet.handoff_s", kFleet, &FleetConfig::handoff_s, Between(0.0, 10.0), "s",
           "How long a member keeps serving a bucket it lost to a new member, so that the new "
           "owner reads before the old one stops: a brief overlap rather than a hole."),
  };
  const Config defaults{};
  for (Entry& entry : entries) entry.spec.default_value = entry.format(defaults);
  return entries;
}

std::vector<CrossRule> MakeCrossRules() {
  return {
      {"service.release_after_s", ">=", "service.stale_after_s",
       [](const Config& config) {
         return config.service.release_after_s >= config.service.stale_after_s;
       }},
      // Two heartbeats per lease: one lost heartbeat does not end a membership.
      {"fleet.lease_s", ">= 2 x", "fleet.heartbeat_period_s",
       [](const Config& config) {
         return config.fleet.lease_s >= 2.0 * config.fleet.heartbeat_period_s;
       }},
  };
}

std::vector<RenamedKey> MakeRenamedKeys() {
  return {
      // It sets the window of the clipped mean (the default) as well as the median's.
      {"bias.median_window", "bias.rest_window"},
  };
}

}  // namespace

const std::vector<RenamedKey>& RenamedKeys() {
  static const auto& renamed = *new std::vector<RenamedKey>(MakeRenamedKeys());
  return renamed;
}

const RenamedKey* FindRenamed(const std::string& old_key) {
  for (const RenamedKey& renamed : RenamedKeys()) {
    if (renamed.old_key == old_key) return &renamed;
  }
  return nullptr;
}

const std::vector<CrossRule>& CrossRules() {
  static const auto& rules = *new std::vector<CrossRule>(MakeCrossRules());
  return rules;
}

const std::vector<Entry>& Entries() {
  static const auto& entries = *new std::vector<Entry>([] {
    std::vector<Entry> made = MakeEntries();
    // The range a reader sees includes the rules between keys.
    for (const CrossRule& rule : CrossRules()) {
      for (Entry& entry : made) {
        if (entry.spec.key == rule.key)
          entry.spec.range += ", " + rule.relation + " " + rule.other_key;
      }
    }
    return made;
  }());
  return entries;
}

const Entry* FindEntry(const std::string& key) {
  for (const Entry& entry : Entries()) {
    if (entry.spec.key == key) return &entry;
  }
  return nullptr;
}

}  // namespace imupos::config::detail

namespace imupos::config {

const std::vector<KeySpec>& Spec() {
  static const auto& spec = *new std::vector<KeySpec>([] {
    std::vector<KeySpec> specs;
    for (const detail::Entry& entry : detail::Entries()) specs.push_back(entry.spec);
    return specs;
  }());
  return spec;
}

std::optional<std::string> FormatValue(const Config& config, const std::string& key) {
  const detail::Entry* entry = detail::FindEntry(key);
  if (entry == nullptr) return std::nullopt;
  return entry->format(config);
}

bool operator==(const Config& a, const Config& b) {
  for (const detail::Entry& entry : detail::Entries()) {
    if (!entry.equal(a, b)) return false;
  }
  return true;
}

bool operator!=(const Config& a, const Config& b) { return !(a == b); }

std::vector<std::string> DdsInterfaces(const ServiceConfig& service) {
  std::vector<std::string> addresses;
  if (!cli::ParseInterfaceAddresses(service.dds_interfaces, &addresses).empty()) return {};
  return addresses;
}

}  // namespace imupos::config
