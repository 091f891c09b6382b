// imupos-listen --csv: the poses of one device as TRAJ.csv (the imupos-replay layout), each row
// paired with the stillness message of the same reading, which travels on another topic and may
// arrive after the pose.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <unordered_map>

#include "imupos/core/types.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/idl/imupos.h"
#include "listen/store.hpp"

namespace imupos::listen {

// The TRAJ.csv row of a pose (csv::ToTrajRow of dds::ToCore). Its state as imupos-replay writes
// it, from the pose alone: a valid pose is still exactly when the estimator's state is still
// (core estimator, Publish()). The detector's statistic and threshold from the stillness of the
// same reading when given, else nan.
csv::TrajRow RowOf(const msg::Pose& pose, const core::StillnessInfo* detector);

// Thread-safe: the handlers call OnPose and OnStillness on Fast DDS's threads, the main loop
// Flush.
class PoseCsv {
 public:
  // False when the file cannot be opened for writing.
  bool Open(const std::string& path);
  bool is_open() const { return out_.is_open(); }

  // The device of the file: the given one, or else the first whose pose arrives.
  void SetDevice(const std::string& device_id);
  void OnPose(const msg::Pose& pose, Clock::time_point received);
  void OnStillness(const msg::Stillness& stillness);

  // Writes, in arrival order (the sample order of one writer), the rows received before `before`
  // with the statistic of their reading if it came.
  void Flush(Clock::time_point before);
  // Writes every row left and closes the file; false when a write failed.
  bool Close();

  std::uint64_t rows() const { return out_.rows(); }
  std::string device() const;

 private:
  // A row waiting for its stillness message.
  struct Pending {
    msg::Pose pose;
    Clock::time_point received;
  };
  void WriteBefore(Clock::time_point before, bool all);

  mutable std::mutex mutex_;
  std::string device_;
  std::deque<Pending> pending_;
  std::unordered_map<std::uint64_t, core::StillnessInfo> stillness_of_seq_;
  csv::TrajWriter out_{csv::TrajColumns::kAll};
};

}  // namespace imupos::listen
