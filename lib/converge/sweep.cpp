#include "converge/sweep.hpp"

#include "arith/engine_dispatch.hpp"
#include "arith/errors.hpp"
#include "converge/fit.hpp"
#include "converge/interpolant.hpp"
#include "converge/refine.hpp"
#include "converge/sample.hpp"
#include "converge/target.hpp"
#include "core/sweep_points.hpp"
#include "scene/refinement.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>

namespace enrich::converge {

namespace {

// The suprema of one part of a level's sweep, with the part's scratch (FE
// values, the combination, the target's values and |·|); parts are joined
// at the end (max is exact, so the figures do not depend on the number of
// threads). A cache line of its own: the parts write their scratch at every
// point.
template <class S>
struct alignas(64) LevelMaxima {
  LevelMaxima(std::size_t targets, int K)
      : err(targets, std::vector<S>(K + 1, S(0))), mag(targets, std::vector<S>(K + 1, S(0))),
        alpha_sup(K + 1, S(0)), N_sup(K + 1, S(0)), exact(K + 1), t(0) {}
  std::vector<std::vector<S>> err, mag;  ///< [target][k]: sup |u − u_h|^(k), sup of the combination's magnitude
  std::vector<S> alpha_sup, N_sup, exact;
  CombinedValue<S> v;
  LagrangeValues<S> fe;
  S t;

  void join(const LevelMaxima& other) {
    for (std::size_t k = 0; k < alpha_sup.size(); ++k) {
      alpha_sup[k] = std::max(alpha_sup[k], other.alpha_sup[k]);
      N_sup[k] = std::max(N_sup[k], other.N_sup[k]);
      for (std::size_t u = 0; u < err.size(); ++u) {
        err[u][k] = std::max(err[u][k], other.err[u][k]);
        mag[u][k] = std::max(mag[u][k], other.mag[u][k]);
      }
    }
  }
};

// The level's figures from its suprema: the Theorem 3.1 constants and each
// target's error, floor and round-off verdict.
template <class S>
void record_level(const SceneSpec& spec, const std::vector<Target>& targets, const LevelMaxima<S>& all,
                  LevelResult& out) {
  const auto& err = all.err;
  const auto& mag = all.mag;
  const double h = to_double(out.h), rho = to_double(out.rho);
  const int p = spec.order, K = spec.K;
  for (int k = 0; k <= K; ++k) {
    out.alpha_sup.push_back(to_double(all.alpha_sup[k]));
    out.N_sup.push_back(to_double(all.N_sup[k]));
    const double scale = std::pow(rho, p + 1) / std::pow(h, p + 1 - k);
    out.alpha_constant.push_back(out.alpha_sup.back() * scale);
    out.N_constant.push_back(out.N_sup.back() * scale);
  }
  const double eps = to_double(ScalarTraits<S>::epsilon());
  for (std::size_t t = 0; t < targets.size(); ++t) {
    TargetErrors te{targets[t].name(), {}, {}, {}, {}};
    for (int k = 0; k <= K; ++k) {
      if (!ScalarTraits<S>::is_finite(err[t][k]))
        throw NumericalBreakdown("non-finite error for target " + targets[t].name() + " at level " +
                                 std::to_string(out.level) + " in " + ScalarTraits<S>::name());
      te.error.push_back(to_double(err[t][k]));
      te.exact_zero.push_back(err[t][k] == S(0));
      te.floor.push_back(eps * to_double(mag[t][k]));
      te.roundoff.push_back(!is_exact_v<S> && te.error.back() <= roundoff_factor * te.floor.back());
    }
    out.targets.push_back(std::move(te));
  }
}

}  // namespace

// One level in scalar S: every sample point is evaluated once and serves
// every target, on the commands' sweep (core/sweep_points.hpp: the batch call,
// the points it does not certify through the point evaluator).
template <class S>
void measure_level(const SceneSpec& spec, const std::vector<Target>& targets, int per_element, LevelResult& out,
                   int threads) {
  const auto start = std::chrono::steady_clock::now();
  const Problem<S> pb = instantiate<S>(spec);
  const int K = spec.K, m1 = pb.m + 1;
  std::vector<Coefficients<S>> coeffs;
  for (const auto& u : targets) coeffs.push_back(nodal_values(pb, u));
  // muparser's parser keeps its evaluation state in the object: one thread.
  for (const auto& u : targets)
    if (u.double_only()) threads = 1;
  const std::vector<S> xs = dense_sample_in<S>(spec.vertices, per_element);
  std::vector<LevelMaxima<S>> parts(static_cast<std::size_t>(core::sweep_parts(threads, xs.size())),
                                    LevelMaxima<S>(targets.size(), K));
  std::vector<TargetAt<S>> exact_values;
  for (const auto& u : targets) exact_values.emplace_back(u, K);
  // sup ← max(sup, |v|), with |v| in the part's scratch (no temporaries in MPFR or GMP).
  auto raise = [](S& sup, S& t, const S& v) {
    InPlace<S>::abs(t, v);
    if (sup < t) sup = t;
  };
  auto at_point = [&](int part, std::size_t i, const core::PointValues<S>& pv) {
    LevelMaxima<S>& mx = parts[static_cast<std::size_t>(part)];
    const S& x = xs[i];
    for (int k = 0; k <= K; ++k) {
      for (int r = 0; r < m1; ++r) raise(mx.alpha_sup[k], mx.t, pv.alpha(k, r));
      for (int j = 0; j < pv.count(); ++j) raise(mx.N_sup[k], mx.t, pv.N(j, k));
    }
    lagrange_into(pb.mesh, pb.mesh.element_of(x), x, K, mx.fe, false);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      combine_into(mx.fe, pv.first_particle(), pv.count(), [&](int j, int k) -> const S& { return pv.N(j, k); },
                   coeffs[t], K, mx.v);
      exact_values[t](x, mx.exact.data());
      for (int k = 0; k <= K; ++k) {
        InPlace<S>::sub(mx.exact[k], mx.exact[k], mx.v.value[k]);
        raise(mx.err[t][k], mx.t, mx.exact[k]);
        if (mx.mag[t][k] < mx.v.magnitude[k]) mx.mag[t][k] = mx.v.magnitude[k];
      }
    }
  };
  core::sweep_points<S>(pb, K, xs,
                        [&](std::size_t i) { return rational_string(dense_sample_point(spec.vertices, per_element, i)); },
                        at_point, threads);
  for (std::size_t p = 1; p < parts.size(); ++p) parts.front().join(parts[p]);
  out.points = static_cast<long>(xs.size());
  record_level(spec, targets, parts.front(), out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template void measure_level<double>(const SceneSpec&, const std::vector<Target>&, int, LevelResult&, int);
template void measure_level<long double>(const SceneSpec&, const std::vector<Target>&, int, LevelResult&, int);
template void measure_level<Mpfr>(const SceneSpec&, const std::vector<Target>&, int, LevelResult&, int);
template void measure_level<Rational>(const SceneSpec&, const std::vector<Target>&, int, LevelResult&, int);

double SweepResult::parameter(const LevelResult& l) const {
  return to_double(settings.regime == Regime::rho ? l.rho : l.h);
}

SweepResult run_sweep(const SceneSpec& base, const Settings& settings, std::ostream* progress) {
  check_derivative_order(base, base.K, "sample.derivatives");
  check_engine_allowed(base, settings.engine);
  std::vector<Target> targets;
  for (const auto& name : settings.targets) {
    Target t = parse_target(name, base.m, "target");
    if (settings.engine.exact() && !t.is_rational())
      throw BadInput("target", name, "is not rational: the exact engine takes polynomial targets only");
    if (t.double_only() && settings.engine.kind != EngineSpec::Kind::double_)
      throw BadInput("target", name, "muparser expressions are evaluated in double: use --engine double");
    if (base.K > t.max_derivative())
      throw BadInput("target", name, "has derivatives up to order " + std::to_string(t.max_derivative()) +
                                         " only; lower sample.derivatives");
    targets.push_back(std::move(t));
  }
  if (settings.levels < 2 || settings.levels > max_levels)
    throw BadInput("levels", std::to_string(settings.levels), "must be between 2 and " + std::to_string(max_levels));
  if (settings.fit_levels < 2) throw BadInput("fit_levels", std::to_string(settings.fit_levels), "must be at least 2");
  check_refinement_limits(base, settings.levels, "levels", settings.regime != Regime::rho,
                          settings.regime != Regime::h);

  SweepResult r;
  r.scene = base.path;
  r.settings = settings;
  r.p = base.order;
  r.m = base.m;
  r.K = base.K;
  r.engine = settings.engine.name();
  for (int level = 0; level < settings.levels; ++level) {
    const SceneSpec spec = refine(base, settings.regime, level);
    LevelResult lr;
    lr.level = level;
    lr.h = largest_gap(spec.vertices);
    lr.rho = spec.rho;
    lr.spacing = largest_gap(spec.particles);
    lr.restriction = meets_corollary32(spec.order, spec.m, Rational(lr.h / lr.rho));
    lr.elements = static_cast<long>(spec.vertices.size() - 1);
    lr.particles = static_cast<long>(spec.particles.size());
    with_engine(settings.engine, [&](auto tag) {
      using S = typename decltype(tag)::type;
      measure_level<S>(spec, targets, settings.per_element, lr, settings.threads);
    });
    if (progress)
      *progress << "converge: " << base.path << " level " << level + 1 << "/" << settings.levels << ": "
                << lr.elements << " elements, " << lr.particles << " particles, " << lr.points
                << " points, " << std::fixed << std::setprecision(2) << lr.seconds << " s\n"
                << std::defaultfloat << std::flush;
    r.levels.push_back(std::move(lr));
  }

  // Fits: the last fit_levels levels that are not at round-off.
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (int k = 0; k <= base.K; ++k) {
      Fit f;
      f.target = targets[t].name();
      f.k = k;
      std::vector<double> T, E;
      bool restriction = true;
      for (int l = settings.levels - 1; l >= 0 && static_cast<int>(f.levels.size()) < settings.fit_levels; --l) {
        const auto& te = r.levels[l].targets[t];
        if (te.roundoff[k] || te.exact_zero[k]) {
          ++f.roundoff_levels;
          continue;
        }
        f.levels.insert(f.levels.begin(), l);
        T.push_back(r.parameter(r.levels[l]));
        E.push_back(te.error[k]);
        restriction = restriction && r.levels[l].restriction;
      }
      if (f.levels.empty()) restriction = r.levels.back().restriction;  // nothing fitted: the finest level
      f.order = fitted_order(T, E);
      f.prediction = predicted_order(settings.regime, base.order, base.m, k, restriction);
      if (!settings.expected.empty() &&
          std::find(settings.expected_targets.begin(), settings.expected_targets.end(), f.target) !=
              settings.expected_targets.end())
        f.expected = settings.expected[static_cast<std::size_t>(k)];
      r.fits.push_back(f);
    }
  return r;
}

}  // namespace enrich::converge
