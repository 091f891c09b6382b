#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "imupos/eval/metrics.hpp"
#include "imupos/eval/plots.hpp"
#include "imupos/eval/svg.hpp"

namespace imupos::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;

Eigen::Quaterniond Rz(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()));
}
Eigen::Quaterniond Rx(double rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitX()));
}

// A simulated-truth-like trajectory at 100 Hz: rest 0-2 s, 1 m along +x and 0.5 m up over
// 2-5 s while rolling by 10 deg, rest to 8 s.
std::vector<csv::TrajRow> Truth() {
  std::vector<csv::TrajRow> rows;
  for (int k = 0; k <= 800; ++k) {
    csv::TrajRow r;
    r.t_s = k * 0.01;
    const double s = std::clamp((r.t_s - 2.0) / 3.0, 0.0, 1.0);
    const double u = s * s * (3.0 - 2.0 * s);
    r.p_nav_m = {u, 0.0, 0.5 * u};
    r.q_nav_body = Rx(10.0 * kRad * u);
    r.still = r.t_s < 2.0 || r.t_s > 5.0;
    rows.push_back(r);
  }
  return rows;
}

TEST(SimMetrics, PerfectTrajectoryHasZeroError) {
  const auto truth = Truth();
  const SimMetrics m = EvaluateSim(truth, truth);
  EXPECT_EQ(m.matched_rows, truth.size());
  EXPECT_EQ(m.valid_rows, truth.size());
  EXPECT_EQ(m.final_error_norm_m, 0.0);
  EXPECT_EQ(m.max_abs_error_m, Eigen::Vector3d::Zero());
  EXPECT_NEAR(m.max_angle_deg, 0.0, 1e-6);
  EXPECT_NEAR(m.rms_angle_deg, 0.0, 1e-6);
  EXPECT_EQ(m.still_agreement, 1.0);
  EXPECT_EQ(m.moving_agreement, 1.0);
  EXPECT_TRUE(m.moved[0]);
  EXPECT_FALSE(m.moved[1]);
  EXPECT_TRUE(m.moved[2]);
  EXPECT_NEAR(m.truth_range_m.x(), 1.0, 1e-12);
}

TEST(SimMetrics, KnownOffsetAndRotationAreReported) {
  const auto truth = Truth();
  auto rows = truth;
  for (auto& r : rows) {
    r.p_nav_m += Eigen::Vector3d(0.1, -0.2, 0.3);
    r.q_nav_body = r.q_nav_body * Eigen::Quaterniond(Eigen::AngleAxisd(
                                      2.0 * kRad, Eigen::Vector3d(1, 2, 3).normalized()));
    r.still = !r.still;  // every call wrong
  }
  const SimMetrics m = EvaluateSim(rows, truth);
  EXPECT_TRUE(m.final_error_m.isApprox(Eigen::Vector3d(0.1, -0.2, 0.3), 1e-12));
  EXPECT_NEAR(m.final_error_norm_m, std::sqrt(0.14), 1e-12);
  EXPECT_TRUE(m.max_abs_error_m.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-12));
  EXPECT_NEAR(m.final_angle_deg, 2.0, 1e-9);
  EXPECT_NEAR(m.max_angle_deg, 2.0, 1e-9);
  EXPECT_NEAR(m.rms_angle_deg, 2.0, 1e-9);
  EXPECT_EQ(m.still_agreement, 0.0);
  EXPECT_EQ(m.moving_agreement, 0.0);
}

TEST(SimMetrics, InvalidRowsAndUnmatchedTimesAreSkipped) {
  const auto truth = Truth();
  Estimate est = truth;
  for (std::size_t i = 0; i < 100; ++i) {
    est[i].valid = false;
    est[i].p_nav_m.x() += 5.0;  // wrong while not valid: must not count
  }
  est.back().t_s += 0.003;  // no truth at this time
  const SimMetrics m = EvaluateSim(est, truth);
  EXPECT_EQ(m.matched_rows, truth.size() - 1);
  EXPECT_EQ(m.valid_rows, truth.size() - 101);
  EXPECT_EQ(m.max_abs_error_m.x(), 0.0);
}

TEST(Angles, TiltIsYawFreeAndTwistRecoversYaw) {
  EXPECT_NEAR(TiltDeg(Rz(40 * kRad) * Rx(3 * kRad), Rx(3 * kRad)), 0.0, 1e-9);
  EXPECT_NEAR(TiltDeg(Rx(5 * kRad), Rz(-70 * kRad) * Rx(2 * kRad)), 3.0, 1e-9);
  EXPECT_NEAR(AngleDeg(Rz(0.3), Rz(-0.2)), 0.5 / kRad, 1e-9);
  EXPECT_NEAR(AngleDeg(Rz(0.3), Eigen::Quaterniond(-Rz(0.3).coeffs())), 0.0, 1e-6);
  EXPECT_NEAR(TwistAboutZ(Rz(2.5)), 2.5, 1e-12);
  EXPECT_NEAR(TwistAboutZ(Rz(-3.0)), -3.0, 1e-12);
}

// BROAD-like ground truth at 100 Hz in an ENU frame with its own yaw: rest, a 1 m move along
// heading (east-north diagonal) with a lift of 0.2 m, rest, the move back, rest.
std::vector<GroundTruthRow> BroadTruth(double yaw_rad) {
  std::vector<GroundTruthRow> gt;
  const Eigen::Vector3d start(2.0, -1.0, 1.2);
  const Eigen::Vector3d dir = Rz(yaw_rad) * Eigen::Vector3d(1.0, 0.0, 0.2);
  for (int k = 0; k <= 3000; ++k) {
    GroundTruthRow g;
    g.t_s = k * 0.01;
    auto move = [](double t, double t0) {
      const double s = std::clamp((t - t0) / 4.0, 0.0, 1.0);
      return s * s * (3.0 - 2.0 * s);
    };
    const double u = move(g.t_s, 5.0) - move(g.t_s, 17.0);
    g.p_m = start + u * dir;
    g.q_enu_body = Rz(yaw_rad) * Rx(2.0 * kRad * u);
    g.moving = (g.t_s >= 5.0 && g.t_s <= 9.0) || (g.t_s >= 17.0 && g.t_s <= 21.0);
    gt.push_back(g);
  }
  return gt;
}

// The estimate of that motion in its own nav frame (yaw 0 at the start, origin at the start).
Estimate EstimateOf(const std::vector<GroundTruthRow>& gt, double yaw_rad) {
  Estimate est;
  for (const auto& g : gt) {
    EstimateRow r;
    r.t_s = g.t_s;
    r.p_nav_m = Rz(-yaw_rad) * (g.p_m - gt.front().p_m);
    r.q_nav_body = Rz(-yaw_rad) * g.q_enu_body;
    est.push_back(r);
  }
  return est;
}

TEST(BroadMetrics, YawAlignedPerfectEstimateHasZeroError) {
  const double yaw = 1.1;  // ground truth frame turned 63 deg from the estimate's nav frame
  const auto gt = BroadTruth(yaw);
  const BroadMetrics m = EvaluateBroad(EstimateOf(gt, yaw), gt);
  ASSERT_EQ(m.onsets.size(), 2u);
  EXPECT_NEAR(m.onsets[0].rest_end_s, 4.99, 1e-9);
  EXPECT_NEAR(m.onsets[0].yaw_offset_rad, yaw, 1e-9);
  for (const auto& h : m.horizons) {
    EXPECT_EQ(h.count, 2u);
    EXPECT_NEAR(h.max_m, 0.0, 1e-9) << h.horizon_s;
  }
  EXPECT_NEAR(m.inclination_rmse_deg, 0.0, 1e-6);
  EXPECT_GT(m.inclination_rows, 700u);
}

TEST(BroadMetrics, DisplacementErrorIsMeasuredInTheGroundTruthFrame) {
  const double yaw = -2.0;
  const auto gt = BroadTruth(yaw);
  Estimate est = EstimateOf(gt, yaw);
  // 0.1 m too far along the estimate's x from 0.5 s after the first onset to the next rest, and a 3
  // deg tilt error about body x during all motion.
  for (auto& r : est) {
    if (r.t_s >= 5.5 && r.t_s < 12.0) r.p_nav_m.x() += 0.1;
    const bool moving = (r.t_s >= 5.0 && r.t_s <= 9.0) || (r.t_s >= 17.0 && r.t_s <= 21.0);
    if (moving) r.q_nav_body = r.q_nav_body * Rx(3.0 * kRad);
  }
  const BroadMetrics m = EvaluateBroad(est, gt);
  ASSERT_EQ(m.onsets.size(), 2u);
  EXPECT_NEAR(m.onsets[0].error_m[0], 0.0, 1e-9);  // 0.5 s
  for (std::size_t h = 1; h < kBroadHorizons_s.size(); ++h) {
    EXPECT_NEAR(m.onsets[0].error_m[h], 0.1, 1e-9) << kBroadHorizons_s[h];
    EXPECT_NEAR(m.onsets[1].error_m[h], 0.0, 1e-9) << kBroadHorizons_s[h];
  }
  EXPECT_NEAR(m.horizons[2].mean_m, 0.05, 1e-9);
  EXPECT_NEAR(m.horizons[2].rms_m, 0.1 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.inclination_rmse_deg, 3.0, 1e-6);
}

TEST(BroadMetrics, NaNRowsAreTolerated) {
  const double yaw = 0.4;
  auto gt = BroadTruth(yaw);
  const Estimate est = EstimateOf(gt, yaw);
  const Eigen::Quaterniond nan_q(kNaN, kNaN, kNaN, kNaN);
  for (int k = 0; k < 50; ++k) gt[k].q_enu_body = nan_q;  // like BROAD: no attitude at first
  gt[499].q_enu_body = nan_q;                             // the last rest row of onset 1
  gt[499].p_m.x() = kNaN;
  gt[798].p_m.y() = kNaN;   // the 3 s horizon of onset 1 (4.98 s + 3 s)
  gt[1200].p_m.z() = kNaN;  // inside motion
  const BroadMetrics m = EvaluateBroad(est, gt);
  ASSERT_EQ(m.onsets.size(), 2u);
  EXPECT_NEAR(m.onsets[0].rest_end_s, 4.98, 1e-9);  // the last finite rest row
  EXPECT_EQ(m.nan_rows, 53u);
  for (const auto& h : m.horizons) EXPECT_NEAR(h.max_m, 0.0, 1e-9) << h.horizon_s;
  EXPECT_EQ(m.horizons[3].count, 1u);
  EXPECT_EQ(m.horizons[2].count, 2u);
  EXPECT_TRUE(std::isfinite(m.inclination_rmse_deg));
}

TEST(BroadMetrics, ReadsGroundTruthWithNaNCells) {
  const std::string path = ::testing::TempDir() + "/gt.csv";
  std::ofstream(path) << "t_s,px_m,py_m,pz_m,qw,qx,qy,qz,movement\n"
                         "0.0,1,2,3,nan,nan,nan,nan,0\n"
                         "0.0035,1,2,3,1,0,0,0,0\n"
                         "0.007,1.1,2,3,1,0,0,0,1\n";
  std::vector<GroundTruthRow> gt;
  std::string err;
  ASSERT_TRUE(ReadBroadGroundTruth(path, &gt, &err)) << err;
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_FALSE(gt[0].finite());
  EXPECT_TRUE(gt[1].finite());
  EXPECT_TRUE(gt[2].moving);
}

TEST(LoopMetrics, DistanceBetweenRestMeans) {
  Estimate est;
  for (int k = 0; k <= 400; ++k) {
    EstimateRow r;
    r.t_s = k * 0.1;
    if (r.t_s <= 10.0) {
      r.p_nav_m = Eigen::Vector3d::Zero();
    } else if (r.t_s >= 30.0) {
      r.p_nav_m = {0.3, 0.4, 0.12};
    } else {
      r.p_nav_m = {5, 5, 5};
    }
    est.push_back(r);
  }
  est[3].valid = false;
  est[3].p_nav_m = {100, 100, 100};  // invalid rows do not count
  const LoopMetrics m = EvaluateLoop(est, 0.0, 9.95, 30.0, 40.0);
  EXPECT_EQ(m.rows1, 99u);
  EXPECT_EQ(m.rows2, 101u);
  EXPECT_NEAR(m.horizontal_m, 0.5, 1e-9);
  EXPECT_NEAR(m.distance_m, std::sqrt(0.25 + 0.12 * 0.12), 1e-9);
  EXPECT_TRUE(std::isnan(EvaluateLoop(est, 50, 60, 0, 1).distance_m));
}

TEST(FootMetrics, ARotatedShiftedCopyOfTheTruthHasZeroErrorAndItsYaw) {
  std::vector<FootTruthRow> gt(200);
  Estimate est(200);
  const Eigen::Rotation2Dd turn(-0.7);  // the estimate's heading differs by -0.7 rad
  for (int k = 0; k < 200; ++k) {
    const double t = 0.01 * k;
    gt[k].t_s = t;
    gt[k].p_m = {std::sin(t), 0.3 * t, 0.1};
    gt[k].zero_velocity = k % 50 < 10 ? 1 : 0;
    est[k].t_s = t;
    const Eigen::Vector2d h = turn * (gt[k].p_m.head<2>() - gt[0].p_m.head<2>());
    est[k].p_nav_m = {h.x() + 5.0, h.y() - 2.0, 0.0};
    est[k].still = k % 50 < 5;  // half of each stance found, nothing else
  }
  const FootMetrics m = EvaluateFoot(est, gt);
  EXPECT_EQ(m.rows, 200u);
  EXPECT_NEAR(m.mean_error_2d_m, 0.0, 1e-12);
  EXPECT_NEAR(m.yaw_rad, 0.7, 1e-9);
  EXPECT_NEAR(m.stance_recall, 0.5, 1e-12);
  EXPECT_NEAR(m.stance_precision, 1.0, 1e-12);
  EXPECT_NEAR(m.longest_without_still_s, 0.46, 1e-9);
}

TEST(FootMetrics, CountsFromTheFirstValidRowAndNeverAlignedIsInfinite) {
  std::vector<FootTruthRow> gt(100);
  Estimate est(100);
  for (int k = 0; k < 100; ++k) {
    gt[k].t_s = est[k].t_s = 0.01 * k;
    gt[k].p_m = {0.01 * k, 0, 0};
    est[k].p_nav_m = {0.01 * k + (k >= 50 ? 0.2 : 0.0), 0, 0};  // 0.2 m off from row 50
    est[k].valid = k >= 20;
  }
  const FootMetrics m = EvaluateFoot(est, gt);
  EXPECT_EQ(m.valid_rows, 80u);
  EXPECT_NEAR(m.aligned_at_s, 0.2, 1e-12);
  EXPECT_TRUE(std::isnan(m.stance_recall));  // no labels
  EXPECT_GT(m.mean_error_2d_m, 0.0);
  EXPECT_LT(m.mean_error_2d_m, 0.2);
  for (auto& row : est) row.valid = false;
  EXPECT_TRUE(std::isinf(EvaluateFoot(est, gt).mean_error_2d_m));
}

TEST(FootMetrics, ReadsTheMirroredTruthRightHanded) {
  const std::string path = ::testing::TempDir() + "imupos_foot_gt.csv";
  {
    std::ofstream f(path);
    f << "t_s,px_m,py_m,pz_m,zv_best_shoe\n0,1,2,3,1\n0.005,1.5,2.5,3,0\n";
  }
  std::vector<FootTruthRow> gt;
  std::string err;
  ASSERT_TRUE(ReadFootGroundTruth(path, &gt, &err)) << err;
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[0].p_m, Eigen::Vector3d(1, -2, 3));
  EXPECT_EQ(gt[0].zero_velocity, 1);
  EXPECT_EQ(gt[1].zero_velocity, 0);
}

TEST(SampleEstimate, InterpolatesAndRefusesOutsideOrInvalid) {
  Estimate est(3);
  for (int k = 0; k < 3; ++k) {
    est[k].t_s = k;
    est[k].p_nav_m = {2.0 * k, 0, 0};
    est[k].q_nav_body = Rz(0.2 * k);
  }
  est[2].valid = false;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  ASSERT_TRUE(SampleEstimate(est, 0.25, &p, &q));
  EXPECT_NEAR(p.x(), 0.5, 1e-12);
  EXPECT_NEAR(TwistAboutZ(q), 0.05, 1e-12);
  EXPECT_TRUE(SampleEstimate(est, 1.0, &p));
  EXPECT_FALSE(SampleEstimate(est, 1.5, &p));  // next row invalid
  EXPECT_FALSE(SampleEstimate(est, -0.1, &p));
  EXPECT_FALSE(SampleEstimate(est, 2.5, &p));
}

TEST(Statistics, MedianAndQuantileIgnoreNonFinite) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  v.push_back(kNaN);
  EXPECT_DOUBLE_EQ(Median(v), 50.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.95), 95.05);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 100.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(JsonLine, FlatObjectWithNullForNonFinite) {
  JsonLine j;
  j.Add("a", 1.5).Add("b", kNaN).Add("s", "x\"y");
  EXPECT_EQ(j.str(), R"({"a":1.5,"b":null,"s":"x\"y"})");
}

TEST(Estimate, ReadsTheReplayColumnsWhenPresent) {
  const std::string path = ::testing::TempDir() + "/traj.csv";
  std::ofstream(path) << "t_s,px_m,py_m,pz_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,still"
                      << ",valid,state,drift_age_s,still_stat,still_threshold\n"
                      << "0,0,0,0,0,0,0,1,0,0,0,0,0,0,0,inf,1\n"
                      << "0.01,1,2,3,0,0,0,1,0,0,0,1,1,1,0,0.5,3\n";
  Estimate est;
  std::string err;
  ASSERT_TRUE(ReadEstimate(path, &est, &err)) << err;
  ASSERT_EQ(est.size(), 2u);
  EXPECT_FALSE(est[0].valid);
  EXPECT_TRUE(std::isinf(est[0].still_stat));
  EXPECT_TRUE(est[1].valid);
  EXPECT_TRUE(est[1].still);
  EXPECT_EQ(est[1].state, 1);
  EXPECT_EQ(est[1].still_threshold, 3.0);
  EXPECT_EQ(est[1].p_nav_m, Eigen::Vector3d(1, 2, 3));
}

TEST(Plots, AreSvgDocumentsOfBoundedSize) {
  const auto truth = Truth();
  Estimate est = truth;
  for (auto& r : est) {
    r.still_stat = r.still ? 0.8 : 40.0;
    r.still_threshold = 3.0;
  }
  std::vector<double> t;
  std::vector<bool> still;
  for (const auto& r : truth) {
    t.push_back(r.t_s);
    still.push_back(r.still);
  }
  for (const std::string& s : {TrajectoryPlot("t", est, truth), SimErrorPlot("e", est, truth),
                               StillnessPlot("s", est, t, still)}) {
    EXPECT_EQ(s.rfind("<svg ", 0), 0u);
    EXPECT_NE(s.find("</svg>"), std::string::npos);
    EXPECT_EQ(s.find("nan"), std::string::npos);
    EXPECT_LT(s.size(), 200000u);
  }
  const auto spans = svg::Spans({0, 1, 2, 3, 4}, {true, true, false, true, true});
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0], std::make_pair(0.0, 2.0));
  EXPECT_EQ(spans[1], std::make_pair(3.0, 4.0));
}

}  // namespace
}  // namespace imupos::eval
