#include "imupos/core/types.hpp"
#include "imupos/core/estimator_config.hpp"

namespace imupos::core {

const char* ToString(SampleVerdict verdict) {
  switch (verdict) {
    case SampleVerdict::kAccepted:
      return "accepted";
    case SampleVerdict::kNonFinite:
      return "non_finite";
    case SampleVerdict::kOutOfRange:
      return "out_of_range";
    case SampleVerdict::kTimeBackwards:
      return "time_backwards";
    case SampleVerdict::kDuplicate:
      return "duplicate";
  }
  return "unknown";
}

const char* ToString(MotionState state) {
  switch (state) {
    case MotionState::kUnaligned:
      return "unaligned";
    case MotionState::kStill:
      return "still";
    case MotionState::kMoving:
      return "moving";
  }
  return "unknown";
}

const char* ToString(BiasEstimatorKind kind) {
  switch (kind) {
    case BiasEstimatorKind::kClippedMean:
      return "clipped_mean";
    case BiasEstimatorKind::kMedian:
      return "median";
  }
  return "unknown";
}

const char* ToString(DetectorKind kind) {
  switch (kind) {
    case DetectorKind::kStatistical:
      return "statistical";
    case DetectorKind::kPaper:
      return "paper";
  }
  return "unknown";
}

const char* ToString(MotionTiltModel model) {
  switch (model) {
    case MotionTiltModel::kDrift:
      return "drift";
    case MotionTiltModel::kGyroErrors:
      return "gyro_errors";
  }
  return "unknown";
}

SampleCounters& SampleCounters::operator+=(const SampleCounters& other) {
  received += other.received;
  accepted += other.accepted;
  for (std::size_t i = 0; i < kSampleVerdictCount; ++i) rejected[i] += other.rejected[i];
  gaps += other.gaps;
  realignments += other.realignments;
  motions_lost += other.motions_lost;
  return *this;
}

std::uint64_t SampleCounters::rejected_total() const {
  std::uint64_t n = 0;
  for (auto r : rejected) n += r;
  return n;
}

}  // namespace imupos::core
