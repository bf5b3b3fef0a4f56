#include "eval/shape_plot.hpp"

#include "arith/errors.hpp"
#include "core/evaluator.hpp"
#include "core/sweep_points.hpp"
#include "output/atomic_write.hpp"
#include "output/gnuplot_runner.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace enrich {

namespace {

std::string g(double v) { return gnuplot_number(v); }

/// The plotted points, ascending, with their element and exact text: b
/// closes the last element.
struct PlotPoints {
  std::vector<double> x;
  std::vector<std::string> text;
  std::vector<int> element;
};

PlotPoints plot_points(const SceneSpec& scene, int per_element) {
  PlotPoints out;
  const int E = static_cast<int>(scene.vertices.size()) - 1;
  for (int e = 0; e < E; ++e) {
    const int n = per_element + (e + 1 == E ? 1 : 0);
    for (int i = 0; i < n; ++i) {
      const Rational xq = scene.vertices[e] + (scene.vertices[e + 1] - scene.vertices[e]) * Rational(i, per_element);
      out.x.push_back(ScalarTraits<double>::from_rational(xq));
      out.text.push_back(rational_string(xq));
      out.element.push_back(e);
    }
  }
  return out;
}

/// One data block per family and order: x, then one column per function (0
/// outside its support). Elements are separated by a blank line so that a
/// derivative's jump at an interface is not drawn as a steep segment.
struct ShapeTables {
  std::vector<std::ostringstream> fe, rho;
};

/// N_i^h and N_j^ρ at the points, N_j^ρ by the commands' sweep (the batch
/// call, the point evaluator where it does not certify a point).
ShapeTables shape_tables(const Problem<double>& pb, const PlotPoints& pts, int K, int nodes, int particles) {
  ShapeTables t{std::vector<std::ostringstream>(K + 1), std::vector<std::ostringstream>(K + 1)};
  const auto row = [&](std::ostringstream& out, double x, const std::vector<double>& values) {
    out << g(x);
    for (double v : values) out << ' ' << g(v);
    out << '\n';
  };
  core::sweep_points<double>(
      pb, K, pts.x, [&](std::size_t i) { return pts.text[i]; },
      [&](int, std::size_t i, const core::PointValues<double>& v) {
        const double x = pts.x[i];
        const int e = pts.element[i];
        if (i > 0 && pts.element[i - 1] != e)
          for (int k = 1; k <= K; ++k) {
            t.fe[k] << '\n';
            t.rho[k] << '\n';
          }
        const LagrangeValues<double> values = lagrange(pb.mesh, e, x, K);
        for (int k = 0; k <= K; ++k) {
          std::vector<double> f(static_cast<std::size_t>(nodes), 0.0), r(static_cast<std::size_t>(particles), 0.0);
          for (int l = 0; l < values.d.rows(); ++l) f[static_cast<std::size_t>(values.first_node + l)] = values.d(l, k);
          for (int j = 0; j < v.count(); ++j) r[static_cast<std::size_t>(v.first_particle() + j)] = v.N(j, k);
          row(t.fe[k], x, f);
          row(t.rho[k], x, r);
        }
      });
  for (int k = 1; k <= K; ++k) {
    t.fe[k] << '\n';
    t.rho[k] << '\n';
  }
  return t;
}

/// The gnuplot commands of the figure of order k: the FE panel (none in MLS
/// mode) above the particle panel.
std::string shape_figure(const SceneSpec& scene, const std::string& stem, int k, int nodes, int particles) {
  const std::string order[] = {"", "′", "″"};
  const std::string d = k < 3 ? order[k] : "^(" + std::to_string(k) + ")";
  std::ostringstream fig;
  const bool mls = scene.mode == Mode::mls;
  fig << "set multiplot layout " << (mls ? "1" : "2") << ",1 title "
      << gnuplot_quoted(stem + (mls ? ": MLS" : ": p = " + std::to_string(scene.order)) + ", m = " +
                        std::to_string(scene.m) +
                        (scene.per_target() ? ", ε(x) = " + rational_string(scene.target_factor) + " d_" +
                                                  std::to_string(scene.target_neighbour) + "(x)"
                                            : ", ρ = " + rational_string(scene.rho)) +
                        ", " + scene.window.name())
      << " noenhanced\nset grid\nset xlabel 'x'\nunset key\nset offsets 0, 0, graph 0.05, graph 0.05\n";
  if (!mls)
    fig << "set title " << gnuplot_quoted("FE functions N_i^h" + d + " (" + std::to_string(nodes) + ")") << " noenhanced\n"
        << "plot for [c=2:" << nodes + 1 << "] $fe" << k << " using 1:c with lines lw 1.5\n";
  fig << "set title " << gnuplot_quoted("particle functions N_j^ρ" + d + " (" + std::to_string(particles) + ")")
      << " noenhanced\n"
      << "plot for [c=2:" << particles + 1 << "] $rho" << k << " using 1:c with lines lw 1.5\n"
      << "unset multiplot\n";
  return fig.str();
}

}  // namespace

std::vector<std::string> plot_shapes(const SceneSpec& scene, const ShapePlotOptions& options, const std::string& dir) {
  const Problem<double> pb = instantiate<double>(scene);
  const int E = static_cast<int>(scene.vertices.size()) - 1, K = options.K;
  const int nodes = scene.order * E + 1, particles = static_cast<int>(scene.particles.size());
  if (nodes + particles > max_plotted_functions)
    throw BadInput(scene.path, std::to_string(nodes) + " FE functions and " + std::to_string(particles) + " particles",
                   "plot draws every function: at most " + std::to_string(max_plotted_functions) +
                       " in all (take a coarser scene)");
  const ShapeTables t = shape_tables(pb, plot_points(scene, options.per_element), K, nodes, particles);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("plot directory " + dir + ": " + ec.message());
  const std::string stem = std::filesystem::path(scene.path).stem().string();
  std::ostringstream setup;
  for (int k = 0; k <= K; ++k)
    setup << "$fe" << k << " << EOD\n" << t.fe[k].str() << "EOD\n$rho" << k << " << EOD\n" << t.rho[k].str() << "EOD\n";
  setup << "set terminal pngcairo size 1000,800 enhanced font ',11'\n";
  GnuplotScript script{dir + "/" + stem + "_shapes.gp", setup.str(), {}};
  std::vector<std::string> pngs;
  for (int k = 0; k <= K; ++k) {
    const std::string png = dir + "/" + stem + "_shapes_k" + std::to_string(k) + ".png";
    script.figures.push_back({png, shape_figure(scene, stem, k, nodes, particles)});
    pngs.push_back(png);
  }
  run_gnuplot(script);
  return pngs;
}

}  // namespace enrich
