#include "eval/cloud_plot.hpp"

#include "arith/errors.hpp"
#include "core/cloud_sweep.hpp"
#include "model/matrix_norms.hpp"
#include "output/atomic_write.hpp"
#include "output/gnuplot_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace enrich {

std::vector<std::string> plot_cloud(const CloudSpec& spec, const CloudPlotOptions& options, const std::string& dir) {
  if (spec.d != 2)
    throw BadInput(spec.path + ": cloud.dimension", std::to_string(spec.d), "plot draws 2D clouds (audit and eval take 3D ones)");
  if (options.per_axis < 2 || options.per_axis > 2000)
    throw BadInput("--per-axis", std::to_string(options.per_axis), "must be between 2 and 2000");
  if (options.particle < -1 || options.particle >= spec.size())
    throw BadInput("--particle", std::to_string(options.particle),
                   "must be a particle's index, 0.." + std::to_string(spec.size() - 1));
  const Cloud<double> cloud = instantiate_cloud<double>(spec);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int j = 0; j < cloud.size(); ++j)
    for (int i = 0; i < 2; ++i) {
      lo[i] = std::min(lo[i], cloud.point(j)[i]);
      hi[i] = std::max(hi[i], cloud.point(j)[i]);
    }
  int J = options.particle;
  if (J < 0) {
    double best = INFINITY;
    for (int j = 0; j < cloud.size(); ++j) {
      const double dx = cloud.point(j)[0] - (lo[0] + hi[0]) / 2, dy = cloud.point(j)[1] - (lo[1] + hi[1]) / 2;
      if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, J = j;
    }
  }
  const int n = options.per_axis;
  std::vector<double> grid;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      grid.push_back(lo[0] + (hi[0] - lo[0]) * a / (n - 1));
      grid.push_back(lo[1] + (hi[1] - lo[1]) * b / (n - 1));
    }
  // N_J and log10 κ∞(M) = log10 ‖M‖∞‖M⁻¹‖∞ (the inverse from the LU, in
  // double: the figure `audit` gives exactly, to a few digits while κ ≪ 1/ε)
  // per grid point; NaN where M is singular (or numerically so): blank.
  std::vector<double> shape_at(grid.size() / 2, NAN), kappa_at(grid.size() / 2, NAN);
  core::sweep_cloud<double>(
      cloud, CloudSearch::of(cloud), 0, false, grid,
      [&](int, std::size_t i, const CloudEvaluator<double>& point, bool evaluated) {
        if (!evaluated) return;
        const auto& near = point.neighbours();
        const auto it = std::find(near.begin(), near.end(), J);
        shape_at[i] = it == near.end() ? 0.0 : point.shape(static_cast<int>(it - near.begin()), 0);
        kappa_at[i] = std::log10(inf_norm(point.gram(0)) * inf_norm(point.gram_solver().inverse()));
      },
      options.threads);
  std::ostringstream shape, kappa, particles;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const std::size_t i = static_cast<std::size_t>(a * n + b);
      const std::string at = gnuplot_number(grid[2 * i]) + " " + gnuplot_number(grid[2 * i + 1]) + " ";
      shape << at << (std::isnan(shape_at[i]) ? std::string("?") : gnuplot_number(shape_at[i])) << "\n";
      kappa << at << (std::isnan(kappa_at[i]) ? std::string("?") : gnuplot_number(kappa_at[i])) << "\n";
    }
    shape << "\n";
    kappa << "\n";
  }
  for (int j = 0; j < cloud.size(); ++j)
    particles << gnuplot_number(cloud.point(j)[0]) << " " << gnuplot_number(cloud.point(j)[1]) << " 0\n";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("plot directory " + dir + ": " + ec.message());
  const std::string stem = std::filesystem::path(spec.path).stem().string();
  std::ostringstream setup;
  setup << "$shape << EOD\n" << shape.str() << "EOD\n$kappa << EOD\n" << kappa.str() << "EOD\n$particles << EOD\n"
        << particles.str() << "EOD\n$drawn << EOD\n" << gnuplot_number(cloud.point(J)[0]) << " "
        << gnuplot_number(cloud.point(J)[1]) << " 0\nEOD\n"
        << "set terminal pngcairo size 900,800 enhanced font ',11'\nset datafile missing '?'\nset view map\n"
        << "set size ratio -1\nset xlabel 'x'\nset ylabel 'y'\nunset key\n";
  std::string shown;  // the stem with its underscores escaped (enhanced text would subscript them)
  for (const char c : stem) shown += c == '_' ? std::string("\\_") : std::string(1, c);
  const std::string title = shown + ", m = " + std::to_string(spec.m) + ", " + spec.window.name() + ", {/Symbol r} = " +
                            rational_string(spec.rho);
  GnuplotScript script{dir + "/" + stem + "_cloud.gp", setup.str(), {}};
  const std::string dots = "$particles using 1:2:3 with points pt 7 ps 0.6 lc rgb 'black', "
                           "$drawn using 1:2:3 with points pt 6 ps 2 lw 2 lc rgb 'red'";
  script.figures.push_back({dir + "/" + stem + "_shape.png",
                            "set title " + gnuplot_quoted(title + ": N_{" + std::to_string(J) + "} (red)") +
                                "\nset cblabel 'N_j (blank: M singular)'\nsplot $shape using 1:2:3 with pm3d, " + dots + "\n"});
  script.figures.push_back({dir + "/" + stem + "_kappa.png",
                            "set title " + gnuplot_quoted(title + ": conditioning of M") +
                                "\nset cblabel 'log_{10} κ_∞(M) (double; blank: M singular)'\nsplot $kappa using 1:2:3 with pm3d, " + dots + "\n"});
  run_gnuplot(script);
  return {script.figures[0].png, script.figures[1].png};
}

}  // namespace enrich
