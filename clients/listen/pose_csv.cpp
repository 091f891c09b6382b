#include "listen/pose_csv.hpp"

#include "imupos/dds/convert.hpp"

namespace imupos::listen {
namespace {

// Statistics whose pose was written already or never comes are dropped beyond this many: a
// stillness message is sent about once per second, so only such leftovers reach it.
constexpr std::size_t kMaxUnmatchedStillness = 1024;

core::MotionState StateOf(const core::PoseEstimate& pose) {
  if (!pose.valid) return core::MotionState::kUnaligned;
  return pose.still ? core::MotionState::kStill : core::MotionState::kMoving;
}

}  // namespace

csv::TrajRow RowOf(const msg::Pose& message, const core::StillnessInfo* detector) {
  const core::PoseEstimate pose = dds::ToCore(message);
  core::StillnessInfo stillness;
  stillness.state = StateOf(pose);
  stillness.statistic = detector != nullptr ? detector->statistic : csv::kNoValue;
  stillness.threshold = detector != nullptr ? detector->threshold : csv::kNoValue;
  return csv::ToTrajRow(pose, stillness);
}

bool PoseCsv::Open(const std::string& path) { return out_.Open(path); }

void PoseCsv::SetDevice(const std::string& device_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  device_ = device_id;
}

void PoseCsv::OnPose(const msg::Pose& pose, Clock::time_point received) {
  const std::string id = pose.device_id().to_string();
  std::lock_guard<std::mutex> lock(mutex_);
  if (device_.empty()) device_ = id;
  if (id == device_) pending_.push_back({pose, received});
}

void PoseCsv::OnStillness(const msg::Stillness& stillness) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stillness.device_id().to_string() != device_) return;
  stillness_of_seq_[stillness.source_seq()] = dds::ToCore(stillness);
}

void PoseCsv::Flush(Clock::time_point before) {
  std::lock_guard<std::mutex> lock(mutex_);
  WriteBefore(before, false);
}

bool PoseCsv::Close() {
  std::lock_guard<std::mutex> lock(mutex_);
  WriteBefore(Clock::now(), true);
  return out_.Close();
}

std::string PoseCsv::device() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return device_;
}

void PoseCsv::WriteBefore(Clock::time_point before, bool all) {
  while (!pending_.empty() && (all || pending_.front().received < before)) {
    const msg::Pose& pose = pending_.front().pose;
    const auto it = stillness_of_seq_.find(pose.source_seq());
    if (it != stillness_of_seq_.end()) {
      out_.Write(RowOf(pose, &it->second));
      stillness_of_seq_.erase(it);
    } else {
      out_.Write(RowOf(pose, nullptr));
    }
    pending_.pop_front();
  }
  if (all || stillness_of_seq_.size() > kMaxUnmatchedStillness) stillness_of_seq_.clear();
}

}  // namespace imupos::listen
