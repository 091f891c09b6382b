// The estimator on real recordings: it completes, counts the faults the files are known to
// have, finds the rests the data README lists, and holds the accuracy targets the report shows
// (BROAD against the naive strapdown, the x-io foot loop).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "imupos/core/estimator.hpp"
#include "imupos/csv/csv.hpp"
#include "imupos/eval/metrics.hpp"
#include "imupos/eval/naive.hpp"

namespace imupos {
namespace {

struct Interval {
  double start_s, end_s;
};

std::string DataFile(const std::string& rel) {
  return std::string(IMUPOS_SHARED_DATA_DIR) + "/" + rel;
}

#define REQUIRE_RECORDING(path)                                                       \
  if (!std::filesystem::exists(path)) {                                               \
    GTEST_SKIP() << "recording " << path << " absent (../shared/data not beside the " \
                 << "checkout): skipped";                                             \
  }

struct Replayed {
  core::SampleCounters counters;
  std::vector<double> t_s;
  std::vector<bool> still;
  std::vector<bool> valid;
};

Replayed ReplayFile(const std::string& path, const core::EstimatorConfig& cfg = {}) {
  std::vector<core::ImuSample> samples;
  std::string err;
  EXPECT_TRUE(csv::ReadImuCsv(path, &samples, &err)) << err;
  core::DeviceEstimator e(cfg);
  Replayed r;
  for (const auto& s : samples) {
    if (!e.Step(s).accepted()) continue;
    r.t_s.push_back(core::NsToS(e.pose().t_ns));
    r.still.push_back(e.stillness().state == core::MotionState::kStill);
    r.valid.push_back(e.pose().valid);
    EXPECT_TRUE(e.pose().p_nav_m.allFinite());
  }
  r.counters = e.counters();
  return r;
}

// Share of samples inside [start + margin, end - margin] that the estimator called still.
double StillShare(const Replayed& r, Interval iv, double margin_s) {
  std::size_t n = 0, still = 0;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (r.t_s[i] >= iv.start_s + margin_s && r.t_s[i] <= iv.end_s - margin_s) {
      ++n;
      still += r.still[i] ? 1 : 0;
    }
  }
  return n ? static_cast<double>(still) / static_cast<double>(n) : 0.0;
}

TEST(Recordings, XioWalkDuplicateRowsAreRejectedAndCounted) {
  const std::string path = DataFile("xio/short_walk_imu.csv");
  REQUIRE_RECORDING(path);
  const Replayed r = ReplayFile(path);
  const auto dup = static_cast<std::size_t>(core::SampleVerdict::kDuplicate);
  EXPECT_EQ(r.counters.rejected[dup], 205u);  // the data README: 205 rows with dt = 0
  EXPECT_EQ(r.counters.rejected_total(), 205u);
  EXPECT_EQ(r.counters.accepted + 205u, r.counters.received);
  EXPECT_EQ(r.counters.gaps, 0u);  // its 12-18 ms dropouts are bridged, not gaps
}

TEST(Recordings, XioWalkRestsAtStartAndEndAreFound) {
  const std::string path = DataFile("xio/short_walk_imu.csv");
  REQUIRE_RECORDING(path);
  const Replayed r = ReplayFile(path);
  EXPECT_GT(StillShare(r, {0.0, 13.4}, 1.5), 0.95);
  EXPECT_GT(StillShare(r, {35.7, 40.2}, 0.7), 0.9);
}

TEST(Recordings, BroadTranslationFindsEveryListedRest) {
  const std::string path = DataFile("broad/14_undisturbed_slow_translation_with_breaks_B_imu.csv");
  REQUIRE_RECORDING(path);
  const Replayed r = ReplayFile(path);
  EXPECT_EQ(r.counters.rejected_total(), 0u);
  const Interval rests[] = {
      {0, 41.9}, {72.8, 81.6}, {103.5, 113.4}, {133.6, 144.3}, {165.3, 193.9}};
  for (const auto& iv : rests) {
    EXPECT_GT(StillShare(r, iv, 1.5), 0.9) << "rest " << iv.start_s << "-" << iv.end_s;
  }
}

TEST(Recordings, BroadSlowRotationCompletesWithoutRejects) {
  const std::string path = DataFile("broad/04_undisturbed_slow_rotation_with_breaks_A_imu.csv");
  REQUIRE_RECORDING(path);
  const Replayed r = ReplayFile(path);
  EXPECT_EQ(r.counters.rejected_total(), 0u);
  EXPECT_TRUE(r.valid.back());
  // The recording starts with 26-46 s of rest.
  EXPECT_GT(StillShare(r, {0.0, 26.0}, 1.5), 0.95);
}

// BROAD's fair metric (data README) for imupos and for the naive strapdown restarted at every
// ground-truth onset, as scripts/accuracy.sh reports it.
struct BroadScore {
  eval::BroadMetrics imupos, naive;
};

BroadScore ScoreBroadTrial(const std::string& trial) {
  BroadScore score;
  std::vector<core::ImuSample> samples;
  std::vector<eval::GroundTruthRow> gt;
  std::string err;
  EXPECT_TRUE(csv::ReadImuCsv(DataFile("broad/" + trial + "_imu.csv"), &samples, &err)) << err;
  EXPECT_TRUE(eval::ReadBroadGroundTruth(DataFile("broad/" + trial + "_gt.csv"), &gt, &err)) << err;
  core::DeviceEstimator e;
  eval::Estimate est;
  for (const auto& s : samples) {
    if (!e.Step(s).accepted()) continue;
    const csv::TrajRow row = csv::ToTrajRow(e.pose(), e.stillness());
    est.push_back(row);
  }
  eval::NaiveOptions naive;
  for (std::size_t k = 1; k < gt.size(); ++k) {
    if (gt[k].moving && !gt[k - 1].moving) naive.restart_times_s.push_back(gt[k].t_s);
  }
  score.imupos = eval::EvaluateBroad(est, gt);
  score.naive = eval::EvaluateBroad(eval::NaiveStrapdown(samples, naive), gt);
  return score;
}

// Issue targets: at least 2x better than the naive strapdown at 2, 3 and 5 s after each onset
// (mean over the onsets), inclination RMSE during motion at most 1.5 deg. The margins below are
// what this estimator measures (docs/accuracy.md), so that a regression shows.
void ExpectBroadTargets(const std::string& trial, double min_ratio, double max_incl_deg) {
  const std::string path = DataFile("broad/" + trial + "_imu.csv");
  REQUIRE_RECORDING(path);
  const BroadScore s = ScoreBroadTrial(trial);
  ASSERT_GE(s.imupos.onsets.size(), 3u);
  for (std::size_t h = 2; h < eval::kBroadHorizons_s.size(); ++h) {  // 2, 3 and 5 s
    const double ours = s.imupos.horizons[h].mean_m, theirs = s.naive.horizons[h].mean_m;
    ::testing::Test::RecordProperty(
        "ratio_at_" + std::to_string(static_cast<int>(eval::kBroadHorizons_s[h])) + "s",
        std::to_string(theirs / ours));
    EXPECT_GE(theirs / ours, min_ratio) << trial << " at " << eval::kBroadHorizons_s[h]
                                        << " s: imupos " << ours << " m, naive " << theirs << " m";
  }
  EXPECT_LE(s.imupos.inclination_rmse_deg, max_incl_deg) << trial;
}

TEST(Recordings, BroadRotationTrialBeatsTheNaiveStrapdownTwiceOver) {
  // Measured: 2.5x / 2.6x / 2.4x at 2 / 3 / 5 s, inclination 0.82 deg.
  ExpectBroadTargets("04_undisturbed_slow_rotation_with_breaks_A", 2.2, 1.0);
}

TEST(Recordings, BroadTranslationTrialBeatsTheNaiveStrapdownTwiceOver) {
  // Measured: 2.7x / 3.8x / 4.2x at 2 / 3 / 5 s, inclination 0.42 deg.
  ExpectBroadTargets("14_undisturbed_slow_translation_with_breaks_B", 2.4, 0.6);
}

TEST(Recordings, XioWalkClosesItsLoopWithTheFootMountedProfile) {
  const std::string path = DataFile("xio/short_walk_imu.csv");
  REQUIRE_RECORDING(path);
  // The values of config/profiles/foot_mounted.yaml (this test has no YAML dependency).
  core::EstimatorConfig foot;
  foot.stillness.window_s = 0.04;
  foot.stillness.threshold = 3000;
  foot.stillness.gyro_mean_sigmas = 200;
  foot.stillness.gait_threshold_fraction = 0.01;
  foot.stillness.bootstrap_gyro_rad_s = 0.15;
  foot.stillness.min_still_s = 0.04;
  foot.stillness.fast_min_still_s = 0.04;
  foot.stillness.horizontal_accel_limit_m_s2 = 1.5;
  foot.stillness.steady_force_still_s = 0.3;
  foot.attitude.rest_compare_s = 0.04;
  foot.attitude.relevel_hold_s = 0.04;
  foot.bias.max_spread_ratio = 55;
  std::vector<core::ImuSample> samples;
  std::string err;
  ASSERT_TRUE(csv::ReadImuCsv(path, &samples, &err)) << err;
  core::DeviceEstimator e(foot);
  Eigen::Vector3d first = Eigen::Vector3d::Zero(), last = Eigen::Vector3d::Zero();
  int n_first = 0, n_last = 0;
  for (const auto& s : samples) {
    if (!e.Step(s).accepted()) continue;
    const double t = core::NsToS(s.t_ns);
    if (t > 2.0 && t < 13.0) first += e.pose().p_nav_m, ++n_first;
    if (t > 36.5 && t < 40.0) last += e.pose().p_nav_m, ++n_last;
  }
  ASSERT_GT(n_first, 0);
  ASSERT_GT(n_last, 0);
  const Eigen::Vector3d closure = last / n_last - first / n_first;
  RecordProperty("loop_closure_m", std::to_string(closure.norm()));
  RecordProperty("horizontal_closure_m", std::to_string(closure.head<2>().norm()));
  // Horizontal: measured 0.049 m (x-io's own offline result is 0.082 m in 3-D).
  EXPECT_LT(closure.head<2>().norm(), 0.06);
  // 3-D: measured 0.37 m, the vertical from a tilt ramp in every swing that the tilt-budget
  // guard now refuses to learn as a drift (0.049 m before it, when the same learning drove
  // other walks to tens of metres): open in docs/accuracy.md.
  EXPECT_LT(closure.norm(), 0.4);
}

}  // namespace
}  // namespace imupos
