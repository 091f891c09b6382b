#include "imupos/eval/plots.hpp"

#include <algorithm>
#include <cmath>

#include "imupos/eval/svg.hpp"

namespace imupos::eval {
namespace {

constexpr const char* kAxisColor[3] = {"#d62728", "#2ca02c", "#1f77b4"};
constexpr const char* kEstColor = "#d62728";
constexpr const char* kRefColor = "#222222";
// Horizon of the BROAD snippets, s (the longest metric horizon).
constexpr double kSnippet_s = 5.0;
// Every n-th ground-truth row of a snippet is drawn (285 Hz is far more than a plot needs).
constexpr std::size_t kSnippetStride = 6;

// An estimate's positions, axis a against axis b (gaps where not valid).
svg::Series EstimateXy(const std::string& label, const std::string& color, const Estimate& est,
                       int a, int b) {
  svg::Series s;
  s.label = label;
  s.color = color;
  for (const auto& r : est) {
    s.x.push_back(r.valid ? r.p_nav_m[a] : kNaN);
    s.y.push_back(r.valid ? r.p_nav_m[b] : kNaN);
  }
  return s;
}

// A reference's positions (dashed).
svg::Series TruthXy(const std::string& label, const std::string& color,
                    const std::vector<csv::TrajRow>& rows, int a, int b) {
  svg::Series s;
  s.label = label;
  s.color = color;
  s.dashed = true;
  for (const auto& r : rows) {
    s.x.push_back(r.p_nav_m[a]);
    s.y.push_back(r.p_nav_m[b]);
  }
  return s;
}

}  // namespace

std::string TrajectoryPlot(const std::string& title, const Estimate& est,
                           const std::vector<csv::TrajRow>& truth) {
  svg::Figure f;
  f.title = title;
  f.columns = 2;
  f.panel_width = 520;
  f.panel_height = 400;
  const char* names[2] = {"top view (x forward, y left)", "side view (x forward, z up)"};
  const int second[2] = {1, 2};
  for (int v = 0; v < 2; ++v) {
    svg::Panel p;
    p.title = names[v];
    p.x_label = "x (m)";
    p.y_label = v == 0 ? "y (m)" : "z (m)";
    p.equal_aspect = true;
    if (!truth.empty()) p.series.push_back(TruthXy("truth", kRefColor, truth, 0, second[v]));
    p.series.push_back(EstimateXy("estimate", kEstColor, est, 0, second[v]));
    f.panels.push_back(p);
  }
  return svg::Render(f);
}

std::string SimErrorPlot(const std::string& title, const Estimate& est,
                         const std::vector<csv::TrajRow>& truth) {
  svg::Panel pos, ang;
  pos.title = "position error (estimate - truth)";
  pos.x_label = ang.x_label = "t (s)";
  pos.y_label = "m";
  ang.title = "attitude error (angle between estimated and true attitude)";
  ang.y_label = "deg";
  svg::Series e[3], a;
  const char* axis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    e[i].label = axis[i];
    e[i].color = kAxisColor[i];
  }
  a.label = "angle";
  a.color = "#9467bd";
  std::vector<double> t_ref;
  std::vector<bool> still_ref;
  std::size_t k = 0;
  for (const auto& r : est) {
    while (k < truth.size() && truth[k].t_s < r.t_s - 1e-6) ++k;
    if (k >= truth.size()) break;
    if (std::fabs(truth[k].t_s - r.t_s) > 1e-6) continue;
    const Eigen::Vector3d d = r.p_nav_m - truth[k].p_nav_m;
    for (int i = 0; i < 3; ++i) {
      e[i].x.push_back(r.t_s);
      e[i].y.push_back(r.valid ? d[i] : kNaN);
    }
    a.x.push_back(r.t_s);
    a.y.push_back(r.valid ? AngleDeg(r.q_nav_body, truth[k].q_nav_body) : kNaN);
    t_ref.push_back(truth[k].t_s);
    still_ref.push_back(truth[k].still);
  }
  svg::Band b;
  b.label = "truth still";
  b.color = "#999999";
  b.opacity = 0.15;
  b.spans = svg::Spans(t_ref, still_ref);
  for (auto& s : e) pos.series.push_back(s);
  pos.bands.push_back(b);
  ang.series.push_back(a);
  ang.bands.push_back(b);
  svg::Figure f;
  f.title = title;
  f.panels = {pos, ang};
  return svg::Render(f);
}

std::string StillnessPlot(const std::string& title, const Estimate& est,
                          const std::vector<double>& reference_t_s,
                          const std::vector<bool>& reference_still) {
  svg::Panel p;
  p.title = "stillness detector: statistic (still when below the threshold)";
  p.x_label = "t (s)";
  p.y_label = "statistic (log)";
  p.log_y = true;
  svg::Series stat, thr;
  stat.label = "statistic";
  stat.color = "#1f77b4";
  stat.width = 0.8;
  thr.label = "threshold";
  thr.color = "#d62728";
  thr.dashed = true;
  thr.step = true;
  std::vector<double> t;
  std::vector<bool> still;
  for (const auto& r : est) {
    stat.x.push_back(r.t_s);
    stat.y.push_back(r.still_stat);
    thr.x.push_back(r.t_s);
    thr.y.push_back(r.still_threshold);
    t.push_back(r.t_s);
    still.push_back(r.still);
  }
  p.series = {stat, thr};
  svg::Band be;
  be.label = "estimate still";
  be.color = "#2ca02c";
  be.y0_frac = 0.0;
  be.y1_frac = 0.06;
  be.opacity = 0.8;
  be.spans = svg::Spans(t, still);
  p.bands.push_back(be);
  if (!reference_t_s.empty()) {
    svg::Band br;
    br.label = "reference still";
    br.color = "#555555";
    br.y0_frac = 0.94;
    br.y1_frac = 1.0;
    br.opacity = 0.6;
    br.spans = svg::Spans(reference_t_s, reference_still);
    p.bands.push_back(br);
  }
  svg::Figure f;
  f.title = title;
  f.panel_height = 300;
  f.panels = {p};
  return svg::Render(f);
}

std::string BroadTrajectoryPlot(const std::string& title, const Estimate& est,
                                const std::vector<GroundTruthRow>& gt, const BroadMetrics& m) {
  svg::Panel p[2];
  const int second[2] = {1, 2};
  p[0].title = "displacement over 5 s after each onset, top view (ENU; estimate yaw-aligned)";
  p[1].title = "side view";
  for (int v = 0; v < 2; ++v) {
    p[v].x_label = "east (m)";
    p[v].y_label = v == 0 ? "north (m)" : "up (m)";
    p[v].equal_aspect = true;
  }
  bool first = true;
  for (const auto& o : m.onsets) {
    Eigen::Vector3d pe0;
    Eigen::Quaterniond qe0;
    if (!SampleEstimate(est, o.rest_end_s, &pe0, &qe0)) continue;
    const Eigen::AngleAxisd yaw(o.yaw_offset_rad, Eigen::Vector3d::UnitZ());
    const auto begin =
        std::lower_bound(gt.begin(), gt.end(), o.rest_end_s,
                         [](const GroundTruthRow& r, double x) { return r.t_s < x; });
    if (begin == gt.end()) continue;
    const Eigen::Vector3d g0 = begin->p_m;
    svg::Series ref[2], es[2];
    for (int v = 0; v < 2; ++v) {
      ref[v].color = kRefColor;
      es[v].color = kEstColor;
      if (first) {
        ref[v].label = "ground truth";
        es[v].label = "estimate";
      }
    }
    for (auto it = begin; it < gt.end() && it->t_s <= o.rest_end_s + kSnippet_s;
         it += std::min<std::ptrdiff_t>(kSnippetStride, gt.end() - it)) {
      Eigen::Vector3d pe;
      const bool ok = SampleEstimate(est, it->t_s, &pe);
      const Eigen::Vector3d d = ok ? Eigen::Vector3d(g0 + yaw * (pe - pe0))
                                   : Eigen::Vector3d(Eigen::Vector3d::Constant(kNaN));
      for (int v = 0; v < 2; ++v) {
        ref[v].x.push_back(it->p_m.x());
        ref[v].y.push_back(it->p_m[second[v]]);
        es[v].x.push_back(d.x());
        es[v].y.push_back(d[second[v]]);
      }
    }
    for (int v = 0; v < 2; ++v) {
      p[v].series.push_back(ref[v]);
      p[v].series.push_back(es[v]);
    }
    first = false;
  }
  svg::Figure f;
  f.title = title;
  f.columns = 2;
  f.panel_width = 560;
  f.panel_height = 420;
  f.panels = {p[0], p[1]};
  return svg::Render(f);
}

namespace {

// The displacement error after each onset against the time since it, and the medians at the
// metric's horizons.
svg::Panel DisplacementErrorPanel(const Estimate& est, const std::vector<GroundTruthRow>& gt,
                                  const BroadMetrics& m) {
  svg::Panel pe;
  pe.title = "displacement error against time since each onset (log)";
  pe.x_label = "time since the end of the rest (s)";
  pe.y_label = "m";
  pe.log_y = true;
  for (const auto& o : m.onsets) {
    Eigen::Vector3d pe0;
    if (!SampleEstimate(est, o.rest_end_s, &pe0)) continue;
    const Eigen::AngleAxisd yaw(o.yaw_offset_rad, Eigen::Vector3d::UnitZ());
    const auto begin =
        std::lower_bound(gt.begin(), gt.end(), o.rest_end_s,
                         [](const GroundTruthRow& r, double x) { return r.t_s < x; });
    if (begin == gt.end()) continue;
    svg::Series s;
    s.color = "#1f77b4";
    s.width = 0.9;
    for (auto it = begin; it < gt.end() && it->t_s <= o.rest_end_s + kSnippet_s;
         it += std::min<std::ptrdiff_t>(kSnippetStride, gt.end() - it)) {
      Eigen::Vector3d p1;
      double e = kNaN;
      if (it->finite() && SampleEstimate(est, it->t_s, &p1)) {
        e = (yaw * (p1 - pe0) - (it->p_m - begin->p_m)).norm();
      }
      s.x.push_back(it->t_s - o.rest_end_s);
      s.y.push_back(e);
    }
    pe.series.push_back(s);
  }
  svg::Series med;
  med.label = "median at the horizons";
  med.color = "#d62728";
  med.points = true;
  for (const auto& h : m.horizons) {
    med.x.push_back(h.horizon_s);
    med.y.push_back(h.median_m);
  }
  pe.series.push_back(med);
  if (!pe.series.empty()) pe.series.front().label = "one onset";
  return pe;
}

// The inclination error over the whole recording, with the ground truth's motion as bands.
svg::Panel InclinationErrorPanel(const Estimate& est, const std::vector<GroundTruthRow>& gt) {
  svg::Panel pi;
  pi.title = "inclination error (angle between estimated and true up axis in body axes)";
  pi.x_label = "t (s)";
  pi.y_label = "deg";
  svg::Series inc;
  inc.label = "inclination error";
  inc.color = "#9467bd";
  inc.width = 0.8;
  std::vector<double> t;
  std::vector<bool> moving;
  for (const auto& g : gt) {
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    inc.x.push_back(g.t_s);
    inc.y.push_back(g.finite() && SampleEstimate(est, g.t_s, &p, &q) ? TiltDeg(q, g.q_enu_body)
                                                                     : kNaN);
    t.push_back(g.t_s);
    moving.push_back(g.moving);
  }
  pi.series.push_back(inc);
  svg::Band b;
  b.label = "ground truth moving";
  b.color = "#999999";
  b.opacity = 0.15;
  b.spans = svg::Spans(t, moving);
  pi.bands.push_back(b);
  return pi;
}

}  // namespace

std::string BroadErrorPlot(const std::string& title, const Estimate& est,
                           const std::vector<GroundTruthRow>& gt, const BroadMetrics& m) {
  svg::Figure f;
  f.title = title;
  f.panels = {DisplacementErrorPanel(est, gt, m), InclinationErrorPanel(est, gt)};
  return svg::Render(f);
}

}  // namespace imupos::eval
