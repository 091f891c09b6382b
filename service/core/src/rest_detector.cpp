#include "imupos/core/rest_detector.hpp"

#include "imupos/core/step_difference_detector.hpp"
#include "imupos/core/window_statistic_detector.hpp"

namespace imupos::core {

std::unique_ptr<RestDetector> MakeRestDetector(const StillnessConfig& config) {
  switch (config.detector) {
    case DetectorKind::kPaper:
      return std::make_unique<StepDifferenceDetector>(config);
    case DetectorKind::kStatistical:
      break;
  }
  return std::make_unique<WindowStatisticDetector>(config);
}

}  // namespace imupos::core
