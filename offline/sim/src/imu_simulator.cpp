#include "imupos/sim/imu_simulator.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "geometry.hpp"
#include "imupos/sim/det_math.hpp"

namespace imupos::sim {
namespace {

constexpr std::uint64_t kNsPerS = 1000000000ULL;

// Random streams of one seed, one per error source (see the header).
enum Stream : std::uint64_t {
  kSetupStream = 0,  // per-run draws: scale factors, misalignments, turn-on biases
  kGyroStream = 1,   // gyro white noise and in-run bias (streams 1 and 101)
  kAccelStream = 2,  // accel white noise and in-run bias (streams 2 and 102)
};
constexpr std::uint64_t kBiasStreamOffset = 100;

double ResolveRate(const SensorModel& model, const SimulatorOptions& options) {
  return options.rate_hz > 0.0 ? options.rate_hz : model.rate_hz;
}

std::string ValidateOptions(const SimulatorOptions& o) {
  if (std::isnan(o.rate_hz) || o.rate_hz < 0.0 || o.rate_hz > 1e6) {
    std::ostringstream os;
    os << "rate_hz = " << o.rate_hz << ": must be 0 (the model's rate) or in (0, 1e6] (Hz)";
    return os.str();
  }
  return "";
}

}  // namespace

std::int64_t SampleOffsetNs(double rate_hz, std::uint64_t k) {
  if (rate_hz == std::floor(rate_hz) && rate_hz >= 1.0 && rate_hz <= 1e9) {
    // k * 1e9 / r = q * 1e9 + rem * 1e9 / r with q = k / r, rem = k % r; rem * 2e9 < 2e18 fits.
    const auto r = static_cast<std::uint64_t>(rate_hz);
    const std::uint64_t q = k / r;
    const std::uint64_t rem = k % r;
    return static_cast<std::int64_t>(q * kNsPerS + (2 * rem * kNsPerS + r) / (2 * r));
  }
  return static_cast<std::int64_t>(std::floor(static_cast<double>(k) * 1e9 / rate_hz + 0.5));
}

ImuSimulator::Channel ImuSimulator::MakeChannel(Rng* setup, std::uint64_t seed,
                                                std::uint64_t stream, double rate_hz,
                                                double noise_density, double bias_instability,
                                                double corr_time_s, double turn_on,
                                                double scale_factor, double misalignment,
                                                double lsb, double range) {
  Channel ch;
  ch.noise = Rng(seed, stream);
  ch.bias = Rng(seed, stream + kBiasStreamOffset);
  // Fixed draw order: 3 scale factors, 6 off-diagonal terms (row by row), 3 turn-on biases.
  for (int i = 0; i < 3; ++i) ch.m(i, i) = 1.0 + setup->UniformSymmetric(scale_factor);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) ch.m(i, j) = setup->UniformSymmetric(misalignment);
    }
  }
  for (int i = 0; i < 3; ++i) ch.turn_on[i] = setup->UniformSymmetric(turn_on);
  const double dt = 1.0 / rate_hz;
  if (bias_instability > 0.0 && corr_time_s > 0.0) {
    ch.phi = detmath::Exp(-dt / corr_time_s);
    ch.drive = bias_instability * std::sqrt(1.0 - ch.phi * ch.phi);
  }
  // The in-run bias starts from its stationary distribution (always drawn: fixed stream use).
  for (int i = 0; i < 3; ++i) ch.in_run[i] = bias_instability * ch.bias.Gaussian();
  ch.white_sigma = noise_density * std::sqrt(rate_hz);
  ch.lsb = lsb;
  ch.range = range;
  return ch;
}

Eigen::Vector3d ImuSimulator::Channel::Measure(const Eigen::Vector3d& exact) {
  const Eigen::Vector3d mx = geom::MulMatVec(m, exact);
  Eigen::Vector3d y;
  for (int i = 0; i < 3; ++i) {
    const double n = noise.Gaussian();
    double v = ((mx[i] + turn_on[i]) + in_run[i]) + white_sigma * n;
    if (range > 0.0) v = std::fmin(range, std::fmax(-range, v));
    if (lsb > 0.0) v = std::round(v / lsb) * lsb;  // std::round: exact, halves away from zero
    y[i] = v;
  }
  for (int i = 0; i < 3; ++i) in_run[i] = phi * in_run[i] + drive * bias.Gaussian();
  return y;
}

ImuSimulator::ImuSimulator(Trajectory trajectory, SensorModel model, std::uint64_t seed,
                           const SimulatorOptions& options)
    : trajectory_(std::move(trajectory)),
      model_(std::move(model)),
      rate_hz_(ResolveRate(model_, options)),
      t0_ns_(options.t0_ns) {
  std::string problems = ValidateSensorModel(model_);
  const std::string option_problems = ValidateOptions(options);
  if (!option_problems.empty()) problems += (problems.empty() ? "" : "; ") + option_problems;
  if (!problems.empty()) {
    throw std::invalid_argument("sensor model '" + model_.name + "': " + problems);
  }
  Rng setup(seed, kSetupStream);
  const SensorModel& m = model_;
  gyro_ = MakeChannel(&setup, seed, kGyroStream, rate_hz_, m.gyro_noise_density_rad_s_rthz,
                      m.gyro_bias_instability_rad_s, m.gyro_bias_corr_time_s,
                      m.gyro_turn_on_bias_rad_s, m.gyro_scale_factor, m.gyro_misalignment_rad,
                      m.gyro_lsb_rad_s, m.gyro_range_rad_s);
  accel_ = MakeChannel(&setup, seed, kAccelStream, rate_hz_, m.accel_noise_density_m_s2_rthz,
                       m.accel_bias_instability_m_s2, m.accel_bias_corr_time_s,
                       m.accel_turn_on_bias_m_s2, m.accel_scale_factor, m.accel_misalignment_rad,
                       m.accel_lsb_m_s2, m.accel_range_m_s2);
  errors_.gyro_m = gyro_.m;
  errors_.accel_m = accel_.m;
  errors_.gyro_turn_on_bias_rad_s = gyro_.turn_on;
  errors_.accel_turn_on_bias_m_s2 = accel_.turn_on;

  // Samples k = 0 .. K with offset(K) <= duration (rounded to the ns).
  const auto duration_ns =
      static_cast<std::int64_t>(std::floor(trajectory_.duration_s() * 1e9 + 0.5));
  auto last = static_cast<std::uint64_t>(std::floor(trajectory_.duration_s() * rate_hz_));
  while (last > 0 && SampleOffsetNs(rate_hz_, last) > duration_ns) --last;
  while (SampleOffsetNs(rate_hz_, last + 1) <= duration_ns) ++last;
  count_ = static_cast<std::size_t>(last) + 1;
}

bool ImuSimulator::Next(core::ImuSample* sample, TruthState* truth) {
  if (index_ >= count_) return false;
  const std::int64_t offset_ns = SampleOffsetNs(rate_hz_, index_);
  const TruthState exact = trajectory_.At(static_cast<double>(offset_ns) / 1e9);
  sample->t_ns = t0_ns_ + offset_ns;
  sample->gyro_rad_s = gyro_.Measure(exact.w_body_rad_s);
  sample->accel_m_s2 = accel_.Measure(exact.f_body_m_s2);
  if (truth) *truth = exact;
  ++index_;
  return true;
}

Eigen::Vector3d ImuSimulator::gyro_bias_rad_s() const { return gyro_.turn_on + gyro_.in_run; }

Eigen::Vector3d ImuSimulator::accel_bias_m_s2() const { return accel_.turn_on + accel_.in_run; }

SimulatedRun Simulate(const Trajectory& trajectory, const SensorModel& model, std::uint64_t seed,
                      const SimulatorOptions& options) {
  ImuSimulator sim(trajectory, model, seed, options);
  SimulatedRun run;
  run.errors = sim.errors();
  run.rate_hz = sim.rate_hz();
  run.samples.reserve(sim.sample_count());
  run.truth.reserve(sim.sample_count());
  core::ImuSample s;
  TruthState t;
  while (sim.Next(&s, &t)) {
    run.samples.push_back(s);
    run.truth.push_back(t);
  }
  return run;
}

}  // namespace imupos::sim
