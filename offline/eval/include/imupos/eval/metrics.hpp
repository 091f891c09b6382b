// imupos::eval — accuracy metrics of an estimated trajectory (TRAJ.csv) against a reference:
// simulator truth, BROAD motion-capture ground truth, or a closed loop (the same place at two
// rests). Used by imupos-eval, the accuracy report (scripts/accuracy.sh) and the scenario tests.
// Not part of the service.
//
// Frames: the estimate is in the imupos nav frame (x the start heading, z up). Simulator truth is
// in the same frame. BROAD ground truth is ENU with its own yaw: only quantities that are yaw-free
// (tilt) or yaw-aligned per motion onset are compared with it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "imupos/csv/csv.hpp"

namespace imupos::eval {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

// An estimated trajectory: TRAJ.csv rows (csv.hpp) in time order. A file without the
// estimator's columns reads as valid rows with state -1 and the detector fields NaN.
using EstimateRow = csv::TrajRow;
using Estimate = std::vector<EstimateRow>;

// Reads a TRAJ.csv (csv::ReadTrajCsv, with whatever estimator columns it has). Rows must be in
// time order. False with "FILE:LINE: problem" in *error otherwise.
bool ReadEstimate(const std::string& path, Estimate* out, std::string* error);

// BROAD ground truth: t_s,px_m,py_m,pz_m,qw,qx,qy,qz,movement. NaN cells are kept as NaN.
struct GroundTruthRow {
  double t_s = 0.0;
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();  // marker body, ENU
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();
  bool moving = false;
  bool finite() const;  // position and quaternion all finite
};
bool ReadBroadGroundTruth(const std::string& path, std::vector<GroundTruthRow>* out,
                          std::string* error);

// The state of a time-ordered trajectory at time t_s: position linearly interpolated, attitude
// slerped between the neighbouring rows. False outside [first, last] time or when a neighbour is
// not valid.
bool SampleEstimate(const Estimate& est, double t_s, Eigen::Vector3d* p_m,
                    Eigen::Quaterniond* q = nullptr);

// Angle between two attitudes (deg), sign of q ignored.
double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// Tilt angle (deg) between two attitudes: the angle between the nav "up" axis seen in body axes,
// q_a^-1 z and q_b^-1 z. Independent of the yaw of either nav frame.
double TiltDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
// The rotation about nav z (rad) of q: the twist of its swing-twist decomposition about z.
double TwistAboutZ(const Eigen::Quaterniond& q);

// ---- simulator truth ----

struct SimMetrics {
  std::size_t matched_rows = 0;  // estimate rows with a truth row at the same time
  std::size_t valid_rows = 0;
  Eigen::Vector3d final_error_m = Eigen::Vector3d::Constant(kNaN);  // estimate - truth, last row
  double final_error_norm_m = kNaN;
  Eigen::Vector3d max_abs_error_m = Eigen::Vector3d::Constant(kNaN);  // over valid rows
  double final_angle_deg = kNaN;
  double max_angle_deg = kNaN;
  double rms_angle_deg = kNaN;
  // Error of the rotation since alignment: the angle of q_err(t) * q_err(t0)^-1 with
  // q_err = q_est * q_truth^-1 and t0 the first valid row. It leaves out the constant alignment
  // tilt that an accelerometer bias at one attitude makes unobservable, and is what the paper's
  // angle figures measure (the angle the device turned through, estimated against true).
  double max_rotation_error_deg = kNaN;
  double final_rotation_error_deg = kNaN;
  // Share of truth-still time the estimate called still, and of truth-moving time called moving
  // (valid rows only; NaN when there is no such time).
  double still_agreement = kNaN;
  double moving_agreement = kNaN;
  // Axes along which the truth moved: displacement range > kMovedAxisRange_m.
  std::array<bool, 3> moved{false, false, false};
  Eigen::Vector3d truth_range_m = Eigen::Vector3d::Zero();
};
constexpr double kMovedAxisRange_m = 0.05;

// Rows are matched by time (within 1 us); an estimate row without truth at its time is skipped.
SimMetrics EvaluateSim(const Estimate& est, const std::vector<csv::TrajRow>& truth);

// ---- BROAD ground truth ----

// The horizons of the README's short-horizon metric (s after a motion onset).
constexpr std::array<double, 5> kBroadHorizons_s{0.5, 1.0, 2.0, 3.0, 5.0};

struct HorizonStats {
  double horizon_s = 0.0;
  std::size_t count = 0;  // onsets with both ends available
  double mean_m = kNaN, median_m = kNaN, rms_m = kNaN, max_m = kNaN;
};

struct OnsetResult {
  double rest_end_s = 0.0;      // time of the last rest row before the motion
  double yaw_offset_rad = 0.0;  // rotation applied to the estimated displacement (about z)
  std::array<double, kBroadHorizons_s.size()> error_m{};  // NaN where not available
};

struct BroadMetrics {
  std::vector<OnsetResult> onsets;
  std::array<HorizonStats, kBroadHorizons_s.size()> horizons{};
  double inclination_rmse_deg = kNaN;  // over movement == 1 rows with finite truth
  double inclination_max_deg = kNaN;
  std::size_t inclination_rows = 0;
  std::size_t nan_rows = 0;  // ground-truth rows skipped for NaN
};

// For each motion onset after a rest (movement 0 -> 1): the error of the estimated displacement
// from the last rest row to h s later against the ground-truth displacement, with the estimate
// rotated about z by the yaw difference between ground truth and estimate at that rest row (the
// nearest finite ground-truth attitude within the rest). Plus the inclination error during motion.
BroadMetrics EvaluateBroad(const Estimate& est, const std::vector<GroundTruthRow>& gt);

// ---- closed loop ----

struct LoopMetrics {
  std::size_t rows1 = 0, rows2 = 0;  // valid rows inside each rest
  Eigen::Vector3d mean1_m = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d mean2_m = Eigen::Vector3d::Constant(kNaN);
  double distance_m = kNaN;  // |mean2 - mean1|, NaN when a rest has no valid row
  double horizontal_m = kNaN;
};
LoopMetrics EvaluateLoop(const Estimate& est, double rest1_start_s, double rest1_end_s,
                         double rest2_start_s, double rest2_end_s);

// ---- foot-mounted walks (PyShoe) ----

struct FootTruthRow {
  double t_s = 0.0;
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();  // foot position, right-handed z up
  int zero_velocity = -1;  // the truth-tuned zero-velocity label: 1, 0, or -1 (none)
};
// t_s,px_m,py_m,pz_m and the first zv_* column if there is one. The recordings' horizontal
// frame is mirrored: y is negated here, so the truth is right-handed like the estimate.
bool ReadFootGroundTruth(const std::string& path, std::vector<FootTruthRow>* out,
                         std::string* error);

struct FootMetrics {
  std::size_t rows = 0;        // estimate rows with a truth row at the same time
  std::size_t valid_rows = 0;  // of which aligned
  double aligned_at_s = kNaN;  // first valid row; NaN: never aligned
  // PyShoe's metric: the mean over the valid rows of the horizontal distance between estimate
  // and truth, both moved to start at the first valid row and the estimate turned about z by
  // the least-squares rotation (yaw is unobservable). Infinite when never aligned.
  double mean_error_2d_m = kNaN;
  double yaw_rad = kNaN;
  // Stance detection against the oracle labels (scoring only; NaN without labels): share of
  // labelled stance rows the estimate called still, and of still rows that are labelled stance.
  double stance_recall = kNaN;
  double stance_precision = kNaN;
  double longest_without_still_s = kNaN;  // longest valid stretch with no still row
};
FootMetrics EvaluateFoot(const Estimate& est, const std::vector<FootTruthRow>& gt);

// ---- statistics ----

// Median and p-th quantile (linear between order statistics, p in [0, 1]) of the finite values.
double Quantile(std::vector<double> values, double p);
double Median(const std::vector<double>& values);

// Minimal JSON: a flat object of numbers and strings, in insertion order ("nan"/"inf" as null).
class JsonLine {
 public:
  JsonLine& Add(const std::string& key, double value);
  JsonLine& Add(const std::string& key, const std::string& value);
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

}  // namespace imupos::eval
