// Strapdown: the navigation state a motion is integrated in (attitude, position, velocity) and
// the onset history: the recent samples, each with the attitude before it, from which a motion
// is integrated again once the detector has seen its start (the detector lag and
// integration.onset_margin_s before that).
//
// Per accepted sample: BeginSample, then what the state needs (Integrate while moving, HoldStill
// at rest, the alignment, levelling or a restart), then EndSample, which records the sample.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>

#include "imupos/core/attitude.hpp"
#include "imupos/core/ring_buffer.hpp"
#include "imupos/core/types.hpp"

namespace imupos::core {

// What one moving step subtracts from the sensor.
struct StrapdownModel {
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();           // body
  Eigen::Vector3d reference_force_nav_m_s2 = Eigen::Vector3d::Zero();  // the rest's force
  Eigen::Vector3d drift_rate_nav_rad_s = Eigen::Vector3d::Zero();      // tilt drift removed
  // The gyro's learned scale-factor and misalignment error K (GyroCalibration): the rate turned
  // by is w - K w. Applied only when correct_rate_error.
  Eigen::Matrix3d rate_error = Eigen::Matrix3d::Zero();
  bool correct_rate_error = false;
};

// What one moving step measured, for the published tilt.
struct StrapdownStep {
  // Specific force in nav, with the attitude after the step.
  Eigen::Vector3d f_nav_m_s2 = Eigen::Vector3d::Zero();
  // The bias-corrected mid-point rate the attitude turned by.
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();
};

class Strapdown {
 public:
  // The history a detector lag of lag_s and a restart margin_s before it need at kMaxRateHz.
  static std::size_t HistoryCapacity(double lag_s, double margin_s);
  // The memory of a history of this capacity.
  static std::size_t MemoryBytes(std::size_t capacity) { return capacity * sizeof(Recorded); }

  explicit Strapdown(std::size_t history_capacity) : history_(history_capacity) {}

  // Level attitude at the origin, no motion.
  void Reset() noexcept;
  // After a gap: velocity and history are lost; attitude and position are kept.
  void ForgetMotion() noexcept;

  // Notes the attitude before s; after a reset or gap, s's rate is also the previous one.
  void BeginSample(const ImuSample& s) noexcept {
    if (!have_prev_) w_prev_ = s.gyro_rad_s;
    q_before_ = q_;
  }
  // Records s with its time step and the attitude noted before it.
  void EndSample(const ImuSample& s, double dt_s) noexcept {
    history_.PushBack(Recorded{s, dt_s, q_before_});
    w_prev_ = s.gyro_rad_s;
    have_prev_ = true;
  }

  // A moving step: mid-point rate, quaternion propagation, the drift removed, the force to nav
  // less the reference, trapezoidal velocity and position.
  StrapdownStep Integrate(const ImuSample& s, double dt_s, const StrapdownModel& model) noexcept;
  // A step at rest (zero-velocity update): the attitude follows the gyro, position is held.
  void HoldStill(const ImuSample& s, double dt_s, const Eigen::Vector3d& gyro_bias_rad_s) noexcept {
    q_ = PropagateBodyRate(q_, 0.5 * (w_prev_ + s.gyro_rad_s) - gyro_bias_rad_s, dt_s);
  }

  // Roll and pitch from a rest's mean force: the first time the attitude is levelled (yaw 0) at
  // the origin, after a gap only its tilt is corrected (heading and position kept). The
  // recorded samples were taken before this attitude existed: it holds for all of them (rest).
  void Align(const Eigen::Vector3d& f_mean_body_m_s2, bool first) noexcept;
  void SetAttitude(const Eigen::Quaterniond& q_nav_body) noexcept { q_ = q_nav_body; }
  // Where a previous run left the device (LearnedState): position and attitude, at rest. The
  // next Align(f, false) corrects the tilt and keeps the heading and position.
  void Restore(const Eigen::Vector3d& p_nav_m, const Eigen::Quaterniond& q_nav_body) noexcept {
    p_ = p_nav_m;
    q_ = q_nav_body.normalized();
    Stop();
  }
  // Velocity zero: a stop.
  void Stop() noexcept {
    v_.setZero();
    a_prev_.setZero();
  }
  void RemovePositionError(const Eigen::Vector3d& error_nav_m) noexcept { p_ -= error_nav_m; }

  // Motion start. Rewind returns the first recorded sample after restart_ns and sets the attitude
  // to the one before it (the current one already followed the motion's first moments);
  // Reintegrate starts the velocity at zero there and integrates the recorded samples again,
  // calling on_step(StrapdownStep, dt_s) after each.
  std::size_t Rewind(std::int64_t restart_ns) noexcept;
  template <class OnStep>
  void Reintegrate(std::size_t first, const StrapdownModel& model, OnStep&& on_step) noexcept;

  const Eigen::Quaterniond& attitude() const noexcept { return q_; }  // gyro only: position's
  const Eigen::Vector3d& position() const noexcept { return p_; }
  const Eigen::Vector3d& velocity() const noexcept { return v_; }
  std::size_t history_size() const noexcept { return history_.size(); }

 private:
  struct Recorded {
    ImuSample s;
    double dt_s;
    Eigen::Quaterniond q_before;  // attitude before this sample was applied
  };

  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_prev_ = Eigen::Vector3d::Zero();  // acceleration of the last moving step
  Eigen::Vector3d w_prev_ = Eigen::Vector3d::Zero();  // rate of the last sample
  bool have_prev_ = false;
  Eigen::Quaterniond q_before_ = Eigen::Quaterniond::Identity();  // at BeginSample
  RingBuffer<Recorded> history_;
};

template <class OnStep>
void Strapdown::Reintegrate(std::size_t first, const StrapdownModel& model,
                            OnStep&& on_step) noexcept {
  Stop();
  if (first >= history_.size()) return;
  const Recorded& e0 = history_[first];
  w_prev_ = first > 0 ? history_[first - 1].s.gyro_rad_s : e0.s.gyro_rad_s;
  a_prev_ = (first > 0 ? q_ * history_[first - 1].s.accel_m_s2 : q_ * e0.s.accel_m_s2) -
            model.reference_force_nav_m_s2;
  for (std::size_t i = first; i < history_.size(); ++i) {
    const Recorded& e = history_[i];
    on_step(Integrate(e.s, e.dt_s, model), e.dt_s);
    w_prev_ = e.s.gyro_rad_s;
  }
}

}  // namespace imupos::core
