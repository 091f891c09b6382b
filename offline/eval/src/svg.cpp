#include "imupos/eval/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace imupos::eval::svg {
namespace {

// Series longer than this are thinned (per bucket of indices: first, min, max, last).
constexpr std::size_t kMaxPoints = 1000;
// Margins of a panel in pixels: room for tick labels, axis titles and the legend.
constexpr double kLeft = 62, kRight = 150, kTop = 24, kBottom = 36;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string Num2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') {
      o += "&lt;";
    } else if (c == '>') {
      o += "&gt;";
    } else if (c == '&') {
      o += "&amp;";
    } else {
      o += c;
    }
  }
  return o;
}

std::string TickLabel(double v) {
  char buf[32];
  if (v == 0.0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e4 || a < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.4g", v);
  }
  return buf;
}

// "Nice" linear ticks (1, 2, 5 x 10^k) covering [lo, hi].
std::vector<double> LinearTicks(double lo, double hi) {
  const double span = hi - lo;
  const double raw = span / 6.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (span / step <= 7.0) break;
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) {
    t.push_back(std::fabs(v) < 1e-12 * span ? 0.0 : v);
  }
  return t;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool ok() const { return lo <= hi; }
};

// Indices kept when thinning a series of n points.
std::vector<std::size_t> Thin(const std::vector<double>& y, std::size_t n) {
  std::vector<std::size_t> keep;
  if (n <= kMaxPoints) {
    for (std::size_t i = 0; i < n; ++i) keep.push_back(i);
    return keep;
  }
  const std::size_t buckets = kMaxPoints / 4;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t a = b * n / buckets, e = (b + 1) * n / buckets;
    if (a >= e) continue;
    std::size_t mn = a, mx = a;
    for (std::size_t i = a; i < e; ++i) {
      if (!std::isfinite(y[i])) {
        keep.push_back(i);  // keep breaks visible
        continue;
      }
      if (!std::isfinite(y[mn]) || y[i] < y[mn]) mn = i;
      if (!std::isfinite(y[mx]) || y[i] > y[mx]) mx = i;
    }
    keep.push_back(a);
    keep.push_back(std::min(mn, mx));
    keep.push_back(std::max(mn, mx));
    keep.push_back(e - 1);
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  return keep;
}

void RenderPanel(const Panel& p, double ox, double oy, double w, double h, std::string* out) {
  const double pw = w - kLeft - kRight, ph = h - kTop - kBottom;
  const double px0 = ox + kLeft, py0 = oy + kTop;
  Range rx, ry;
  for (const auto& s : p.series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (p.log_y && s.y[i] <= 0.0) continue;
      rx.Add(s.x[i]);
      ry.Add(p.log_y ? std::log10(s.y[i]) : s.y[i]);
    }
  }
  for (const auto& b : p.bands) {
    for (const auto& sp : b.spans) {
      rx.Add(sp.first);
      rx.Add(sp.second);
    }
  }
  if (!rx.ok()) rx = {0.0, 1.0};
  if (!ry.ok()) ry = {0.0, 1.0};
  if (rx.hi - rx.lo < 1e-9) {
    rx.lo -= 0.5;
    rx.hi += 0.5;
  }
  if (ry.hi - ry.lo < 1e-9) {
    ry.lo -= p.log_y ? 0.5 : std::max(0.05, 0.5 * std::fabs(ry.lo));
    ry.hi += p.log_y ? 0.5 : std::max(0.05, 0.5 * std::fabs(ry.hi));
  }
  if (p.log_y) {
    ry.lo = std::floor(ry.lo);
    ry.hi = std::ceil(ry.hi);
  } else {
    const double pad = 0.05 * (ry.hi - ry.lo);
    ry.lo -= pad;
    ry.hi += pad;
  }
  if (p.equal_aspect) {
    // Widen the narrower range so one unit spans the same number of pixels on both axes.
    const double sx = (rx.hi - rx.lo) / pw, sy = (ry.hi - ry.lo) / ph;
    if (sx > sy) {
      const double c = 0.5 * (ry.lo + ry.hi), half = 0.5 * sx * ph;
      ry = {c - half, c + half};
    } else {
      const double c = 0.5 * (rx.lo + rx.hi), half = 0.5 * sy * pw;
      rx = {c - half, c + half};
    }
  }
  auto X = [&](double x) { return px0 + (x - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto Y = [&](double y) {
    const double v = p.log_y ? std::log10(y) : y;
    return py0 + ph - (v - ry.lo) / (ry.hi - ry.lo) * ph;
  };
  std::string& o = *out;
  o += "<g>\n<rect x=\"" + Num(px0) + "\" y=\"" + Num(py0) + "\" width=\"" + Num(pw) +
       "\" height=\"" + Num(ph) + "\" fill=\"white\" stroke=\"#444\"/>\n";
  o += "<text x=\"" + Num(px0) + "\" y=\"" + Num(py0 - 7) + "\" font-weight=\"bold\">" +
       Escape(p.title) + "</text>\n";
  // Bands under the lines.
  for (const auto& b : p.bands) {
    const double y0 = py0 + ph * (1.0 - b.y1_frac), hh = ph * (b.y1_frac - b.y0_frac);
    for (const auto& sp : b.spans) {
      o += "<rect x=\"" + Num(X(sp.first)) + "\" y=\"" + Num(y0) + "\" width=\"" +
           Num(std::max(0.5, X(sp.second) - X(sp.first))) + "\" height=\"" + Num(hh) +
           "\" fill=\"" + b.color + "\" fill-opacity=\"" + Num2(b.opacity) + "\"/>\n";
    }
  }
  // Grid and ticks.
  for (double t : LinearTicks(rx.lo, rx.hi)) {
    const std::string xs = Num(X(t));
    o += "<line x1=\"" + xs + "\" y1=\"" + Num(py0) + "\" x2=\"" + xs + "\" y2=\"" + Num(py0 + ph) +
         "\" stroke=\"#ddd\"/>\n";
    o += "<text x=\"" + xs + "\" y=\"" + Num(py0 + ph + 14) + "\" text-anchor=\"middle\">" +
         TickLabel(t) + "</text>\n";
  }
  std::vector<double> yt;
  if (p.log_y) {
    for (double e = ry.lo; e <= ry.hi + 1e-9; e += 1.0) yt.push_back(std::pow(10.0, e));
  } else {
    yt = LinearTicks(ry.lo, ry.hi);
  }
  for (double t : yt) {
    const std::string ys = Num(Y(t));
    o += "<line x1=\"" + Num(px0) + "\" y1=\"" + ys + "\" x2=\"" + Num(px0 + pw) + "\" y2=\"" + ys +
         "\" stroke=\"#ddd\"/>\n";
    o += "<text x=\"" + Num(px0 - 4) + "\" y=\"" + Num(Y(t) + 4) + "\" text-anchor=\"end\">" +
         TickLabel(t) + "</text>\n";
  }
  o += "<text x=\"" + Num(px0 + pw / 2) + "\" y=\"" + Num(py0 + ph + 30) +
       "\" text-anchor=\"middle\">" + Escape(p.x_label) + "</text>\n";
  o += "<text transform=\"translate(" + Num(ox + 14) + "," + Num(py0 + ph / 2) +
       ") rotate(-90)\" text-anchor=\"middle\">" + Escape(p.y_label) + "</text>\n";
  // Series, clipped to the plot area.
  static int clip_id = 0;
  const std::string clip = "c" + std::to_string(++clip_id);
  o += "<clipPath id=\"" + clip + "\"><rect x=\"" + Num(px0) + "\" y=\"" + Num(py0) +
       "\" width=\"" + Num(pw) + "\" height=\"" + Num(ph) + "\"/></clipPath>\n";
  o += "<g clip-path=\"url(#" + clip + ")\">\n";
  for (const auto& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const std::vector<std::size_t> keep = Thin(s.y, n);
    if (s.points) {
      for (std::size_t i : keep) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (p.log_y && s.y[i] <= 0)) continue;
        o += "<circle cx=\"" + Num(X(s.x[i])) + "\" cy=\"" + Num(Y(s.y[i])) +
             "\" r=\"2.2\" fill=\"" + s.color + "\"/>\n";
      }
      continue;
    }
    std::string d;
    bool pen = false;
    double last_y = 0.0;
    for (std::size_t i : keep) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && !(p.log_y && s.y[i] <= 0.0);
      if (!ok) {
        pen = false;
        continue;
      }
      if (pen && s.step) d += "L" + Num(X(s.x[i])) + " " + Num(last_y);
      d += (pen ? "L" : "M") + Num(X(s.x[i])) + " " + Num(Y(s.y[i]));
      last_y = Y(s.y[i]);
      pen = true;
    }
    if (d.empty()) continue;
    o += "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + s.color + "\" stroke-width=\"" +
         Num(s.width) + "\"" + (s.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>\n";
  }
  o += "</g>\n";
  // Legend to the right.
  double ly = py0 + 10;
  auto legend = [&](const std::string& label, const std::string& color, bool box, bool dashed) {
    if (label.empty()) return;
    const double lx = px0 + pw + 10;
    if (box) {
      o += "<rect x=\"" + Num(lx) + "\" y=\"" + Num(ly - 8) +
           "\" width=\"18\" height=\"10\" fill=\"" + color + "\" fill-opacity=\"0.4\"/>\n";
    } else {
      o += "<line x1=\"" + Num(lx) + "\" y1=\"" + Num(ly - 3) + "\" x2=\"" + Num(lx + 18) +
           "\" y2=\"" + Num(ly - 3) + "\" stroke=\"" + color + "\" stroke-width=\"2\"" +
           (dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>\n";
    }
    o +=
        "<text x=\"" + Num(lx + 24) + "\" y=\"" + Num(ly + 1) + "\">" + Escape(label) + "</text>\n";
    ly += 16;
  };
  for (const auto& s : p.series) legend(s.label, s.color, false, s.dashed);
  for (const auto& b : p.bands) legend(b.label, b.color, true, false);
  o += "</g>\n";
}

}  // namespace

std::string Render(const Figure& f) {
  const int cols = std::max(1, f.columns);
  const int rows = static_cast<int>((f.panels.size() + static_cast<std::size_t>(cols) - 1) /
                                    static_cast<std::size_t>(cols));
  const double title_h = f.title.empty() ? 0.0 : 26.0;
  const double width = cols * f.panel_width;
  const double height = title_h + rows * f.panel_height;
  std::string o;
  o += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Num(width) + "\" height=\"" +
       Num(height) + "\" viewBox=\"0 0 " + Num(width) + " " + Num(height) +
       "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  o += "<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n";
  if (!f.title.empty()) {
    o += "<text x=\"10\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" + Escape(f.title) +
         "</text>\n";
  }
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int c = static_cast<int>(i) % cols, r = static_cast<int>(i) / cols;
    RenderPanel(f.panels[i], c * f.panel_width, title_h + r * f.panel_height, f.panel_width,
                f.panel_height, &o);
  }
  o += "</svg>\n";
  return o;
}

std::vector<std::pair<double, double>> Spans(const std::vector<double>& x,
                                             const std::vector<bool>& flag) {
  std::vector<std::pair<double, double>> spans;
  const std::size_t n = std::min(x.size(), flag.size());
  std::size_t i = 0;
  while (i < n) {
    if (!flag[i]) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && flag[j]) ++j;
    spans.emplace_back(x[i], j < n ? x[j] : x[n - 1]);
    i = j;
  }
  return spans;
}

}  // namespace imupos::eval::svg
