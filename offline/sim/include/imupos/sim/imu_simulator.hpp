// The IMU simulator: samples a trajectory through a sensor model.
//
// Sample k is taken at t_ns = t0_ns + round(k * 1e9 / rate_hz) (exact integer arithmetic for
// integral rates), at trajectory time (t_ns - t0_ns) / 1e9, for every k whose time does not pass
// the end of the trajectory. Each sample is a point sample of the exact truth at its time (no
// averaging over the sample interval, no filter delay) with the model's errors added
// (sensor_model.hpp).
//
// Determinism: the same (trajectory, model, seed, options) give bit-identical samples on every
// platform and standard library: the random draws come from Rng and everything else from IEEE
// basic operations and detmath, compiled without floating-point contraction. Every error source
// has its own random stream of the seed, so changing one parameter does not reshuffle the others,
// and the draws per sample are fixed (a zero parameter still consumes its draws).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "imupos/core/types.hpp"
#include "imupos/sim/rng.hpp"
#include "imupos/sim/sensor_model.hpp"
#include "imupos/sim/trajectory.hpp"

namespace imupos::sim {

struct SimulatorOptions {
  double rate_hz = 0.0;    // 0: the model's rate_hz
  std::int64_t t0_ns = 0;  // timestamp of the first sample (trajectory time 0)
};

// The per-run draws of one run (read-only; for tests and reports).
struct SensorErrors {
  Eigen::Matrix3d gyro_m = Eigen::Matrix3d::Identity();  // I + scale + misalignment
  Eigen::Matrix3d accel_m = Eigen::Matrix3d::Identity();
  Eigen::Vector3d gyro_turn_on_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_turn_on_bias_m_s2 = Eigen::Vector3d::Zero();
};

// Offset of sample k from t0: round(k * 1e9 / rate_hz) ns, halves rounded up. Exact for integral
// rates (any k); otherwise computed in double (exact to the ns for k * 1e9 < 2^53).
std::int64_t SampleOffsetNs(double rate_hz, std::uint64_t k);

class ImuSimulator {
 public:
  // Throws std::invalid_argument when the model or options are invalid (every problem listed).
  ImuSimulator(Trajectory trajectory, SensorModel model, std::uint64_t seed,
               const SimulatorOptions& options = {});

  // Produces the next sample and, if truth is not null, the exact truth at its time. Returns
  // false (and leaves both untouched) after the last sample.
  bool Next(core::ImuSample* sample, TruthState* truth);

  std::size_t sample_count() const { return count_; }
  std::size_t next_index() const { return index_; }
  double rate_hz() const { return rate_hz_; }
  std::int64_t t0_ns() const { return t0_ns_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const SensorModel& model() const { return model_; }
  const SensorErrors& errors() const { return errors_; }
  // Total bias (turn-on plus in-run) that the next sample will carry, body axes.
  Eigen::Vector3d gyro_bias_rad_s() const;
  Eigen::Vector3d accel_bias_m_s2() const;

 private:
  // One sensor triad: its per-run draws, in-run bias state and random streams.
  struct Channel {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    Eigen::Vector3d turn_on = Eigen::Vector3d::Zero();
    Eigen::Vector3d in_run = Eigen::Vector3d::Zero();
    double phi = 0.0;    // Gauss-Markov step factor exp(-dt / tau)
    double drive = 0.0;  // Gauss-Markov driving sigma per step
    double white_sigma = 0.0;
    double lsb = 0.0;
    double range = 0.0;
    Rng noise{0};
    Rng bias{0};
    Eigen::Vector3d Measure(const Eigen::Vector3d& exact);
  };
  static Channel MakeChannel(Rng* setup, std::uint64_t seed, std::uint64_t stream, double rate_hz,
                             double noise_density, double bias_instability, double corr_time_s,
                             double turn_on, double scale_factor, double misalignment, double lsb,
                             double range);

  Trajectory trajectory_;
  SensorModel model_;
  double rate_hz_;
  std::int64_t t0_ns_;
  std::size_t count_ = 0;
  std::size_t index_ = 0;
  SensorErrors errors_;
  Channel gyro_;
  Channel accel_;
};

// A whole run at once.
struct SimulatedRun {
  std::vector<core::ImuSample> samples;
  std::vector<TruthState> truth;  // truth[i] at samples[i].t_ns
  SensorErrors errors;
  double rate_hz = 0.0;
};
SimulatedRun Simulate(const Trajectory& trajectory, const SensorModel& model, std::uint64_t seed,
                      const SimulatorOptions& options = {});

}  // namespace imupos::sim
