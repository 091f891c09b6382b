// Error models of the simulated IMUs, with their parameters taken from datasheets.
//
// Per axis, a measurement is
//   y = Q( sat( M x + b_on + b_in(t) + n ) )
//   x       the exact body-frame value (gyro: w_body; accel: specific force f_body)
//   M       I + S + N: scale-factor errors S (diagonal) and misalignment / cross-axis coupling N
//           (off-diagonal), drawn once per run, each uniform in +-scale_factor / +-misalignment
//   b_on    turn-on bias, drawn once per run, uniform in +-turn_on_bias (datasheets give it as a
//           +- figure; a uniform draw never exceeds it)
//   b_in(t) in-run bias: a first-order Gauss-Markov process with steady-state sigma
//           bias_instability and correlation time bias_corr_time_s, exactly discretised:
//           b[k+1] = phi b[k] + sqrt(1 - phi^2) sigma w[k], phi = exp(-dt / tau), b[0] ~ N(0,
//           sigma^2). Chosen over a random walk because it stays bounded like the flat bottom of a
//           measured Allan curve; its Allan deviation peaks at about 0.62 sigma near 1.9 tau, so
//           using the quoted bias instability as sigma is slightly conservative. The correlation
//           times are our choice (datasheets do not give one): near the Allan minimum of the class.
//   n       white noise, sigma = noise_density * sqrt(rate): the discrete equivalent of a
//           continuous white noise of that density (ARW / VRW), so integrated errors match.
//   sat     clamp to +-range (0: none); Q: round to a multiple of lsb (0: none).
// No anti-aliasing filter, g-sensitivity, temperature drift or non-linearity is modelled.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace imupos::sim {

struct SensorModel {
  std::string name;
  std::string source;       // where the numbers come from (one line)
  double rate_hz = 1000.0;  // default output rate (the simulator may override it)

  double gyro_noise_density_rad_s_rthz = 0.0;  // rad/s/sqrt(Hz) = rad/sqrt(s) (ARW)
  double gyro_bias_instability_rad_s = 0.0;    // Gauss-Markov steady-state sigma
  double gyro_bias_corr_time_s = 0.0;          // Gauss-Markov tau (> 0 when instability > 0)
  double gyro_turn_on_bias_rad_s = 0.0;        // per-run bias bound (uniform +-)
  double gyro_scale_factor = 0.0;              // per-run bound, fraction (0.01 = 1 %)
  double gyro_misalignment_rad = 0.0;          // per-run bound of each off-diagonal term
  double gyro_lsb_rad_s = 0.0;                 // quantisation step (0: none)
  double gyro_range_rad_s = 0.0;               // saturation (0: none)

  double accel_noise_density_m_s2_rthz = 0.0;  // m/s^2/sqrt(Hz) = m/s/sqrt(s) (VRW)
  double accel_bias_instability_m_s2 = 0.0;
  double accel_bias_corr_time_s = 0.0;
  double accel_turn_on_bias_m_s2 = 0.0;
  double accel_scale_factor = 0.0;
  double accel_misalignment_rad = 0.0;
  double accel_lsb_m_s2 = 0.0;
  double accel_range_m_s2 = 0.0;

  // Per-sample white-noise sigma at a rate: density * sqrt(rate_hz).
  double GyroNoiseSigma_rad_s(double rate_hz) const;
  double AccelNoiseSigma_m_s2(double rate_hz) const;
};

// Tactical grade: Safran Sensonor STIM300 (10 g accelerometers).
SensorModel Stim300Model();
// Consumer MEMS of the Bosch BMI160 / BMI055 class, as in phones and the Gear VR.
SensorModel BmiModel();
// No errors at all: the output is the exact truth (for tests).
SensorModel IdealModel();

// The same sensor with its white noise, quantisation and range only: no bias instability, turn-on
// bias, scale factor or misalignment. What is left of an estimator's error on it is the floor
// that the white noise sets (an error budget's first line).
SensorModel WhiteNoiseOnly(SensorModel model);

// "stim300", "bmi" or "ideal"; nullopt otherwise.
std::optional<SensorModel> SensorByName(const std::string& name);
std::vector<std::string> SensorNames();

// Every problem with a model in one message ("" when valid), e.g.
// "gyro_bias_corr_time_s = 0: must be > 0 when gyro_bias_instability_rad_s > 0 (s)".
std::string ValidateSensorModel(const SensorModel& model);

}  // namespace imupos::sim
