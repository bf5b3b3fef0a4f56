#include "converge/gnuplot.hpp"

#include "gnuplot_runner.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace enrich::converge {

namespace {
std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

void render_png(const LogLogPlot& plot, const std::string& png_path) {
  std::ostringstream setup, figure;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    setup << "$d" << s << " << EOD\n";
    for (std::size_t i = 0; i < plot.series[s].x.size(); ++i) {
      const double x = plot.series[s].x[i], y = plot.series[s].y[i];
      if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
      setup << g(x) << " " << g(y) << "\n";
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
    }
    setup << "EOD\n";
  }
  setup << "set terminal pngcairo size 900,650 enhanced font ',11'\n";
  figure << "set logscale xy\nset format y '10^{%L}'\nset grid\nset key outside right top\n"
         << "set title " << gnuplot_quoted(plot.title) << " noenhanced\n"
         << "set xlabel " << gnuplot_quoted(plot.xlabel) << "\nset ylabel " << gnuplot_quoted(plot.ylabel) << "\n";
  if (plot.reverse_x) figure << "set xrange [*:*] reverse\n";
  std::vector<std::string> items;
  for (std::size_t s = 0; s < plot.series.size(); ++s)
    items.push_back("$d" + std::to_string(s) + " using 1:2 with linespoints lw 2 pt 7 title " +
                    gnuplot_quoted(plot.series[s].title) + " noenhanced");
  if (std::isfinite(xmin))
    for (const auto& r : plot.slopes) {
      // The reference line only over the data's x range.
      items.push_back("(x >= " + g(xmin) + " && x <= " + g(xmax) + " ? " + g(r.y0) + "*(x/" + g(r.x0) + ")**(" +
                      g(r.order) + ") : 1/0) with lines dt 2 lw 1.5 lc rgb 'gray40' title 'slope " + g(r.order) +
                      "'");
    }
  figure << "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) figure << (i ? ", \\\n     " : "") << items[i];
  figure << "\n";
  const std::string script = png_path.substr(0, png_path.size() - (png_path.size() > 4 ? 4 : 0)) + ".gp";
  run_gnuplot({script, setup.str(), {{png_path, figure.str()}}});
}

}  // namespace enrich::converge
