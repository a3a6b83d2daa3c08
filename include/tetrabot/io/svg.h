// Small self-contained SVG line plots for analysis figures: axes with ticks,
// labelled series, vertical marker lines, a legend. No external resources, so
// a figure opens offline and embeds in an HTML report as it is.
#pragma once

#include <string>
#include <vector>

namespace tetrabot::io {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color = "";        // "" picks from the palette
  bool points = false;           // markers instead of a line
};

struct PlotMarker {
  double x;                      // a vertical line at x
  std::string label;
  std::string color = "#888888";
};

struct Plot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  bool equal_axes = false;       // same scale on x and y (paths on the ground)
  int width = 720;               // px
  int height = 440;              // px
};

// The plot as an SVG document. Non-finite points are skipped.
std::string ToSvg(const Plot& plot);

}  // namespace tetrabot::io
