#include "imupos/eval/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace imupos::eval {
namespace {

// Rows of two files are the same sample when their times agree this closely (the files print
// times with at least microsecond resolution).
constexpr double kSameTime_s = 1e-6;

// Index of the first row with t_s >= t (rows.size() when none).
std::size_t LowerBound(const Estimate& est, double t) {
  const auto it = std::lower_bound(est.begin(), est.end(), t,
                                   [](const EstimateRow& r, double x) { return r.t_s < x; });
  return static_cast<std::size_t>(it - est.begin());
}

std::size_t LowerBound(const std::vector<GroundTruthRow>& gt, double t) {
  const auto it = std::lower_bound(gt.begin(), gt.end(), t,
                                   [](const GroundTruthRow& r, double x) { return r.t_s < x; });
  return static_cast<std::size_t>(it - gt.begin());
}

// The ground-truth row nearest to t if it is within max_dt_s and finite, else nullptr.
const GroundTruthRow* GroundTruthAt(const std::vector<GroundTruthRow>& gt, double t,
                                    double max_dt_s) {
  const std::size_t j = LowerBound(gt, t);
  const GroundTruthRow* best = nullptr;
  double best_dt = max_dt_s;
  for (std::size_t k : {j == 0 ? j : j - 1, j}) {
    if (k >= gt.size()) continue;
    const double dt = std::fabs(gt[k].t_s - t);
    if (dt <= best_dt) {
      best_dt = dt;
      best = &gt[k];
    }
  }
  return (best != nullptr && best->finite()) ? best : nullptr;
}

double WrapPi(double a) {
  constexpr double kPi = 3.14159265358979323846;
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void FillStats(const std::vector<double>& e, HorizonStats* s) {
  s->count = e.size();
  if (e.empty()) return;
  double sum = 0.0, sum2 = 0.0, mx = 0.0;
  for (double v : e) {
    sum += v;
    sum2 += v * v;
    mx = std::max(mx, v);
  }
  const double n = static_cast<double>(e.size());
  s->mean_m = sum / n;
  s->rms_m = std::sqrt(sum2 / n);
  s->max_m = mx;
  s->median_m = Median(e);
}

}  // namespace

bool ReadEstimate(const std::string& path, Estimate* out, std::string* error) {
  std::vector<std::size_t> lines;
  if (!csv::ReadTrajCsv(path, out, error, &lines)) return false;
  for (std::size_t i = 1; i < out->size(); ++i) {
    if (!((*out)[i].t_s >= (*out)[i - 1].t_s)) {
      *error = path + ":" + std::to_string(lines[i]) + ": time goes backwards";
      return false;
    }
  }
  return true;
}

bool GroundTruthRow::finite() const { return p_m.allFinite() && q_enu_body.coeffs().allFinite(); }

bool ReadBroadGroundTruth(const std::string& path, std::vector<GroundTruthRow>* out,
                          std::string* error) {
  static const std::vector<std::string> kCols = {"t_s", "px_m", "py_m", "pz_m",    "qw",
                                                 "qx",  "qy",   "qz",   "movement"};
  csv::NumericCsv csv;
  if (!csv::ReadNumericCsv(path, kCols, &csv, error)) return false;
  std::size_t idx[9];
  for (std::size_t i = 0; i < 9; ++i) idx[i] = *csv.Column(kCols[i]);
  out->clear();
  out->reserve(csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& c = csv.rows[i];
    GroundTruthRow g;
    g.t_s = c[idx[0]];
    g.p_m = {c[idx[1]], c[idx[2]], c[idx[3]]};
    g.q_enu_body = Eigen::Quaterniond(c[idx[4]], c[idx[5]], c[idx[6]], c[idx[7]]);
    if (g.q_enu_body.coeffs().allFinite()) g.q_enu_body.normalize();
    g.moving = c[idx[8]] == 1.0;
    if (!std::isfinite(g.t_s) || (!out->empty() && !(g.t_s > out->back().t_s))) {
      *error = path + ":" + std::to_string(csv.line_numbers[i]) + ": time not increasing";
      return false;
    }
    out->push_back(g);
  }
  return true;
}

bool SampleEstimate(const Estimate& est, double t_s, Eigen::Vector3d* p_m, Eigen::Quaterniond* q) {
  if (est.empty() || !std::isfinite(t_s)) return false;
  const std::size_t j = LowerBound(est, t_s - kSameTime_s * 1e-3);
  if (j >= est.size()) return false;
  const EstimateRow& b = est[j];
  if (std::fabs(b.t_s - t_s) <= kSameTime_s * 1e-3) {
    if (!b.valid) return false;
    *p_m = b.p_nav_m;
    if (q != nullptr) *q = b.q_nav_body.normalized();
    return true;
  }
  if (j == 0) return false;
  const EstimateRow& a = est[j - 1];
  if (!a.valid || !b.valid) return false;
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  *p_m = a.p_nav_m + u * (b.p_nav_m - a.p_nav_m);
  if (q != nullptr) {
    *q = a.q_nav_body.normalized().slerp(u, b.q_nav_body.normalized());
  }
  return true;
}

double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  const double s = d.vec().norm();
  return 2.0 * std::atan2(s, std::fabs(d.w())) * kDegPerRad;
}

double TiltDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Vector3d ua = a.normalized().conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d ub = b.normalized().conjugate() * Eigen::Vector3d::UnitZ();
  return std::atan2(ua.cross(ub).norm(), ua.dot(ub)) * kDegPerRad;
}

double TwistAboutZ(const Eigen::Quaterniond& q) {
  if (q.w() == 0.0 && q.z() == 0.0) return 0.0;  // a pure half turn about a horizontal axis
  return WrapPi(2.0 * std::atan2(q.z(), q.w()));
}

SimMetrics EvaluateSim(const Estimate& est, const std::vector<csv::TrajRow>& truth) {
  SimMetrics m;
  if (!truth.empty()) {
    Eigen::Vector3d lo = truth.front().p_nav_m, hi = lo;
    for (const auto& t : truth) {
      lo = lo.cwiseMin(t.p_nav_m);
      hi = hi.cwiseMax(t.p_nav_m);
    }
    m.truth_range_m = hi - lo;
    for (int a = 0; a < 3; ++a) m.moved[a] = m.truth_range_m[a] > kMovedAxisRange_m;
  }
  double sum2_angle = 0.0;
  Eigen::Quaterniond q_err_first = Eigen::Quaterniond::Identity();
  double still_n = 0, still_ok = 0, moving_n = 0, moving_ok = 0;
  std::size_t k = 0;
  for (const auto& e : est) {
    while (k < truth.size() && truth[k].t_s < e.t_s - kSameTime_s) ++k;
    if (k >= truth.size()) break;
    const csv::TrajRow& t = truth[k];
    if (std::fabs(t.t_s - e.t_s) > kSameTime_s) continue;
    ++m.matched_rows;
    if (!e.valid) continue;
    const Eigen::Vector3d err = e.p_nav_m - t.p_nav_m;
    const double ang = AngleDeg(e.q_nav_body, t.q_nav_body);
    const Eigen::Quaterniond q_err = e.q_nav_body * t.q_nav_body.conjugate();
    if (m.valid_rows == 0) q_err_first = q_err;
    const double rot = AngleDeg(q_err * q_err_first.conjugate(), Eigen::Quaterniond::Identity());
    m.max_rotation_error_deg = m.valid_rows == 0 ? rot : std::max(m.max_rotation_error_deg, rot);
    m.final_rotation_error_deg = rot;
    if (m.valid_rows == 0) {
      m.max_abs_error_m = err.cwiseAbs();
      m.max_angle_deg = ang;
    } else {
      m.max_abs_error_m = m.max_abs_error_m.cwiseMax(err.cwiseAbs());
      m.max_angle_deg = std::max(m.max_angle_deg, ang);
    }
    ++m.valid_rows;
    sum2_angle += ang * ang;
    m.final_error_m = err;
    m.final_angle_deg = ang;
    if (t.still) {
      ++still_n;
      still_ok += e.still ? 1 : 0;
    } else {
      ++moving_n;
      moving_ok += e.still ? 0 : 1;
    }
  }
  if (m.valid_rows > 0) {
    m.final_error_norm_m = m.final_error_m.norm();
    m.rms_angle_deg = std::sqrt(sum2_angle / static_cast<double>(m.valid_rows));
  }
  if (still_n > 0) m.still_agreement = still_ok / still_n;
  if (moving_n > 0) m.moving_agreement = moving_ok / moving_n;
  return m;
}

BroadMetrics EvaluateBroad(const Estimate& est, const std::vector<GroundTruthRow>& gt) {
  BroadMetrics m;
  // Half the ground-truth sample interval, found from the data (uniform rate).
  double max_dt_s = 0.01;
  if (gt.size() > 2) {
    max_dt_s = 0.5 * (gt.back().t_s - gt.front().t_s) / static_cast<double>(gt.size() - 1) + 1e-6;
  }
  std::array<std::vector<double>, kBroadHorizons_s.size()> errors;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    if (!(gt[i].moving && !gt[i - 1].moving)) continue;
    // The last rest row with a finite ground truth.
    std::size_t r = i - 1;
    while (r > 0 && !gt[r].moving && !gt[r].finite()) --r;
    if (gt[r].moving || !gt[r].finite()) continue;
    Eigen::Vector3d pe0;
    Eigen::Quaterniond qe0;
    if (!SampleEstimate(est, gt[r].t_s, &pe0, &qe0)) continue;
    OnsetResult o;
    o.rest_end_s = gt[r].t_s;
    o.yaw_offset_rad = TwistAboutZ(gt[r].q_enu_body * qe0.conjugate());
    const Eigen::AngleAxisd yaw(o.yaw_offset_rad, Eigen::Vector3d::UnitZ());
    for (std::size_t h = 0; h < kBroadHorizons_s.size(); ++h) {
      o.error_m[h] = kNaN;
      const double t1 = gt[r].t_s + kBroadHorizons_s[h];
      const GroundTruthRow* g1 = GroundTruthAt(gt, t1, max_dt_s);
      Eigen::Vector3d pe1;
      if (g1 == nullptr || !SampleEstimate(est, g1->t_s, &pe1)) continue;
      const Eigen::Vector3d d_est = yaw * (pe1 - pe0);
      const Eigen::Vector3d d_gt = g1->p_m - gt[r].p_m;
      o.error_m[h] = (d_est - d_gt).norm();
      errors[h].push_back(o.error_m[h]);
    }
    m.onsets.push_back(o);
  }
  for (std::size_t h = 0; h < kBroadHorizons_s.size(); ++h) {
    m.horizons[h].horizon_s = kBroadHorizons_s[h];
    FillStats(errors[h], &m.horizons[h]);
  }
  double sum2 = 0.0, mx = 0.0;
  for (const auto& g : gt) {
    if (!g.finite()) {
      ++m.nan_rows;
      continue;
    }
    if (!g.moving) continue;
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    if (!SampleEstimate(est, g.t_s, &p, &q)) continue;
    const double tilt = TiltDeg(q, g.q_enu_body);
    sum2 += tilt * tilt;
    mx = std::max(mx, tilt);
    ++m.inclination_rows;
  }
  if (m.inclination_rows > 0) {
    m.inclination_rmse_deg = std::sqrt(sum2 / static_cast<double>(m.inclination_rows));
    m.inclination_max_deg = mx;
  }
  return m;
}

LoopMetrics EvaluateLoop(const Estimate& est, double rest1_start_s, double rest1_end_s,
                         double rest2_start_s, double rest2_end_s) {
  LoopMetrics m;
  auto mean = [&](double a, double b, std::size_t* n) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    *n = 0;
    for (const auto& e : est) {
      if (e.valid && e.t_s >= a && e.t_s <= b) {
        sum += e.p_nav_m;
        ++*n;
      }
    }
    return *n > 0 ? Eigen::Vector3d(sum / static_cast<double>(*n))
                  : Eigen::Vector3d(Eigen::Vector3d::Constant(kNaN));
  };
  m.mean1_m = mean(rest1_start_s, rest1_end_s, &m.rows1);
  m.mean2_m = mean(rest2_start_s, rest2_end_s, &m.rows2);
  if (m.rows1 > 0 && m.rows2 > 0) {
    const Eigen::Vector3d d = m.mean2_m - m.mean1_m;
    m.distance_m = d.norm();
    m.horizontal_m = d.head<2>().norm();
  }
  return m;
}

bool ReadFootGroundTruth(const std::string& path, std::vector<FootTruthRow>* out,
                         std::string* error) {
  static const std::vector<std::string> kCols = {"t_s", "px_m", "py_m", "pz_m"};
  csv::NumericCsv csv;
  if (!csv::ReadNumericCsv(path, kCols, &csv, error)) return false;
  std::size_t idx[4];
  for (std::size_t i = 0; i < 4; ++i) idx[i] = *csv.Column(kCols[i]);
  std::optional<std::size_t> zv;
  for (const std::string& name : csv.header) {
    if (!zv && name.rfind("zv_", 0) == 0) zv = csv.Column(name);
  }
  out->clear();
  out->reserve(csv.rows.size());
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& c = csv.rows[i];
    FootTruthRow g;
    g.t_s = c[idx[0]];
    g.p_m = {c[idx[1]], -c[idx[2]], c[idx[3]]};
    if (zv) g.zero_velocity = c[*zv] == 1.0 ? 1 : 0;
    if (!std::isfinite(g.t_s) || (!out->empty() && !(g.t_s > out->back().t_s))) {
      *error = path + ":" + std::to_string(csv.line_numbers[i]) + ": time not increasing";
      return false;
    }
    out->push_back(g);
  }
  return true;
}

FootMetrics EvaluateFoot(const Estimate& est, const std::vector<FootTruthRow>& gt) {
  FootMetrics m;
  std::vector<Eigen::Vector2d> e, t;
  std::size_t stance = 0, still = 0, both = 0;
  double last_still_s = kNaN;
  auto gt_less = [](const FootTruthRow& r, double ts) { return r.t_s < ts; };
  for (const EstimateRow& row : est) {
    const auto it = std::lower_bound(gt.begin(), gt.end(), row.t_s - 1e-7, gt_less);
    if (it == gt.end() || std::fabs(it->t_s - row.t_s) > 1e-6) continue;
    ++m.rows;
    if (!row.valid) continue;
    ++m.valid_rows;
    if (std::isnan(m.aligned_at_s)) {
      m.aligned_at_s = row.t_s;
      last_still_s = row.t_s;
      m.longest_without_still_s = 0.0;
    }
    e.push_back(row.p_nav_m.head<2>());
    t.push_back(it->p_m.head<2>());
    if (row.still) {
      m.longest_without_still_s = std::max(m.longest_without_still_s, row.t_s - last_still_s);
      last_still_s = row.t_s;
    }
    if (it->zero_velocity >= 0) {
      stance += it->zero_velocity == 1 ? 1 : 0;
      still += row.still ? 1 : 0;
      both += row.still && it->zero_velocity == 1 ? 1 : 0;
    }
  }
  if (e.empty()) {
    m.mean_error_2d_m = std::numeric_limits<double>::infinity();
    return m;
  }
  if (!est.empty() && std::isfinite(last_still_s)) {
    m.longest_without_still_s = std::max(m.longest_without_still_s, est.back().t_s - last_still_s);
  }
  // Both tracks from their first valid row; the rotation about z that best maps e onto t.
  const Eigen::Vector2d e0 = e.front(), t0 = t.front();
  double c = 0.0, s = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const Eigen::Vector2d a = e[i] - e0, b = t[i] - t0;
    c += a.dot(b);
    s += a.x() * b.y() - a.y() * b.x();
  }
  m.yaw_rad = std::atan2(s, c);
  const Eigen::Rotation2Dd r(m.yaw_rad);
  double sum = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) sum += (r * (e[i] - e0) - (t[i] - t0)).norm();
  m.mean_error_2d_m = sum / static_cast<double>(e.size());
  if (stance > 0) m.stance_recall = static_cast<double>(both) / static_cast<double>(stance);
  if (still > 0) m.stance_precision = static_cast<double>(both) / static_cast<double>(still);
  return m;
}

double Quantile(std::vector<double> values, double p) {
  values.erase(
      std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
      values.end());
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double u = pos - static_cast<double>(lo);
  return values[lo] + u * (values[hi] - values[lo]);
}

double Median(const std::vector<double>& values) { return Quantile(values, 0.5); }

JsonLine& JsonLine::Add(const std::string& key, double value) {
  char buf[40];
  if (std::isfinite(value)) {
    std::snprintf(buf, sizeof buf, "%.6g", value);
  } else {
    std::snprintf(buf, sizeof buf, "null");
  }
  body_ += (body_.empty() ? "\"" : ",\"") + key + "\":" + buf;
  return *this;
}

JsonLine& JsonLine::Add(const std::string& key, const std::string& value) {
  std::string escaped;
  for (char c : value) {
    if (c == '"' || c == '\\') escaped += '\\';
    escaped += c;
  }
  body_ += (body_.empty() ? "\"" : ",\"") + key + "\":\"" + escaped + "\"";
  return *this;
}

}  // namespace imupos::eval
