// Trajectories with exact truth for the IMU simulator.
//
// A trajectory is a list of segments played one after the other from rest at the origin of the
// nav frame (x forward, y left, z up; gravity (0, 0, -g); see imupos/core/conventions.hpp). Each
// segment may move the position (along a straight line or a circle) and the attitude (about one
// axis) at the same time, each along a smooth profile. Position, velocity, acceleration, attitude,
// angular rate and angular acceleration are closed-form functions of time: nothing is numerically
// differentiated or integrated, so the truth is exact to rounding and its derivatives agree.
//
// All arithmetic that reaches the output uses IEEE basic operations and detmath (no libm), so the
// truth, like the sensor output, is bit-identical across platforms.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace imupos::sim {

// Standard gravity (ISO 80000-3, CGPM 1901), the default magnitude of g.
constexpr double kStandardGravity_m_s2 = 9.80665;

// The exact state at one time.
struct TruthState {
  double t_s = 0.0;  // trajectory time (0 at the start of the first segment)
  Eigen::Vector3d p_nav_m = Eigen::Vector3d::Zero();  // origin at the start position
  Eigen::Vector3d v_nav_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_nav_m_s2 = Eigen::Vector3d::Zero();  // kinematic acceleration (no gravity)
  Eigen::Quaterniond q_nav_body = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();    // body rate wrt nav, body axes
  Eigen::Vector3d dw_body_rad_s2 = Eigen::Vector3d::Zero();  // its time derivative, body axes
  // What an ideal accelerometer measures: f_body = R_nav_body^T (a_nav + (0, 0, g)).
  Eigen::Vector3d f_body_m_s2 = Eigen::Vector3d::Zero();
  bool still = false;       // inside a rest segment
  std::size_t segment = 0;  // index of the segment t_s falls in
};

// How a segment's progress s goes from 0 to 1 over normalised time tau = t / duration in [0, 1].
enum class Profile : std::uint8_t {
  // s = 10 tau^3 - 15 tau^4 + 6 tau^5 (minimum jerk): rest to rest; rate and acceleration are zero
  // at both ends and the acceleration is continuous, like a hand move.
  kMinimumJerk,
  // s = tau: constant rate. Joins kRampUp and kRampDown without a jump in rate or acceleration.
  kConstantRate,
  // Rate rising smoothly from 0 to 2 (in units of 1/duration; mean 1): s = 5 tau^4 - 6 tau^5 +
  // 2 tau^6, the integral of the minimum-jerk step. Acceleration is zero at both ends.
  kRampUp,
  // The mirror image: rate falling smoothly from 2 to 0.
  kRampDown,
};

enum class AxisFrame : std::uint8_t {
  kBody,  // axis fixed in the body (as it is at the start of the segment; it stays fixed in both)
  kNav,   // axis fixed in the nav frame
};

enum class PathKind : std::uint8_t {
  kNone,    // position does not change
  kLine,    // straight line by displacement_nav_m
  kCircle,  // arc of a circle through the start point
};

struct Segment {
  double duration_s = 0.0;  // > 0
  std::string label;        // for listings only

  PathKind path = PathKind::kNone;
  Profile path_profile = Profile::kMinimumJerk;
  Eigen::Vector3d displacement_nav_m = Eigen::Vector3d::Zero();  // kLine: end minus start
  // kCircle: the start velocity points along circle_start_dir_nav, the centre lies at
  // circle_radius_m along circle_centre_dir_nav (orthogonalised against the start direction).
  // circle_turns full turns are swept (1 = back to the start point).
  Eigen::Vector3d circle_start_dir_nav = Eigen::Vector3d::UnitX();
  Eigen::Vector3d circle_centre_dir_nav = Eigen::Vector3d::UnitZ();
  double circle_radius_m = 0.0;
  double circle_turns = 1.0;

  bool rotates = false;
  Eigen::Vector3d rotation_axis = Eigen::Vector3d::UnitZ();  // normalised when added
  AxisFrame rotation_axis_frame = AxisFrame::kBody;
  double rotation_angle_rad = 0.0;  // right-handed about the axis
  Profile rotation_profile = Profile::kMinimumJerk;

  // A rest: neither position nor attitude changes. The truth is "still" exactly in rest segments.
  bool IsRest() const { return path == PathKind::kNone && !rotates; }
};

class Trajectory {
 public:
  // q_nav_body_start: the attitude at t = 0 (give it roll and pitch only: the nav frame's x axis
  // is by definition the horizontal projection of body x at the start). gravity_m_s2 > 0.
  explicit Trajectory(const Eigen::Quaterniond& q_nav_body_start = Eigen::Quaterniond::Identity(),
                      double gravity_m_s2 = kStandardGravity_m_s2);

  // Appends a segment. Throws std::invalid_argument (saying which field and why) for a duration
  // that is not positive and finite, a zero or non-finite axis or direction, a negative radius, ...
  Trajectory& Add(const Segment& segment);

  // Shorthands for the common segments (all minimum-jerk).
  Trajectory& Rest(double duration_s);
  Trajectory& Translate(const Eigen::Vector3d& displacement_nav_m, double duration_s);
  Trajectory& Rotate(const Eigen::Vector3d& axis, AxisFrame frame, double angle_rad,
                     double duration_s);
  Trajectory& Circle(const Eigen::Vector3d& start_dir_nav, const Eigen::Vector3d& centre_dir_nav,
                     double radius_m, double duration_s);
  // A steady turn at rate_rad_s for steady_s, entered and left by smooth ramps of ramp_s each
  // (three segments; the ramps turn rate_rad_s * ramp_s / 2 each). ramp_s may be 0 (no ramps:
  // the rate then jumps, which a real device cannot do).
  Trajectory& Spin(const Eigen::Vector3d& axis, AxisFrame frame, double rate_rad_s, double steady_s,
                   double ramp_s);

  // The truth at trajectory time t_s. Times before 0 or after duration_s() are clamped (the
  // state is then the start or end state, with its rates).
  TruthState At(double t_s) const;
  // True when t_s falls inside a rest segment (segments are half-open [start, end); the end of
  // the trajectory belongs to the last segment).
  bool RestAt(double t_s) const;

  double duration_s() const { return duration_s_; }
  double gravity_m_s2() const { return gravity_m_s2_; }
  const Eigen::Quaterniond& q_nav_body_start() const { return q_start_; }
  const std::vector<Segment>& segments() const { return segments_; }
  double segment_start_s(std::size_t i) const { return starts_.at(i).t0_s; }

 private:
  // Precomputed at Add: where and how each segment starts.
  struct Start {
    double t0_s = 0.0;
    Eigen::Vector3d p0_nav_m = Eigen::Vector3d::Zero();
    Eigen::Quaterniond q0_nav_body = Eigen::Quaterniond::Identity();
    Eigen::Vector3d axis_body = Eigen::Vector3d::UnitZ();  // rotation axis in body axes
    Eigen::Vector3d circle_u = Eigen::Vector3d::UnitX();   // unit start direction
    Eigen::Vector3d circle_w = Eigen::Vector3d::UnitZ();   // unit towards the centre
  };
  std::size_t SegmentIndex(double t_s) const;
  TruthState Evaluate(std::size_t i, double local_s) const;

  Eigen::Quaterniond q_start_;
  double gravity_m_s2_;
  double duration_s_ = 0.0;
  std::vector<Segment> segments_;
  std::vector<Start> starts_;
};

// Start attitude from roll (about x) then pitch (about y), in radians: R = Ry(pitch) Rx(roll).
Eigen::Quaterniond AttitudeFromRollPitch(double roll_rad, double pitch_rad);

}  // namespace imupos::sim
