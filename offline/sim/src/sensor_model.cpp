#include "imupos/sim/sensor_model.hpp"

#include <cmath>
#include <sstream>

#include "imupos/sim/det_math.hpp"
#include "imupos/sim/trajectory.hpp"

namespace imupos::sim {
namespace {

constexpr double kDeg = detmath::kPi / 180.0;  // rad
constexpr double kDegPerHour = kDeg / 3600.0;  // rad/s
constexpr double kG = kStandardGravity_m_s2;   // datasheets' g
constexpr double kMilliG = 1e-3 * kG;
constexpr double kMicroG = 1e-6 * kG;
// A random walk given per sqrt(hour) is the same density per sqrt(second) divided by 60.
constexpr double kPerSqrtHour = 1.0 / 60.0;

}  // namespace

double SensorModel::GyroNoiseSigma_rad_s(double rate) const {
  return gyro_noise_density_rad_s_rthz * std::sqrt(rate);
}

double SensorModel::AccelNoiseSigma_m_s2(double rate) const {
  return accel_noise_density_m_s2_rthz * std::sqrt(rate);
}

// Safran Sensonor STIM300 datasheet TS1524 (revision 9, as quoted for example by NavToolkit's
// stim300_model; later revisions quote 0.3 deg/h gyro bias instability and 0.07 m/s/sqrt(h) VRW,
// and the seed paper's unit 0.4 deg/h). 10 g accelerometer option.
SensorModel Stim300Model() {
  SensorModel m;
  m.name = "stim300";
  m.source =
      "Safran Sensonor STIM300 datasheet TS1524 (10 g accelerometers); Gauss-Markov times are "
      "imupos choices";
  // The STIM300 samples internally at 2000 Hz and outputs up to 2000 samples/s; Sensonor
  // characterises its Allan curves at 1000 Hz (FAQ "How is STIM bias instability measured").
  m.rate_hz = 1000.0;

  m.gyro_noise_density_rad_s_rthz = 0.15 * kDeg * kPerSqrtHour;  // ARW 0.15 deg/sqrt(h)
  m.gyro_bias_instability_rad_s = 0.5 * kDegPerHour;             // bias instability 0.5 deg/h
  m.gyro_bias_corr_time_s = 300.0;  // our choice: the STIM Allan minimum lies at 100-1000 s
  m.gyro_turn_on_bias_rad_s = 250.0 * kDegPerHour;  // "bias range" +-250 deg/h
  m.gyro_scale_factor = 500e-6;                     // scale factor accuracy +-500 ppm
  m.gyro_misalignment_rad = 1e-3;                   // misalignment 1 mrad
  m.gyro_lsb_rad_s = 0.22 * kDegPerHour;            // resolution 0.22 deg/h (24-bit output)
  m.gyro_range_rad_s = 400.0 * kDeg;                // input range +-400 deg/s

  m.accel_noise_density_m_s2_rthz = 0.06 * kPerSqrtHour;  // VRW 0.06 m/s/sqrt(h)
  m.accel_bias_instability_m_s2 = 0.05 * kMilliG;         // bias instability 0.05 mg
  m.accel_bias_corr_time_s = 300.0;                       // our choice, as for the gyro
  m.accel_turn_on_bias_m_s2 = 0.75 * kMilliG;             // bias on/off repeatability 0.75 mg
  m.accel_scale_factor = 300e-6;                          // scale factor accuracy +-300 ppm
  m.accel_misalignment_rad = 1e-3;                        // misalignment 1 mrad
  m.accel_lsb_m_s2 = 1.9 * kMicroG;                       // resolution 1.9 ug
  m.accel_range_m_s2 = 10.0 * kG;                         // input range +-10 g
  return m;
}

// Bosch Sensortec BMI160 datasheet BST-BMI160-DS000 (noise, offsets, ranges, resolution) and
// BMI055 datasheet BST-BMI055-DS000 (gyro zero-rate offset); figures the datasheets do not give
// (bias instability, its correlation time) are class values of consumer MEMS, marked below.
SensorModel BmiModel() {
  SensorModel m;
  m.name = "bmi";
  m.source =
      "Bosch BMI160 datasheet BST-BMI160-DS000 (BMI055 for the gyro offset); bias instability "
      "and Gauss-Markov times are consumer-MEMS class values";
  // 1000 Hz: the rate of the seed paper's source (the Gear VR headset's own IMU was reported to
  // run at 1 kHz) and of the STIM300 runs, so scenarios compare sample for sample. BMI160 output
  // data rates are 25 * 2^n Hz (400, 800, 1600 ...): pass --rate 400 for a phone-like stream.
  m.rate_hz = 1000.0;

  m.gyro_noise_density_rad_s_rthz = 0.007 * kDeg;     // BMI160: output noise 0.007 deg/s/sqrt(Hz)
  m.gyro_bias_instability_rad_s = 5.0 * kDegPerHour;  // class value "several deg/h" (not in DS)
  m.gyro_bias_corr_time_s = 100.0;                    // our choice (class Allan minimum ~100 s)
  // BMI055: zero-rate offset +-1 deg/s (BMI160 quotes +-3 deg/s before any calibration; phones
  // and headsets calibrate at the factory, and the domain notes see "up to about 1 deg/s").
  m.gyro_turn_on_bias_rad_s = 1.0 * kDeg;
  m.gyro_scale_factor = 0.01;      // sensitivity tolerance +-1 %
  m.gyro_misalignment_rad = 0.01;  // cross-axis sensitivity +-1 % (about 0.6 deg)
  m.gyro_lsb_rad_s = kDeg / 16.4;  // 16 bit over +-2000 deg/s: 16.4 LSB/(deg/s)
  m.gyro_range_rad_s = 2000.0 * kDeg;

  m.accel_noise_density_m_s2_rthz = 180.0 * kMicroG;  // BMI160: output noise 180 ug/sqrt(Hz)
  m.accel_bias_instability_m_s2 = 0.1 * kMilliG;      // class value (not in the datasheet)
  m.accel_bias_corr_time_s = 100.0;                   // our choice
  m.accel_turn_on_bias_m_s2 = 40.0 * kMilliG;         // BMI160: zero-g offset +-40 mg
  m.accel_scale_factor = 0.005;                       // sensitivity tolerance, class 0.5-1 %
  m.accel_misalignment_rad = 0.01;                    // cross-axis sensitivity +-1 %
  m.accel_lsb_m_s2 = kG / 4096.0;                     // 16 bit over +-8 g: 4096 LSB/g
  m.accel_range_m_s2 = 8.0 * kG;
  return m;
}

SensorModel IdealModel() {
  SensorModel m;
  m.name = "ideal";
  m.source = "no errors: the output is the exact truth";
  m.rate_hz = 1000.0;
  return m;
}

SensorModel WhiteNoiseOnly(SensorModel m) {
  m.name += " (white noise only)";
  m.gyro_bias_instability_rad_s = 0.0;
  m.gyro_turn_on_bias_rad_s = 0.0;
  m.gyro_scale_factor = 0.0;
  m.gyro_misalignment_rad = 0.0;
  m.accel_bias_instability_m_s2 = 0.0;
  m.accel_turn_on_bias_m_s2 = 0.0;
  m.accel_scale_factor = 0.0;
  m.accel_misalignment_rad = 0.0;
  return m;
}

std::optional<SensorModel> SensorByName(const std::string& name) {
  if (name == "stim300") return Stim300Model();
  if (name == "bmi") return BmiModel();
  if (name == "ideal") return IdealModel();
  return std::nullopt;
}

std::vector<std::string> SensorNames() { return {"stim300", "bmi", "ideal"}; }

std::string ValidateSensorModel(const SensorModel& m) {
  std::ostringstream errors;
  auto add = [&errors](const char* key, double value, const char* rule) {
    if (errors.tellp() > 0) errors << "; ";
    errors << key << " = " << value << ": " << rule;
  };
  auto non_negative = [&add](const char* key, double value, const char* unit) {
    if (!(value >= 0.0) || !std::isfinite(value)) {
      add(key, value, (std::string("must be >= 0 and finite (") + unit + ")").c_str());
    }
  };
  if (!(m.rate_hz > 0.0) || !(m.rate_hz <= 1e6))
    add("rate_hz", m.rate_hz, "must be in (0, 1e6] (Hz)");
  non_negative("gyro_noise_density_rad_s_rthz", m.gyro_noise_density_rad_s_rthz, "rad/s/sqrt(Hz)");
  non_negative("gyro_bias_instability_rad_s", m.gyro_bias_instability_rad_s, "rad/s");
  non_negative("gyro_bias_corr_time_s", m.gyro_bias_corr_time_s, "s");
  non_negative("gyro_turn_on_bias_rad_s", m.gyro_turn_on_bias_rad_s, "rad/s");
  non_negative("gyro_scale_factor", m.gyro_scale_factor, "fraction");
  non_negative("gyro_misalignment_rad", m.gyro_misalignment_rad, "rad");
  non_negative("gyro_lsb_rad_s", m.gyro_lsb_rad_s, "rad/s");
  non_negative("gyro_range_rad_s", m.gyro_range_rad_s, "rad/s");
  non_negative("accel_noise_density_m_s2_rthz", m.accel_noise_density_m_s2_rthz, "m/s^2/sqrt(Hz)");
  non_negative("accel_bias_instability_m_s2", m.accel_bias_instability_m_s2, "m/s^2");
  non_negative("accel_bias_corr_time_s", m.accel_bias_corr_time_s, "s");
  non_negative("accel_turn_on_bias_m_s2", m.accel_turn_on_bias_m_s2, "m/s^2");
  non_negative("accel_scale_factor", m.accel_scale_factor, "fraction");
  non_negative("accel_misalignment_rad", m.accel_misalignment_rad, "rad");
  non_negative("accel_lsb_m_s2", m.accel_lsb_m_s2, "m/s^2");
  non_negative("accel_range_m_s2", m.accel_range_m_s2, "m/s^2");
  if (m.gyro_bias_instability_rad_s > 0.0 && !(m.gyro_bias_corr_time_s > 0.0)) {
    add("gyro_bias_corr_time_s", m.gyro_bias_corr_time_s,
        "must be > 0 when gyro_bias_instability_rad_s > 0 (s)");
  }
  if (m.accel_bias_instability_m_s2 > 0.0 && !(m.accel_bias_corr_time_s > 0.0)) {
    add("accel_bias_corr_time_s", m.accel_bias_corr_time_s,
        "must be > 0 when accel_bias_instability_m_s2 > 0 (s)");
  }
  return errors.str();
}

}  // namespace imupos::sim
