// A small hand-written SVG line-chart renderer for the accuracy plots (no dependencies).
// A figure is a grid of panels; each panel has line series, optional shaded time spans (bands)
// and linear or logarithmic axes. Long series are thinned to a few thousand points so that the
// files stay small.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace imupos::eval::svg {

struct Series {
  std::string label;  // legend text ("" for none)
  std::string color = "#1f77b4";
  std::vector<double> x, y;  // same length; non-finite points break the line
  double width = 1.2;
  bool dashed = false;
  bool step = false;    // draw as a step function (hold y until the next x)
  bool points = false;  // draw a dot per point instead of a line
};

// Shaded spans of x (e.g. "still" periods) drawn as a strip between two fractions of the panel
// height (0 bottom, 1 top).
struct Band {
  std::string label;
  std::string color = "#2ca02c";
  std::vector<std::pair<double, double>> spans;
  double y0_frac = 0.0, y1_frac = 1.0;
  double opacity = 0.25;
};

struct Panel {
  std::string title, x_label, y_label;
  bool log_y = false;         // non-positive values are dropped
  bool equal_aspect = false;  // one metre is the same length on both axes
  std::vector<Series> series;
  std::vector<Band> bands;
};

struct Figure {
  std::string title;
  int columns = 1;
  int panel_width = 860, panel_height = 260;
  std::vector<Panel> panels;
};

std::string Render(const Figure& figure);

// Runs of consecutive true flags as [x_first, x_next) spans (the last run ends at the last x).
std::vector<std::pair<double, double>> Spans(const std::vector<double>& x,
                                             const std::vector<bool>& flag);

}  // namespace imupos::eval::svg
