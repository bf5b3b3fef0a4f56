#include "converge/engine_cost.hpp"

#include "arith/engine_dispatch.hpp"
#include "arith/errors.hpp"
#include "converge/gnuplot.hpp"
#include "converge/sample.hpp"
#include "converge/timing.hpp"
#include "core/evaluator.hpp"
#include "core/sweep_points.hpp"
#include "output/atomic_write.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace enrich::converge {

std::vector<EngineSpec> cost_engines() {
  std::vector<EngineSpec> e;
  for (const char* name : {"double", "long-double", "mpfr:64", "mpfr:128", "mpfr:256", "mpfr:512", "exact"})
    e.push_back(*EngineSpec::parse(name));
  return e;
}

namespace {

struct Reference {
  std::vector<std::vector<Vector<Rational>>> alpha;  // [point][k]
  std::vector<Matrix<Rational>> N;                   // [point] (j, k)
};

Rational max_abs(const Vector<Rational>& v) {
  Rational m(0);
  for (int i = 0; i < v.size(); ++i) m = std::max(m, Rational(abs(v(i))));
  return m;
}

// Forward errors of one engine's values against the exact ones, computed
// in rationals (every binary float is a rational) and rounded once.
template <class S>
void forward_errors(const core::PointValues<S>& pv, int K, const Reference& ref, std::size_t i, double& ea,
                    double& en) {
  for (int k = 0; k <= K; ++k) {
    const auto& a = ref.alpha[i][static_cast<std::size_t>(k)];
    Vector<Rational> d(a.size());
    for (int r = 0; r < a.size(); ++r) d(r) = ScalarTraits<S>::to_rational(pv.alpha(k, r)) - a(r);
    const Rational scale = max_abs(a);
    if (scale > 0) ea = std::max(ea, round_to_double(max_abs(d) / scale));
    const auto& N = ref.N[i];
    Vector<Rational> dn(N.rows()), col(N.rows());
    for (int j = 0; j < N.rows(); ++j) {
      dn(j) = ScalarTraits<S>::to_rational(pv.N(j, k)) - N(j, k);
      col(j) = N(j, k);
    }
    const Rational ns = max_abs(col);
    if (ns > 0) en = std::max(en, round_to_double(max_abs(dn) / ns));
  }
}

// The exact values at `xs` and the largest κ∞(M) = ‖M‖∞‖M⁻¹‖∞ among them.
Reference exact_reference(const SceneSpec& scene, const std::vector<Rational>& xs, double& condition) {
  Reference ref;
  condition = 0;
  const Problem<Rational> pb = instantiate<Rational>(scene);
  Evaluator<Rational> point(pb, scene.K, core::update_default | core::update_inverse);
  const auto norm = [](const Matrix<Rational>& A) {
    Rational best(0);
    for (int r = 0; r < A.rows(); ++r) {
      Rational s(0);
      for (int c = 0; c < A.cols(); ++c) s += abs(A(r, c));
      best = std::max(best, s);
    }
    return best;
  };
  for (const auto& x : xs) {
    const auto& ev = point.reinit(x, rational_string(x));
    ref.alpha.push_back(ev.alpha);
    ref.N.push_back(ev.N);
    condition = std::max(condition, round_to_double(norm(ev.gram[0]) * norm(point.gram_solver().inverse())));
  }
  return ref;
}

// The engines of the table and, after double, its plain arithmetic
// (plain[e]: the sweep without certification, PrecisionPolicy::plain()).
std::vector<std::pair<EngineSpec, bool>> table_engines() {
  std::vector<std::pair<EngineSpec, bool>> out;
  for (const auto& engine : cost_engines()) {
    out.emplace_back(engine, false);
    if (engine.kind == EngineSpec::Kind::double_) out.emplace_back(engine, true);
  }
  return out;
}

core::PrecisionPolicy policy_of(bool plain) { return plain ? core::PrecisionPolicy::plain() : core::PrecisionPolicy{}; }

// One engine's sweep over `xs`: `visit(pv)` at every point.
template <class Visit>
void engine_sweep(const SceneSpec& scene, const EngineSpec& engine, bool plain, const std::vector<Rational>& xs,
                  Visit&& visit) {
  with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    const Problem<S> pb = instantiate<S>(scene);
    std::vector<S> xS;
    for (const auto& x : xs) xS.push_back(ScalarTraits<S>::from_rational(x));
    core::sweep_points<S>(
        pb, scene.K, xS, [&](std::size_t i) { return rational_string(xs[i]); },
        [&](int, std::size_t i, const core::PointValues<S>& pv) { visit(i, pv); }, 1, policy_of(plain));
  });
}

}  // namespace

std::vector<EngineCost> engine_costs(const SceneSpec& scene, int points, int repeats, std::ostream* progress) {
  if (!scene.window.is_rational())
    throw BadInput(scene.path + ": particles.window", scene.window.name(),
                   "the engine table compares with the exact engine, which needs a rational window");
  check_derivative_order(scene, scene.K, "sample.derivatives");
  // Thin the dense sample to `points` interior points, evenly.
  const auto all = dense_sample(scene.vertices, 8);
  std::vector<Rational> xs;
  for (int i = 0; i < points; ++i)
    xs.push_back(all[static_cast<std::size_t>((static_cast<long>(i) * 2 + 1) * (all.size() - 1) / (2 * points))]);
  double condition = 0;
  const Reference ref = exact_reference(scene, xs, condition);
  // Forward errors first, then the timing: every repeat runs every engine
  // once, round robin, so load from other processes on a shared machine
  // falls on all engines alike; each engine's median is taken over its
  // repeats (the exact engine, ~10³× slower, runs in at most 3 of them).
  const auto engines = table_engines();
  std::vector<EngineCost> rows;
  std::vector<std::vector<double>> times(engines.size());
  for (const auto& [engine, plain] : engines) {
    EngineCost row{scene.path, engine.name() + (plain ? "-plain" : ""), 0, 0, 0, 0, condition};
    engine_sweep(scene, engine, plain, xs, [&](std::size_t i, const auto& pv) {
      if (pv.count() != ref.N[i].rows())
        throw NumericalBreakdown("converge-engines: I_x^ρ of " + row.engine +
                                 " differs from the exact engine's at x = " + rational_string(xs[i]));
      forward_errors(pv, scene.K, ref, i, row.alpha_error, row.N_error);
    });
    rows.push_back(row);
  }
  for (int rep = 0; rep < repeats; ++rep) {
    for (std::size_t e = 0; e < engines.size(); ++e) {
      const EngineSpec& engine = engines[e].first;  // not a structured binding: the lambda below captures it
      const bool plain = engines[e].second;
      if (engine.exact() && rep >= 3) continue;
      times[e].push_back(median_seconds(1, [&] {
        engine_sweep(scene, engine, plain, xs, [](std::size_t, const auto& pv) {
          if (pv.count() == 0) throw std::logic_error("no particles");  // keeps the call observable
        });
      }));
    }
    if (progress) *progress << "converge-engines: " << scene.path << " repeat " << rep + 1 << "/" << repeats << "\n" << std::flush;
  }
  for (std::size_t e = 0; e < engines.size(); ++e) {
    auto& t = times[e];
    std::sort(t.begin(), t.end());
    const double median = t.size() % 2 ? t[t.size() / 2] : (t[t.size() / 2 - 1] + t[t.size() / 2]) / 2;
    rows[e].seconds_per_point = median / static_cast<double>(xs.size());
  }
  for (auto& r : rows) r.ratio_to_double = r.seconds_per_point / rows.front().seconds_per_point;
  return rows;
}

void print_engine_costs(std::ostream& os, const std::vector<EngineCost>& rows, int points, int repeats) {
  os << "engines: forward error against the exact engine and time per point of the commands' sweep (" << points
     << " points, derivatives 0..K, median of " << repeats << " repeats; exact: of up to 3)\n";
  std::string scene;
  for (const auto& r : rows) {
    if (r.scene != scene) {
      scene = r.scene;
      char head[200];
      std::snprintf(head, sizeof head, "\n%s (max κ∞(M) = %.3e)\n%-12s %-14s %-14s %-14s %s\n", r.scene.c_str(),
                    r.condition, "engine", "err alpha", "err N_j^rho", "us/point", "ratio to double");
      os << head;
    }
    char line[200];
    std::snprintf(line, sizeof line, "%-12s %-14.3e %-14.3e %-14.3f %.3g\n", r.engine.c_str(), r.alpha_error,
                  r.N_error, r.seconds_per_point * 1e6, r.ratio_to_double);
    os << line;
  }
}

std::string engine_costs_csv(const std::vector<EngineCost>& rows) {
  std::ostringstream os;
  os.precision(6);
  os << "scene,engine,condition_M,alpha_forward_error,N_forward_error,seconds_per_point,ratio_to_double\n";
  for (const auto& r : rows)
    os << r.scene << "," << r.engine << "," << r.condition << "," << r.alpha_error << "," << r.N_error << ","
       << r.seconds_per_point << "," << r.ratio_to_double << "\n";
  return os.str();
}

nlohmann::json engine_costs_json(const std::vector<EngineCost>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows)
    out.push_back({{"scene", r.scene},
                   {"engine", r.engine},
                   {"condition_M", r.condition},
                   {"alpha_forward_error", r.alpha_error},
                   {"N_forward_error", r.N_error},
                   {"seconds_per_point", r.seconds_per_point},
                   {"ratio_to_double", r.ratio_to_double}});
  return {{"rows", out}};
}

void plot_engine_costs(const std::vector<EngineCost>& rows, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw WriteFailed("cannot create " + dir + ": " + ec.message());
  LogLogPlot plot;
  plot.title = "engines: forward error of N_j^rho against the exact engine vs time per point";
  plot.xlabel = "time per point [s]";
  plot.ylabel = "max relative forward error of d^k N_j^rho";
  std::string scene;
  for (const auto& r : rows) {
    const std::string name = std::filesystem::path(r.scene).stem().string();
    if (!(r.N_error > 0)) {  // the exact engine (error 0): its time as a vertical mark
      plot.marks.push_back({r.seconds_per_point, r.engine + " (error 0), " + name});
      continue;
    }
    if (r.scene != scene) {
      scene = r.scene;
      plot.series.push_back({name, {}, {}});
    }
    plot.series.back().x.push_back(r.seconds_per_point);
    plot.series.back().y.push_back(r.N_error);
    plot.series.back().labels.push_back(r.engine);
  }
  render_png(plot, (std::filesystem::path(dir) / "engines-error-vs-time.png").string());
}

}  // namespace enrich::converge
