#include "audit/scene_audit.hpp"

#include "arith/engine_dispatch.hpp"
#include "arith/parallel.hpp"
#include "core/evaluator.hpp"
#include "core/evaluation_convert.hpp"
#include "core/forward_error.hpp"
#include "scene/refinement.hpp"
#include "scene/rounded_scene.hpp"

#include <map>
#include <optional>
#include <vector>

namespace enrich::audit {

namespace {

// Runs body(ScalarTag<R>) with the reference arithmetic of the scene.
template <class Body>
void with_reference(const SceneSpec& scene, Body&& body) {
  if (scene.window.is_rational()) {
    body(ScalarTag<Rational>{});
  } else {
    MpfrPrecisionScope scope(256);
    body(ScalarTag<Mpfr>{});
  }
}

// Normwise errors of α^(k) and of the columns of N (aligned by particle),
// max over k.
SolveErrors errors_against(const PointEvaluation<double>& ev, const PointEvaluation<Rational>& ref) {
  SolveErrors e;
  for (int k = 0; k <= ev.K; ++k) {
    keep_max(e.alpha, normwise_error_eps<double>(ev.alpha[k], ref.alpha[k]));
    const auto err = particle_error_eps(ev, ref, k);
    if (err) keep_max(e.N, err);
    else keep_max(e.N_abs, ev.N.col(k).cwiseAbs().maxCoeff());
  }
  if (!e.N) e.unmeasured = Unmeasured::reference_zero;
  return e;
}

SolveErrors measure(const Problem<double>& pd, double x, int K, const std::string& text, Basis b,
                    core::Factorisation solve, const std::optional<PointEvaluation<Rational>>& ref, bool* extended) {
  SolveErrors e;
  if (!ref) {
    e.unmeasured = Unmeasured::twin_singular;
    return e;
  }
  try {
    const auto ev = evaluate(pd, x, K, text, EvalOptions{b, solve});
    require_finite(ev, "double", text);
    if (extended) *extended = ev.extended;
    return errors_against(ev, *ref);
  } catch (const SingularGram&) {
    e.unmeasured = Unmeasured::double_singular;
    return e;
  } catch (const NumericalBreakdown&) {
    e.breakdown = true;
    return e;
  }
}

template <class R>
void audit_points_in(const SceneSpec& scene, SceneAudit& out) {
  const Problem<double> pd = instantiate<double>(scene);
  const SceneSpec rounded = rounded_scene(scene, pd);
  const Problem<R> exact = instantiate<R>(scene), twin = instantiate<R>(rounded);
  const auto points = audit_points(scene, out.options.samples);
  std::vector<std::optional<PointAudit>> audited(points.size());
  parallel_for(points.size(), out.options.threads, [&](std::size_t i) {
    const AuditPoint& ap = points[i];
    PointAudit pa{ap, {}, {}};
    const double xd = round_to_double(ap.point.x);
    const R x = ScalarTraits<R>::from_rational(ap.point.x);
    const R xt = ScalarTraits<R>::from_rational(exact_rational(xd));
    std::map<Basis, Matrix<Rational>> twin_N;
    for (Basis b : all_bases()) {
      BasisAudit ba;
      ba.gram = gram_figures(exact, x, b);
      std::optional<PointEvaluation<Rational>> ref;
      try {
        ref = to_rational_evaluation(evaluate(twin, xt, scene.K, ap.point.text, EvalOptions{b, core::Factorisation::lu}));
        twin_N[b] = ref->N;
      } catch (const SingularGram&) {
      }
      ba.plain = measure(pd, xd, scene.K, ap.point.text, b, core::Factorisation::lu, ref, nullptr);
      ba.qr = measure(pd, xd, scene.K, ap.point.text, b, core::Factorisation::weighted_qr, ref, nullptr);
      ba.engine = measure(pd, xd, scene.K, ap.point.text, b, core::Factorisation::ldlt, ref, &ba.extended);
      // η of the plain LU solve, the figure the engine's threshold is set against.
      Evaluator<double> plain(pd, scene.K, core::update_error_bound, EvalOptions{b, core::Factorisation::lu},
                              {.singular = core::PrecisionPolicy::Singular::report});
      plain.reinit(xd, ap.point.text);
      if (!plain.singular() && std::isfinite(plain.error_bound())) ba.eta = plain.error_bound();
      pa.bases[b] = ba;
    }
    if (is_exact_v<R> && twin_N.size() == all_bases().size())
      pa.N_identical = twin_N[Basis::global] == twin_N[Basis::scaled] && twin_N[Basis::legendre] == twin_N[Basis::scaled];
    audited[i] = std::move(pa);
  });
  for (auto& pa : audited) out.points.push_back(std::move(*pa));
}

void keep(LevelAudit& level, Basis b, const GramFigures& g, const std::string& x) {
  if (!g.regular()) return;
  auto& c = level.C_M[b];
  if (!c || *g.inv_norm_inf > *c) {
    c = g.inv_norm_inf;
    level.worst_x[b] = x;
  }
}

template <class R>
LevelAudit audit_level(const SceneSpec& scene, const SceneAudit& done, int r) {
  LevelAudit level;
  level.level = r;
  if (r == 1) {
    level.h_max = largest_gap(scene.vertices);
    level.rho = scene.rho;
    for (const auto& p : done.points) {
      ++level.points;
      if (!p.bases.at(Basis::scaled).gram.regular()) ++level.singular;
      for (Basis b : all_bases()) keep(level, b, p.bases.at(b).gram, p.at.point.text);
    }
    return level;
  }
  const SceneSpec fine = tile(scene, r);
  level.h_max = largest_gap(fine.vertices);
  level.rho = fine.rho;
  const Problem<R> pb = instantiate<R>(fine);
  const auto points = audit_points(fine, done.options.samples);
  std::vector<std::map<Basis, GramFigures>> figures(points.size());
  parallel_for(points.size(), done.options.threads, [&](std::size_t i) {
    const R x = ScalarTraits<R>::from_rational(points[i].point.x);
    for (Basis b : all_bases()) figures[i].emplace(b, gram_figures(pb, x, b));
  });
  for (std::size_t i = 0; i < points.size(); ++i) {
    ++level.points;
    for (Basis b : all_bases()) {
      const GramFigures& g = figures[i].at(b);
      if (b == Basis::scaled && !g.regular()) ++level.singular;
      keep(level, b, g, points[i].point.text);
    }
  }
  return level;
}

}  // namespace

SceneAudit audit_scene(const SceneSpec& scene, const AuditOptions& options) {
  SceneAudit out{scene, options, scene.window.is_rational() ? "exact" : "mpfr:256", {}, {}};
  with_reference(scene, [&](auto tag) {
    using R = typename decltype(tag)::type;
    audit_points_in<R>(scene, out);
    for (int r : options.refine) out.levels.push_back(audit_level<R>(scene, out, r));
  });
  return out;
}

std::string to_string(Unmeasured u) {
  switch (u) {
    case Unmeasured::no: return "measured";
    case Unmeasured::twin_singular: return "twin singular";
    case Unmeasured::double_singular: return "double singular";
    case Unmeasured::reference_zero: return "reference zero";
  }
  return "?";
}

AuditSummary summarize(const SceneAudit& audit, Basis basis) {
  AuditSummary s;
  for (const auto& p : audit.points) {
    const BasisAudit& b = p.bases.at(basis);
    const std::string& x = p.at.point.text;
    if (!b.gram.regular()) {
      ++s.singular;
      continue;
    }
    ++s.regular;
    if (!s.C_M || *b.gram.inv_norm_inf > *s.C_M) s.C_M = b.gram.inv_norm_inf, s.worst_x = x;
    if (!s.kappa_max || *b.gram.kappa_inf > *s.kappa_max) s.kappa_max = b.gram.kappa_inf, s.kappa_max_x = x;
    keep_max(s.kappa2_max, b.gram.kappa_2);
    keep_max(s.err_plain_max, b.plain.N);
    keep_max(s.err_qr_max, b.qr.N);
    keep_max(s.alpha_err_engine_max, b.engine.alpha);
    if (b.engine.N && (!s.err_engine_max || *b.engine.N > *s.err_engine_max))
      s.err_engine_max = b.engine.N, s.err_engine_max_x = x;
    if (b.extended) ++s.extended;
    keep_max(s.zero_reference_N_abs, b.engine.N_abs);
    if (b.engine.unmeasured != Unmeasured::no) s.unmeasured[b.engine.unmeasured].push_back(x);
    if (b.engine.unmeasured == Unmeasured::double_singular && s.goal_met) {
      s.goal_met = false;
      s.goal_violation = "x = " + x + ": double found M(x) singular where the exact twin's is regular";
    }
    if (b.engine.N) {
      const double kappa = to_double(*b.gram.kappa_inf), err = *b.engine.N;
      const bool ok = (kappa > 1e6 || err <= 1e3) && err <= goal_kappa_factor * std::max(kappa, 1.0);
      if (!ok && s.goal_met) {
        s.goal_met = false;
        s.goal_violation = "x = " + x + ": error " + std::to_string(err) + " eps at kappa " + std::to_string(kappa);
      }
    }
    if (b.engine.breakdown && s.goal_met) {
      s.goal_met = false;
      s.goal_violation = "x = " + x + ": non-finite values";
    }
  }
  return s;
}

}  // namespace enrich::audit
