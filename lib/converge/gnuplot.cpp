#include "converge/gnuplot.hpp"

#include "output/gnuplot_runner.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace enrich::converge {

namespace {
std::string g(double v) { return gnuplot_number(v); }
}  // namespace

void render_png(const LogLogPlot& plot, const std::string& png_path) {
  std::ostringstream setup, figure;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    setup << "$d" << s << " << EOD\n";
    for (std::size_t i = 0; i < plot.series[s].x.size(); ++i) {
      const double x = plot.series[s].x[i], y = plot.series[s].y[i];
      if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
      setup << g(x) << " " << g(y);
      // A data column is quoted with double quotes (engine names hold none).
      if (i < plot.series[s].labels.size()) setup << " \"" << plot.series[s].labels[i] << "\"";
      setup << "\n";
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
    }
    setup << "EOD\n";
  }
  setup << "set terminal pngcairo size 900,650 enhanced font ',11'\n";
  // Exponent tick labels on both log axes (not "0.0000001"); names and
  // labels drawn as written (noenhanced: "u^rho", "p1_m2" stay literal).
  figure << "set logscale xy\nset format y '10^{%L}'\nset format x '10^{%L}'\nset grid\n"
         << "set key outside right top noenhanced\n"
         << "set title " << gnuplot_quoted(plot.title) << " noenhanced\n"
         << "set xlabel " << gnuplot_quoted(plot.xlabel) << " noenhanced\nset ylabel " << gnuplot_quoted(plot.ylabel)
         << " noenhanced\n";
  if (plot.reverse_x) figure << "set xrange [*:*] reverse\n";
  for (const auto& mark : plot.marks) {
    figure << "set arrow from " << g(mark.x) << ", graph 0 to " << g(mark.x) << ", graph 1 nohead dt 3 lc rgb 'gray50'\n"
           << "set label " << gnuplot_quoted(mark.label) << " at " << g(mark.x)
           << ", graph 0.5 rotate by 90 offset -0.8, 0 noenhanced\n";
  }
  std::vector<std::string> items;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    items.push_back("$d" + std::to_string(s) + " using 1:2 with linespoints lw 2 pt 7 title " +
                    gnuplot_quoted(plot.series[s].title) + " noenhanced");
    if (!plot.series[s].labels.empty())
      items.push_back("$d" + std::to_string(s) + " using 1:2:3 with labels offset 0.8, 0.8 left font ',9' noenhanced notitle");
  }
  if (std::isfinite(xmin))
    for (std::size_t i = 0; i < plot.slopes.size(); ++i) {
      const auto& r = plot.slopes[i];
      // The reference line only over the data's x range, a factor 4 below the
      // point it is anchored at (through it, it hid the curve it follows), each
      // with a dash pattern of its own.
      items.push_back("(x >= " + g(xmin) + " && x <= " + g(xmax) + " ? " + g(r.y0 / 4) + "*(x/" + g(r.x0) + ")**(" +
                      g(r.order) + ") : 1/0) with lines dt " + std::to_string(2 + i) +
                      " lw 2 lc rgb 'gray30' title 'reference slope " + g(r.order) + "'");
    }
  figure << "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) figure << (i ? ", \\\n     " : "") << items[i];
  figure << "\n";
  const std::string script = png_path.substr(0, png_path.size() - (png_path.size() > 4 ? 4 : 0)) + ".gp";
  run_gnuplot({script, setup.str(), {{png_path, figure.str()}}});
}

}  // namespace enrich::converge
