#include "converge/gnuplot.hpp"

#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

namespace enrich::converge {

namespace {
// gnuplot strings in single quotes: a quote is doubled.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}
std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

void render_png(const LogLogPlot& plot, const std::string& png_path) {
  const std::string tmp = png_path + ".tmp";
  std::ostringstream gp;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    gp << "$d" << s << " << EOD\n";
    for (std::size_t i = 0; i < plot.series[s].x.size(); ++i) {
      const double x = plot.series[s].x[i], y = plot.series[s].y[i];
      if (!(x > 0 && y > 0 && std::isfinite(x) && std::isfinite(y))) continue;
      gp << g(x) << " " << g(y) << "\n";
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
    }
    gp << "EOD\n";
  }
  gp << "set terminal pngcairo size 900,650 enhanced font ',11'\n"
     << "set output " << quoted(tmp) << "\n"
     << "set logscale xy\nset format y '10^{%L}'\nset grid\nset key outside right top\n"
     << "set title " << quoted(plot.title) << " noenhanced\n"
     << "set xlabel " << quoted(plot.xlabel) << "\nset ylabel " << quoted(plot.ylabel) << "\n";
  if (plot.reverse_x) gp << "set xrange [*:*] reverse\n";
  std::vector<std::string> items;
  for (std::size_t s = 0; s < plot.series.size(); ++s)
    items.push_back("$d" + std::to_string(s) + " using 1:2 with linespoints lw 2 pt 7 title " +
                    quoted(plot.series[s].title) + " noenhanced");
  if (std::isfinite(xmin))
    for (const auto& r : plot.slopes) {
      // The reference line only over the data's x range.
      items.push_back("(x >= " + g(xmin) + " && x <= " + g(xmax) + " ? " + g(r.y0) + "*(x/" + g(r.x0) + ")**(" +
                      g(r.order) + ") : 1/0) with lines dt 2 lw 1.5 lc rgb 'gray40' title 'slope " + g(r.order) +
                      "'");
    }
  gp << "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) gp << (i ? ", \\\n     " : "") << items[i];
  gp << "\nunset output\n";
  const std::string script = png_path.substr(0, png_path.size() - (png_path.size() > 4 ? 4 : 0)) + ".gp";
  write_file_atomically(script, gp.str());
  const std::string cmd = "gnuplot " + quoted(script) + " 2>&1";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw WriteFailed("cannot run gnuplot (install the Debian package gnuplot-nox)");
  std::string output;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = pclose(pipe);
  std::error_code ec;
  if (status != 0 || !std::filesystem::exists(tmp)) {
    std::filesystem::remove(tmp, ec);
    throw WriteFailed("gnuplot failed on " + script + " (install gnuplot-nox if it is missing): " + output);
  }
  std::filesystem::rename(tmp, png_path, ec);
  if (ec) throw WriteFailed("cannot write " + png_path + ": " + ec.message());
}

}  // namespace enrich::converge
