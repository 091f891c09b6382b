// libFuzzer target: the configuration loader of imupos::config (service/config) on any text.
//
// The input is the YAML text given to LoadString, as a --config file would give it. Besides not
// crashing, not throwing (LoadString never throws) and not tripping a sanitizer:
//   - a failed load lists at least one error and leaves the defaults in config;
//   - a load that is ok prints (ToYaml), and that text loads again, with no error and no notice,
//     to the same values, and prints the same text again;
//   - the configuration that loaded runs: an estimator built on it takes a short rest and move.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "imupos/config/config.hpp"
#include "imupos/core/estimator.hpp"

namespace imupos::fuzz {
namespace {

// Estimators larger than this are not built here (service.device_memory_mb allows up to 4 GiB):
// the run would be about allocation, not about the configuration.
constexpr std::size_t kMaxEstimatorBytes = 4u << 20;

// 0.3 s still then 0.2 s of a push forward and a turn, at 200 Hz: every part of the estimator
// sees a sample, whatever the configuration makes of them.
void RunEstimator(const core::EstimatorConfig& config) {
  if (core::EstimatorMemoryBytes(config) > kMaxEstimatorBytes) return;
  core::DeviceEstimator estimator(config);
  constexpr std::int64_t kStepNs = 5'000'000;
  for (int i = 0; i < 100; ++i) {
    core::ImuSample sample;
    sample.t_ns = 1'000'000'000 + i * kStepNs;
    sample.accel_m_s2 = {0.0, 0.0, 9.80665};
    sample.gyro_rad_s = {0.0, 0.0, 0.0};
    if (i >= 60) {
      sample.accel_m_s2.x() = i < 80 ? 1.0 : -1.0;
      sample.gyro_rad_s.z() = 0.5;
    }
    estimator.Step(sample);
  }
  const core::PoseEstimate& pose = estimator.pose();
  if (pose.valid) {
    IMUPOS_FUZZ_CHECK(pose.p_nav_m.allFinite() && pose.v_nav_m_s.allFinite() &&
                          pose.q_nav_body.coeffs().allFinite(),
                      "a valid pose is not finite after a rest and a move");
  }
}

}  // namespace
}  // namespace imupos::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imupos;
  using namespace imupos::fuzz;
  const std::string text = AsText(data, size);
  const config::LoadResult result = config::LoadString(text);
  const std::string described = config::DescribeErrors(result);
  if (!result.ok) {
    IMUPOS_FUZZ_CHECK(!result.errors.empty(), "a failed load lists no error");
    IMUPOS_FUZZ_CHECK(result.config == config::Config{},
                      "a failed load does not leave the defaults");
    IMUPOS_FUZZ_CHECK(!described.empty(), "a failed load describes no error");
    return 0;
  }
  IMUPOS_FUZZ_CHECK(result.errors.empty() && described.empty(), "an ok load lists errors: %s",
                    described.c_str());

  const std::string yaml = config::ToYaml(result.config);
  const config::LoadResult again = config::LoadString(yaml);
  IMUPOS_FUZZ_CHECK(again.ok, "ToYaml of a loaded configuration does not load:\n%s\n%s",
                    config::DescribeErrors(again).c_str(), yaml.c_str());
  IMUPOS_FUZZ_CHECK(again.notices.empty(), "ToYaml's text gives a notice: %s",
                    again.notices.front().c_str());
  if (again.config != result.config) {
    for (const config::KeySpec& spec : config::Spec()) {
      const auto before = config::FormatValue(result.config, spec.key);
      const auto after = config::FormatValue(again.config, spec.key);
      IMUPOS_FUZZ_CHECK(before == after, "%s = %s loads back as %s", spec.key.c_str(),
                        before.value_or("?").c_str(), after.value_or("?").c_str());
    }
    IMUPOS_FUZZ_CHECK(false, "the configuration does not load back to the same values");
  }
  IMUPOS_FUZZ_CHECK(config::ToYaml(again.config) == yaml, "ToYaml is not a fixed point");

  RunEstimator(result.config.estimator);
  return 0;
}
