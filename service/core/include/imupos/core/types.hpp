// Sample and output types owned by the estimator core. The DDS adapter and the file tools
// convert to and from these in one place each.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "imupos/core/conventions.hpp"

namespace imupos::core {

// One IMU sample in the body frame (see conventions.hpp).
struct ImuSample {
  std::int64_t t_ns = 0;
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // specific force, +g up at rest
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
};

// Why a sample was not used. kAccepted means it was used.
enum class SampleVerdict : std::uint8_t {
  kAccepted = 0,
  kNonFinite,      // a NaN or infinity in time, accel or gyro
  kOutOfRange,     // beyond the configured sensor range, or a time beyond kMin/kMaxSampleTimeNs
  kTimeBackwards,  // t_ns earlier than the last accepted sample
  kDuplicate,      // t_ns equal to the last accepted sample (dt = 0)
};
constexpr std::size_t kSampleVerdictCount = 5;
const char* ToString(SampleVerdict verdict);

// Counts kept per device. rejected[] is indexed by SampleVerdict (kAccepted unused).
struct SampleCounters {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kSampleVerdictCount> rejected{};
  std::uint64_t gaps = 0;          // accepted samples that followed a gap longer than the limit
  std::uint64_t realignments = 0;  // alignments after the first (after a gap)
  std::uint64_t motions_lost = 0;  // motions abandoned for readings lost in them
  std::uint64_t rejected_total() const;
  // Adds another's counts (an estimator restarted, or several devices summed).
  SampleCounters& operator+=(const SampleCounters& other);
};

enum class MotionState : std::uint8_t {
  kUnaligned = 0,  // no rest seen yet (or lost after a gap): pose is not valid
  kStill,          // at rest: zero-velocity update applied
  kMoving,
};
const char* ToString(MotionState state);

// The stillness detector's view at one sample.
struct StillnessInfo {
  MotionState state = MotionState::kUnaligned;
  bool still = false;      // detector says rest (after the entry dwell)
  double statistic = 0.0;  // detector statistic; still when below threshold
  double threshold = 0.0;  // the threshold it is compared with
  // The configured limit was below this sensor's noise and `threshold` was raised to it.
  bool threshold_raised = false;
  double time_in_state_s = 0.0;
  std::uint64_t transitions = 0;  // number of still<->moving changes since start
  // Stops whose tilt the gyro cannot have drifted: the learned motion tilt drift was dropped.
  std::uint64_t implausible_tilt_drifts = 0;
  // Stops put at the height of the one before, on the same level floor
  // (integration.level_floor_step_m).
  std::uint64_t level_floor_stops = 0;
  // Samples of a motion that were a turn in place before it translated, each a zero-velocity
  // update (stillness.zero_velocity_while_turning; since Reset). Not on the DDS topic yet.
  std::uint64_t turning_zero_velocity_updates = 0;
};

// Biases as last estimated from a rest.
//  accel_nav_m_s2: the specific force measured at rest in the nav frame minus (0,0,g): an
//    "apparent acceleration" offset. At one attitude a horizontal accelerometer bias cannot be
//    told from a tilt error; this offset absorbs both, and is right for moves without large
//    rotation. Only the z component is a clean accelerometer bias.
//  gyro_body_rad_s: gyro bias in body axes (rest median).
struct BiasEstimate {
  bool valid = false;              // at least one estimate taken
  bool accepted = false;           // last estimate passed the spread checks and is in use
  bool frozen = false;             // learning stopped by a command: the biases in use are kept
  const char* reject_reason = "";  // why the last estimate was not accepted ("" when accepted)
  Eigen::Vector3d accel_nav_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_body_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_spread_m_s2 = Eigen::Vector3d::Zero();  // robust std (1.4826 MAD)
  Eigen::Vector3d gyro_spread_rad_s = Eigen::Vector3d::Zero();
  double gravity_m_s2 = 0.0;       // |g| measured at rest
  std::uint32_t sample_count = 0;  // samples the medians came from
  std::int64_t window_start_ns = 0;
  std::int64_t window_end_ns = 0;
  std::uint64_t sequence = 0;  // increments with every new estimate
};

// The pose's uncertainty (drift_covariance.hpp): variances per nav axis; cross-covariances are
// not modelled. All zero while the pose is not valid.
struct PoseCovariance {
  Eigen::Vector3d p_var_nav_m2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_var_nav_m2_s2 = Eigen::Vector3d::Zero();
  // Of the attitude error as a small rotation about the nav axes (x, y: tilt; z: heading).
  Eigen::Vector3d att_var_nav_rad2 = Eigen::Vector3d::Zero();
};

// The estimate after one accepted sample.
struct PoseEstimate {
  std::int64_t t_ns = 0;
  bool valid = false;  // aligned: position and attitude mean something
  Eigen::Vector3d p_nav_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_nav_m_s = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nav_body = Eigen::Quaterniond::Identity();
  // Angular rate of the reading, body axes, less the gyro bias in use: what a client extrapolates
  // the attitude with to its display time (a headset predicts to photon time).
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();
  bool still = false;
  // Time since the last zero-velocity update (0 while still): the pose's drift age.
  double time_since_zupt_s = 0.0;
  PoseCovariance covariance;
};

// What one call to DeviceEstimator::Step reports.
struct StepResult {
  SampleVerdict verdict = SampleVerdict::kAccepted;
  bool gap = false;            // this sample followed a gap; state re-initialised
  bool aligned_now = false;    // alignment (or re-alignment) happened on this sample
  bool state_changed = false;  // still<->moving transition on this sample
  bool bias_updated = false;   // a new bias estimate was taken on this sample
  bool accepted() const { return verdict == SampleVerdict::kAccepted; }
};

}  // namespace imupos::core
