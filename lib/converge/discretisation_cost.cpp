#include "converge/discretisation_cost.hpp"

#include "converge/fit.hpp"
#include "converge/gnuplot.hpp"
#include "converge/interpolant.hpp"
#include "converge/refine.hpp"
#include "converge/sample.hpp"
#include "converge/target.hpp"
#include "converge/timing.hpp"
#include "core/sweep_points.hpp"
#include "output/atomic_write.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

namespace enrich::converge {

namespace {

// One discretisation at one level, in double: the error per k and the median
// wall time of (nodal values + evaluation at every sample point).
DiscretisationCost measure(const SceneSpec& spec, const std::string& method, const Target& u, int per_element,
                           int repeats) {
  const int K = spec.K;
  const std::vector<double> xs = dense_sample_in<double>(spec.vertices, per_element);
  DiscretisationCost row{spec.path, method, u.name(), 0, 0, round_to_double(largest_gap(spec.vertices)),
                         std::vector<double>(K + 1, 0.0), 0};
  std::vector<double> exact(K + 1);
  const TargetAt<double> u_at(u, K), u_value(u, 0);
  auto error_at = [&](double x, const std::vector<double>& value) {
    u_at(x, exact.data());
    for (int k = 0; k <= K; ++k) row.error[k] = std::max(row.error[k], std::abs(exact[k] - value[k]));
  };
  if (method == "fe-p+rho") {
    const Problem<double> pb = instantiate<double>(spec);
    row.dofs = pb.mesh.node_count() + pb.particles.count();
    auto run = [&](bool record) {
      const Coefficients<double> c = nodal_values(pb, u);
      CombinedValue<double> v;
      core::sweep_points<double>(pb, K, xs, [&](std::size_t i) { return rational_string(dense_sample_point(spec.vertices, per_element, i)); },
                                 [&](int, std::size_t i, const core::PointValues<double>& pv) {
                                   const double x = xs[i];
                                   const auto fe = lagrange(pb.mesh, pb.mesh.element_of(x), x, K);
                                   combine_into(fe, pv.first_particle(), pv.count(),
                                                [&](int j, int k) { return pv.N(j, k); }, c, K, v);
                                   if (record) error_at(x, v.value);
                                 });
    };
    run(true);
    row.seconds = median_seconds(repeats, [&] { run(false); });
  } else {
    std::vector<double> vertices;
    for (const auto& v : spec.vertices) vertices.push_back(round_to_double(v));
    const FeMesh<double> mesh(vertices, method == "fe-p" ? spec.order : spec.m);
    row.dofs = mesh.node_count();
    auto run = [&](bool record) {
      std::vector<double> c;
      double value[1];
      for (double xi : mesh.nodes()) {
        u_value(xi, value);
        c.push_back(value[0]);
      }
      for (double x : xs) {
        const auto v = combine_fe(mesh, c, x, K);
        if (record) error_at(x, v);
      }
    };
    run(true);
    row.seconds = median_seconds(repeats, [&] { run(false); });
  }
  return row;
}

const std::vector<std::string>& methods() {
  static const std::vector<std::string> m{"fe-p", "fe-m", "fe-p+rho"};
  return m;
}

}  // namespace

std::vector<DiscretisationCost> discretisation_costs(const SceneSpec& scene, int levels, int per_element,
                                                     int repeats, std::ostream* progress) {
  check_derivative_order(scene, scene.K, "sample.derivatives");
  if (scene.K > scene.m) throw BadInput("sample.derivatives", std::to_string(scene.K), "must not exceed m");
  std::vector<DiscretisationCost> rows;
  for (const std::string target : {"sin", "atan50"}) {
    const Target u = parse_target(target, scene.m, "target");
    for (int level = 0; level < levels; ++level) {
      const SceneSpec spec = refine(scene, Regime::both, level);
      for (const auto& method : methods()) {
        DiscretisationCost row = measure(spec, method, u, per_element, repeats);
        row.level = level;
        if (progress)
          *progress << "converge-cost: " << target << " level " << level + 1 << "/" << levels << " " << method
                    << ": " << row.dofs << " dofs, " << row.seconds << " s\n" << std::flush;
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

void print_discretisation_costs(std::ostream& os, const std::vector<DiscretisationCost>& rows, int per_element,
                                int repeats) {
  if (rows.empty()) return;
  os << "discretisations: interpolation error on " << per_element
     << " points per element (+ b) against DOFs and wall time (nodal values + evaluation at the sample, median of "
     << repeats << " repeats), double\n";
  std::string target;
  const std::size_t K = rows.front().error.size() - 1;
  for (const auto& r : rows) {
    if (r.target != target) {
      target = r.target;
      os << "\ntarget " << target << "\nlevel  method        dofs        h";
      for (std::size_t k = 0; k <= K; ++k) os << "          err k=" << k;
      os << "     seconds\n";
    }
    char line[300];
    std::snprintf(line, sizeof line, "%5d  %-10s %7ld  %10.3e", r.level, r.method.c_str(), r.dofs, r.h);
    os << line;
    for (double e : r.error) {
      std::snprintf(line, sizeof line, "   %12.3e", e);
      os << line;
    }
    std::snprintf(line, sizeof line, "   %10.3e\n", r.seconds);
    os << line;
  }
  // Orders against DOFs on the last three levels: error ∝ DOFs^(−order).
  os << "\nfitted order in DOFs (error ∝ DOFs^-order, last 3 levels, k = 0)\n";
  std::map<std::pair<std::string, std::string>, std::pair<std::vector<double>, std::vector<double>>> series;
  for (const auto& r : rows) {
    auto& s = series[{r.target, r.method}];
    s.first.push_back(1.0 / static_cast<double>(r.dofs));
    s.second.push_back(r.error[0]);
  }
  for (auto& [key, s] : series) {
    const std::size_t n = s.first.size(), from = n > 3 ? n - 3 : 0;
    const auto order = fitted_order({s.first.begin() + from, s.first.end()}, {s.second.begin() + from, s.second.end()});
    char line[200];
    std::snprintf(line, sizeof line, "  %-8s %-10s %s\n", key.first.c_str(), key.second.c_str(),
                  order ? std::to_string(*order).substr(0, 5).c_str() : "-");
    os << line;
  }
}

std::string discretisation_costs_csv(const std::vector<DiscretisationCost>& rows) {
  std::ostringstream os;
  os.precision(10);
  os << "scene,target,method,level,dofs,h,k,error,seconds\n";
  for (const auto& r : rows)
    for (std::size_t k = 0; k < r.error.size(); ++k)
      os << r.scene << "," << r.target << "," << r.method << "," << r.level << "," << r.dofs << "," << r.h << ","
         << k << "," << r.error[k] << "," << r.seconds << "\n";
  return os.str();
}

nlohmann::json discretisation_costs_json(const std::vector<DiscretisationCost>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"scene", r.scene}, {"method", r.method}, {"target", r.target}, {"level", r.level},
                   {"dofs", r.dofs},   {"h", r.h},           {"error", r.error},   {"seconds", r.seconds}});
  return {{"rows", out}};
}

void plot_discretisation_costs(const std::vector<DiscretisationCost>& rows, int p, int m, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("cannot create " + dir + ": " + ec.message());
  for (const std::string target : {"sin", "atan50"}) {
    LogLogPlot dofs, time;
    dofs.title = "interpolation error vs DOFs, target " + target;
    dofs.xlabel = "degrees of freedom";
    time.title = "interpolation error vs wall time, target " + target;
    time.xlabel = "wall time [s] (nodal values + sample evaluation)";
    dofs.ylabel = time.ylabel = "max |u - interpolant| on the sample";
    for (const auto& method : methods()) {
      Series d{method, {}, {}}, t{method, {}, {}};
      for (const auto& r : rows)
        if (r.target == target && r.method == method) {
          d.x.push_back(static_cast<double>(r.dofs));
          d.y.push_back(r.error[0]);
          t.x.push_back(r.seconds);
          t.y.push_back(r.error[0]);
        }
      if (!d.x.empty() && method != "fe-m")
        dofs.slopes.push_back({-static_cast<double>(method == "fe-p" ? p + 1 : m + 1), d.x.back(), d.y.back()});
      dofs.series.push_back(std::move(d));
      time.series.push_back(std::move(t));
    }
    render_png(dofs, (std::filesystem::path(dir) / ("dofs-" + target + ".png")).string());
    render_png(time, (std::filesystem::path(dir) / ("time-" + target + ".png")).string());
  }
}

}  // namespace enrich::converge
