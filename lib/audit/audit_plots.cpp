#include "audit/audit_plots.hpp"

#include "output/atomic_write.hpp"
#include "output/gnuplot_runner.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace enrich::audit {

namespace {

std::string stem_of(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// log10 of a positive rational, also beyond double's range.
double log10_of(const Rational& q) {
  const double d = to_double(q);
  if (std::isfinite(d) && d > 0) return std::log10(d);
  const auto digits = [](const Integer& z) { return static_cast<double>(abs(z).str().size()); };
  return digits(numerator(q)) - digits(denominator(q));
}

// Errors of 0 (exact agreement) are drawn at 1e-2 ε to stay on the log axis,
// on a labelled line (error_floor_lines).
constexpr double error_floor = 1e-2;
double floor_err(double e) { return std::max(e, error_floor); }

/// The gnuplot lines that draw and name the floor of floor_err.
std::string error_floor_lines() {
  const std::string y = std::to_string(std::log10(error_floor));
  return "set arrow from graph 0, first " + y + " to graph 1, first " + y + " nohead dt 3 lc 'gray'\n" +
         "set label 'error exactly 0: drawn at 1e-2 eps' at graph 0.02, first " + y + " offset 0,0.8 tc 'gray40'\n";
}

}  // namespace

void write_plots(const std::string& dir, const SceneAudit& a) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("--plot " + dir + ": cannot create the directory: " + ec.message());
  const std::string stem = stem_of(a.scene.path), base = (std::filesystem::path(dir) / stem).string();

  std::ostringstream kappa, marks, errors, singular;
  bool on_floor = false;  // an error of exactly 0 is drawn
  for (const auto& p : a.points) {
    const double x = to_double(p.at.point.x);
    kappa << x;
    for (Basis b : all_bases()) {
      const auto& g = p.bases.at(b).gram;
      kappa << " " << (g.regular() ? std::to_string(log10_of(*g.kappa_inf)) : "NaN");
    }
    kappa << "\n";
    if (!p.bases.at(a.options.basis).gram.regular()) singular << x << "\n";
  }
  for (const auto& v : a.scene.vertices) marks << to_double(v) << " 0\n";
  marks << "\n\n";
  for (const auto& xj : a.scene.particles)
    if (xj >= a.scene.a() && xj <= a.scene.b()) marks << to_double(xj) << " 1\n";
  for (Basis b : all_bases()) {
    for (const auto& p : a.points) {
      const auto& ba = p.bases.at(b);
      if (!ba.gram.regular()) continue;
      const double lk = log10_of(*ba.gram.kappa_inf);
      on_floor = on_floor || (ba.plain.N && *ba.plain.N < error_floor) || (ba.engine.N && *ba.engine.N < error_floor);
      errors << lk << " " << (ba.plain.N ? std::to_string(std::log10(floor_err(*ba.plain.N))) : "NaN") << " "
             << (ba.engine.N ? std::to_string(std::log10(floor_err(*ba.engine.N))) : "NaN") << "\n";
    }
    errors << "\n\n";
  }
  write_file_atomically(base + "_kappa.dat", kappa.str());
  write_file_atomically(base + "_marks.dat", marks.str());
  write_file_atomically(base + "_errors.dat", errors.str());
  write_file_atomically(base + "_singular.dat", singular.str().empty() ? "NaN\n" : singular.str());

  // Paths and titles are gnuplot strings: quoted, so any file name works.
  const auto q = [](const std::string& text) { return gnuplot_quoted(text); };
  std::ostringstream kappa_plot, error_plot;
  kappa_plot << "set title " << q("kappa_inf(M(x)) for " + stem + " (log10); FE vertices (|) and particles (o) on the axis")
             << "\n"
             << "set xlabel 'x'\nset ylabel 'log10 kappa_inf(M(x))'\nset key outside right\nset grid\n"
             << "stats " << q(base + "_kappa.dat") << " using 2 nooutput\nymin = STATS_min - 1\n"
             << "plot " << q(base + "_kappa.dat") << " using 1:2 with linespoints pt 7 ps 0.4 title 'scaled', "
             << "'' using 1:3 with linespoints pt 7 ps 0.4 title 'global', "
             << "'' using 1:4 with linespoints pt 7 ps 0.4 title 'legendre', " << q(base + "_marks.dat")
             << " index 0 using 1:(ymin) with points pt '|' ps 2 lc 'black' title 'FE vertices', "
             << "'' index 1 using 1:(ymin + 0.3) with points pt 6 ps 1 lc 'dark-green' title 'particles', "
             << q(base + "_singular.dat") << " using 1:(ymin) with points pt 2 ps 2 lc 'red' title 'M singular'\n";
  error_plot << "set title " << q("double error of N_j^rho against kappa_inf(M), " + stem + " (log10, units of eps)")
             << "\n"
             << "set xlabel 'log10 kappa_inf(M(x))'\nset ylabel 'log10 (error / eps)'\n"
             << (on_floor ? error_floor_lines() : "") << "plot x title 'kappa eps' lc 'gray' dt 2, " << q(base + "_errors.dat")
             << " index 0 using 1:2 pt 6 title 'scaled, plain LU', "
             << "'' index 0 using 1:3 pt 7 ps 0.6 title 'scaled, engine', "
             << "'' index 1 using 1:2 pt 4 title 'global, plain LU', '' index 1 using 1:3 pt 5 ps 0.6 title 'global, engine', "
             << "'' index 2 using 1:2 pt 8 title 'legendre, plain LU', '' index 2 using 1:3 pt 9 ps 0.6 title 'legendre, engine'\n";
  run_gnuplot({base + "_plots.gp", "set terminal pngcairo size 900,560 noenhanced\n",
               {{base + "_kappa.png", kappa_plot.str()}, {base + "_error.png", error_plot.str()}}});
}

}  // namespace enrich::audit
