// Log–log PNG plots of the convergence studies through the gnuplot runner
// (lib/output/gnuplot_runner.hpp: a temporary renamed into place, never a half-drawn plot):
// the data are written inline into the script (gnuplot 5 datablocks).
// Reference slopes are dashed lines y = y0 (x/x0)^order.
#pragma once

#include <string>
#include <vector>

namespace enrich::converge {

struct Series {
  std::string title;
  std::vector<double> x, y;  ///< points with y ≤ 0 or non-finite are left out (log axes)
  std::vector<std::string> labels = {};  ///< optional text drawn beside each point
};

/// A vertical line at x with a label: a value with no place on a log y axis
/// (the exact engine's time, whose error is 0).
struct VerticalMark {
  double x;
  std::string label;
};

struct ReferenceSlope {
  double order;
  double x0, y0;  ///< the line passes through (x0, y0)
};

struct LogLogPlot {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<ReferenceSlope> slopes;
  std::vector<VerticalMark> marks = {};
  bool reverse_x = false;  ///< refinement reads left to right when x is h or ρ
};

/// Renders `plot` to `png_path` (and keeps the script beside it as
/// png_path with .gp). Throws WriteFailed when gnuplot is missing or fails.
void render_png(const LogLogPlot& plot, const std::string& png_path);

}  // namespace enrich::converge
