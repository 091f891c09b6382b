#include "listen/plot.hpp"

#include "imupos/eval/plots.hpp"
#include "imupos/eval/svg.hpp"

namespace imupos::listen {

std::string Plot(const std::map<std::string, Device>& devices,
                 const std::vector<csv::TrajRow>& truth) {
  if (devices.size() == 1) {
    return eval::TrajectoryPlot("imupos-listen: " + devices.begin()->first,
                                devices.begin()->second.track, truth);
  }
  static const char* const kColors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                        "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  namespace svg = eval::svg;
  svg::Figure f;
  f.title = "imupos-listen: " + std::to_string(devices.size()) + " devices";
  f.columns = 2;
  f.panel_width = 520;
  f.panel_height = 400;
  const char* names[2] = {"top view (x forward, y left)", "side view (x forward, z up)"};
  for (int v = 0; v < 2; ++v) {
    const int b = v == 0 ? 1 : 2;
    svg::Panel p;
    p.title = names[v];
    p.x_label = "x (m)";
    p.y_label = v == 0 ? "y (m)" : "z (m)";
    p.equal_aspect = true;
    if (!truth.empty()) {
      svg::Series s;
      s.label = "truth";
      s.color = "#222222";
      s.dashed = true;
      for (const auto& r : truth) {
        s.x.push_back(r.p_nav_m[0]);
        s.y.push_back(r.p_nav_m[b]);
      }
      p.series.push_back(s);
    }
    std::size_t i = 0;
    for (const auto& [id, d] : devices) {
      svg::Series s;
      // A legend for the first few only: with many devices it would cover the plot.
      s.label = i < 8 ? id : "";
      s.color = kColors[i++ % 8];
      for (const auto& r : d.track) {
        s.x.push_back(r.valid ? r.p_nav_m[0] : eval::kNaN);
        s.y.push_back(r.valid ? r.p_nav_m[b] : eval::kNaN);
      }
      p.series.push_back(s);
    }
    f.panels.push_back(p);
  }
  return svg::Render(f);
}

}  // namespace imupos::listen
