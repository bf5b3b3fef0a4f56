#include "solve/solve_run.hpp"

#include "arith/engine_dispatch.hpp"
#include "scene/gram_regularity.hpp"
#include "scene/refinement.hpp"
#include "solve/nullity.hpp"
#include "solve/quadrature_choice.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>

namespace enrich::solve {

using nlohmann::json;

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

std::optional<double> observed_order(double e_prev, double e, double h_prev, double h) {
  if (!(e_prev > 0) || !(e > 0) || !(h_prev > h)) return std::nullopt;
  return std::log(e_prev / e) / std::log(h_prev / h);
}

namespace {

template <class S>
Vector<double> to_double_vector(const Vector<S>& v) {
  Vector<double> out(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) out(i) = to_double(v(i));
  return out;
}

template <class S>
double root(const S& square) {
  return std::sqrt(to_double(square));
}

// Uniform FE-only scene on [a, b] whose space has about `dofs` functions.
SceneSpec fe_scene_with_dofs(const SceneSpec& like, long dofs) {
  SceneSpec s = like;
  const long N = std::max(1L, std::lround(static_cast<double>(dofs - 1) / like.order));
  s.vertices.clear();
  for (long e = 0; e <= N; ++e) s.vertices.push_back(like.a() + (like.b() - like.a()) * Rational(e, N));
  return s;
}

// The level in double, instantiated once for every double computation of it.
class DoubleLevel {
 public:
  explicit DoubleLevel(const SceneSpec& level) : level_(level) {}
  const Problem<double>& problem() {
    if (!pb_) pb_.emplace(instantiate<double>(level_));
    return *pb_;
  }

 private:
  const SceneSpec& level_;
  std::optional<Problem<double>> pb_;
};

json engine_solution(const SolveSpec& spec, const SceneSpec& level, DoubleLevel& in_double, const EnrichedSpace& space,
                     const std::vector<int>& dropped, const EngineSpec& engine, const QuadraturePlan& plan,
                     Vector<double>& coeff, QuadratureOutcome* outcome = nullptr) {
  return with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    const auto r = [&] {
      if constexpr (std::is_same_v<S, double>) return galerkin_solve<S>(spec, in_double.problem(), space, dropped, plan);
      else return galerkin_solve<S>(spec, level, space, dropped, plan);
    }();
    coeff = to_double_vector(r.coeff);
    if (outcome) *outcome = r.quadrature;
    json q{{"points", r.quadrature.points},
           {"error_points", r.quadrature.error_points},
           {"status", r.quadrature.status},
           {"tried", r.quadrature.tried}};
    if (r.estimate) {
      q["compared_with"] = r.quadrature.compared_with;
      q["estimate_l2"] = root(r.estimate->l2_sq);
      q["estimate_h1"] = root(r.estimate->h1_sq);
    }
    return json{{"engine", engine.name()},
                {"solver", r.info.solver},
                {"nnz", r.nnz},
                {"quadrature", q},
                {"error_l2", root(r.error.l2_sq)},
                {"error_h1", root(r.error.h1_sq)},
                {"error_l2_squared", ScalarTraits<S>::to_json(r.error.l2_sq)},
                {"seconds",
                 {{"assembly", r.assembly_seconds},
                  {"factorisation", r.info.factor_seconds},
                  {"solve", r.info.solve_seconds},
                  {"errors", r.error_seconds}}}};
  });
}

}  // namespace

namespace {

json report_header(const SolveSpec& spec, const SolveRunOptions& opt) {
  json report{{"scene", spec.scene.path},
              {"engine", opt.engine.name()},
              {"problem",
               {{"kappa", rational_string(spec.kappa)},
                {"c", rational_string(spec.c)},
                {"solution", spec.target.name()},
                {"left", spec.left == Boundary::dirichlet ? "dirichlet" : "neumann"},
                {"right", spec.right == Boundary::dirichlet ? "dirichlet" : "neumann"}}},
              {"p", spec.scene.order},
              {"m", spec.scene.m},
              {"window", spec.scene.window.name()},
              {"quadrature", spec.quadrature ? json(*spec.quadrature) : json("auto")},
              {"enriched", spec.enriched == SolveSpec::Enriched::all ? "all"
                           : spec.enriched == SolveSpec::Enriched::none ? "none" : "intervals"},
              {"levels", json::array()}};
  // The patch test: a polynomial u of degree ≤ m lies in the space where
  // every element is enriched (consistency (2.6)), so u_h = u up to the
  // quadrature and round-off.
  report["patch_test"] = spec.target.is_rational() && spec.target.degree() <= spec.scene.m &&
                         spec.enriched == SolveSpec::Enriched::all;
  if (spec.expected_order_l2) report["expected_order_l2"] = *spec.expected_order_l2;
  if (spec.expected_order_h1) report["expected_order_h1"] = *spec.expected_order_h1;
  if (spec.error_quadrature) report["error_quadrature"] = *spec.error_quadrature;
  return report;
}

// The particle functions a level drops and why (its report entry "nullity").
struct LevelNullity {
  json report;
  std::vector<int> dropped;
  int structural = 0;
  bool exact = false;
};

// Linear dependence: exact when affordable, else the structural kernel; the
// summed particle basis (enriched_space.hpp) where its vanishing functions
// are exactly the kernel, so that the rest is independent (sets space.summed).
LevelNullity level_nullity(const SolveSpec& spec, const SceneSpec& level, EnrichedSpace& space) {
  LevelNullity out;
  const auto t0 = std::chrono::steady_clock::now();
  out.structural = static_cast<int>(space.structural_drop().size());
  int value = out.structural;
  if (space.candidates() > 0 && space.candidates() <= spec.exact_rank_max_particles) {
    const NullityResult nr = exact_nullity(level, space);
    out.dropped = nr.dropped;
    out.exact = true;
    value = nr.nullity;
    out.report = {{"value", nr.nullity}, {"method", "exact"}, {"exact", nr.nullity}, {"certified", nr.certified},
                  {"points_per_cell", nr.points_per_cell}, {"matches_structural_drop", nr.matches_structural_drop},
                  {"kernel_identity_failures", nr.kernel_residual_nonzero}};
  } else {
    out.dropped = space.structural_drop();
    out.report = {{"value", out.structural}, {"method", "structural"}, {"exact", nullptr}, {"verified", false}};
  }
  out.report["structural"] = out.structural;
  out.report["clusters"] = space.clusters;
  if (spec.summed_basis) {
    const std::vector<int> zero = space.summed_drop();
    if (static_cast<int>(zero.size()) == value) {
      space.summed = true;
      out.dropped = zero;
    }
  }
  out.report["dropped"] = out.dropped;
  out.report["seconds"] = seconds_since(t0);
  return out;
}

// double diagnostics of a level: SuiteSparseQR's rank before and after the
// drop (which judges a structural nullity, nullity.hpp) and condition
// estimates beside FE alone on the same mesh.
void add_double_diagnostics(json& L, const SolveSpec& spec, const SceneSpec& level, DoubleLevel& in_double,
                            const EnrichedSpace& space, const LevelNullity& nullity, const QuadratureOutcome& quad,
                            int l) {
  auto t0 = std::chrono::steady_clock::now();
  const Problem<double>& pb = in_double.problem();
  const auto full = constrained_system(spec, pb, space, {}, quad.points);
  double tol = 0;
  const long rank_full = spqr_rank(full.A, tol);
  // The dropped functions fixed to 0 in the same system: what
  // constrained_system(…, dropped, …) assembles (the ends were constrained
  // first, and a zero value moves nothing to the right-hand side).
  LinearSystem<double> kept = full;
  std::map<int, double> zero;
  for (int d : nullity.dropped) zero[d] = 0;
  constrain(kept, zero);
  double tol_kept = 0;
  const long rank_kept = spqr_rank(kept.A, tol_kept);
  L["nullity"]["spqr_double"] = full.A.rows() - rank_full;
  L["nullity"]["spqr_double_after_drop"] = kept.A.rows() - rank_kept;
  L["nullity"]["spqr_tolerance"] = tol;
  if (!nullity.exact) {
    const long before = full.A.rows() - rank_full, after = kept.A.rows() - rank_kept;
    const StructuralVerdict verdict = judge_structural(nullity.structural, before, after);
    L["nullity"]["verified"] = verdict == StructuralVerdict::verified;
    if (verdict == StructuralVerdict::refuted)
      throw NumericalBreakdown(
          spec.scene.path + " (level " + std::to_string(l) + "): the structural nullity " +
          std::to_string(nullity.structural) + " is below SuiteSparseQR's " + std::to_string(before) + ", which finds " +
          std::to_string(after) + " dependent function(s) left after the drop: raise "
          "solve.exact_rank_max_particles to at least " + std::to_string(space.candidates()) +
          " (the candidates) so that the nullity is computed exactly");
  }
  L["seconds"]["spqr"] = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const EnrichedSpace fe_space = build_space(level, std::vector<char>(space.elements, 0));
  const auto fe = constrained_system(spec, pb, fe_space, {}, quad.points);
  L["cond1_estimate"] = cond1_estimate(kept.A);
  L["cond1_estimate_fe"] = cond1_estimate(fe.A);
  L["seconds"]["condition"] = seconds_since(t0);
}

// The twin: the same discrete problem in more precision, and its difference
// from the primary solution `coeff`.
json twin_solution(const SolveSpec& spec, const SceneSpec& level, DoubleLevel& in_double, const EnrichedSpace& space,
                   const std::vector<int>& dropped, const QuadratureOutcome& quad, const Vector<double>& coeff) {
  const QuadraturePlan reported{quad.points, 1, quad.error_points, false};  // the primary's rule
  Vector<double> twin_coeff;
  json twin = engine_solution(spec, level, in_double, space, dropped, *spec.twin, reported, twin_coeff);
  const Vector<double> diff = coeff - twin_coeff;
  const auto dn = error_norms<double>(in_double.problem(), space, diff, nullptr, quad.error_points);
  twin["coefficient_difference_max"] = diff.cwiseAbs().maxCoeff();
  twin["difference_l2"] = std::sqrt(dn.l2_sq);
  twin["difference_h1"] = std::sqrt(dn.h1_sq);
  return twin;
}

// FE alone with about the same number of DOFs.
json fe_equal_dofs(const SolveSpec& spec, const SceneSpec& level, long dofs) {
  const SceneSpec fe_level = fe_scene_with_dofs(level, dofs);
  const EnrichedSpace fe_space = build_space(fe_level, std::vector<char>(fe_level.vertices.size() - 1, 0));
  const auto r = galerkin_solve<double>(spec, fe_level, fe_space, {}, QuadraturePlan{spec.quadrature, 1, spec.error_quadrature, true});
  return {{"elements", fe_space.elements}, {"dofs", fe_space.nodes}, {"error_l2", std::sqrt(r.error.l2_sq)},
          {"error_h1", std::sqrt(r.error.h1_sq)}, {"quadrature_points", r.quadrature.points}};
}

}  // namespace

json run_solve(const SolveSpec& spec, const SolveRunOptions& opt) {
  check_engine_allowed(spec.scene, opt.engine);
  if (opt.engine.exact() && !spec.target.is_rational())
    throw BadInput("--engine", "exact", "the exact engine needs a polynomial solution (" + spec.target.name() + " is not rational)");
  const int levels = opt.levels.value_or(spec.levels);
  check_refinement_limits(spec.scene, levels, "--levels");
  show_progress() = opt.verbose;
  json report = report_header(spec, opt);
  struct Previous {
    double h, error_l2, error_h1;
  };
  std::optional<Previous> prev;
  QuadraturePlan plan{spec.quadrature, 1, spec.error_quadrature, true};
  for (int l = 0; l < levels; ++l) {
    const auto t_level = std::chrono::steady_clock::now();
    const SceneSpec level = refine(spec.scene, l);
    const auto enriched = enriched_elements(spec, level);
    if (l > 0) require_regular_gram_on(level, enriched, spec.scene.path + " (level " + std::to_string(l) + ")");
    EnrichedSpace space = build_space(level, enriched);
    const double setup_seconds = seconds_since(t_level);
    if (opt.verbose)
      std::cerr << "level " << l << ": " << space.elements << " elements, " << space.candidates()
                << " particle functions\n";
    const LevelNullity nullity = level_nullity(spec, level, space);
    const std::vector<int>& dropped = nullity.dropped;

    // The primary solve.
    Vector<double> coeff;
    QuadratureOutcome quad;
    DoubleLevel in_double(level);
    const json primary = engine_solution(spec, level, in_double, space, dropped, opt.engine, plan, coeff, &quad);
    plan.start = quad.next_start;
    const double h = to_double(largest_gap(level.vertices));
    const long dofs = space.dofs() - static_cast<long>(dropped.size());
    json L{{"level", l},
           {"elements", space.elements},
           {"enriched_elements", space.enriched_count()},
           {"h", h},
           {"rho", to_double(level.rho)},
           {"dofs", dofs},
           {"particle_basis", space.summed ? "summed" : "plain"},
           {"dofs_fe", space.nodes},
           {"dofs_particle", space.candidates() - static_cast<long>(dropped.size())},
           {"particle_candidates", space.candidates()},
           {"dropped", dropped.size()},
           {"nullity", nullity.report},
           {"nnz", primary["nnz"]},
           {"solver", primary["solver"]},
           {"quadrature", primary["quadrature"]},
           {"error_l2", primary["error_l2"]},
           {"error_h1", primary["error_h1"]},
           {"seconds", primary["seconds"]}};
    L["seconds"]["nullity"] = nullity.report["seconds"];
    L["seconds"]["setup"] = setup_seconds;  // exact refinement, regularity sweep, index sets
    if (space.dofs() <= spec.spqr_max_dofs) add_double_diagnostics(L, spec, level, in_double, space, nullity, quad, l);
    if (spec.twin && dofs <= spec.twin_max_dofs) L["twin"] = twin_solution(spec, level, in_double, space, dropped, quad, coeff);
    if (spec.compare_fe) L["fe_equal_dofs"] = fe_equal_dofs(spec, level, dofs);
    const double error_l2 = primary["error_l2"], error_h1 = primary["error_h1"];
    if (prev) {
      if (auto o = observed_order(prev->error_l2, error_l2, prev->h, h)) L["order_l2"] = *o;
      if (auto o = observed_order(prev->error_h1, error_h1, prev->h, h)) L["order_h1"] = *o;
    }
    prev = Previous{h, error_l2, error_h1};
    L["seconds"]["total"] = seconds_since(t_level);
    L["peak_rss_mib"] = peak_rss_mib();
    if (opt.verbose)
      std::cerr << "level " << l << ": dofs " << L["dofs"] << ", L2 error " << L["error_l2"] << ", "
                << L["seconds"]["total"].get<double>() << " s\n";
    report["levels"].push_back(L);
  }
  return report;
}

}  // namespace enrich::solve
