// How many Gauss points per integration cell, and what the quadrature costs
// the solution: the quadrature error estimated at every level.
//
// Why a fixed rule is not enough. The cells (cells.hpp) end at every
// breakpoint of the integrand, so on a cell N_j^ρ is a smooth rational
// function, a polynomial over det M(x), and Gauss–Legendre converges
// geometrically in the number of points n. But under homothetic refinement
// (Hypothesis 2.1) a cell's integrand is the same function of (x − x_j)/ρ at
// every level, so a fixed n keeps the same relative error while the
// discretisation error falls like h^(m+1) (Theorem 3.2): the quadrature
// error becomes the error, and the observed orders fall to H¹ ½ and L² 3/2
// (the boundary particles' ∫N_j^ρ′ does not cancel by symmetry).
//
// The estimate. Two solutions u_a, u_b of the same level with n and n + 2
// points per cell differ by about the quadrature error of u_a (the
// convergence in n is geometric, so u_b's own error is far smaller):
// ‖u_a − u_b‖ in L² and H¹ is reported as the quadrature error estimate.
//
// The choice ("auto"). From a start n (p + 1 at the first level, the last
// level's n after), the level is solved with n and n + 2 until the estimate
// is at most 1/100 of the error of u_b in both norms, so that the observed
// orders move by at most log₂(101/99) ≈ 0.03; u_b is reported. When the
// estimate stops falling (the next one is more than half the last in a norm
// not yet within its share) the two rules differ by round-off only and the
// rule is accepted as "round-off", and the next level starts one rule lower
// (round-off grows with the level). The number of points is capped by
// SolveLimits::max_quadrature ("limit", which `enrich solve` reports as a
// failed check). Because n only grows while the quadrature error is above
// the level's error or round-off, it stays bounded for a given precision:
// the cost stays linear in the DOFs.
//
// A fixed rule (quadrature = n) reports u_a and the same estimate. The twin
// solves with the primary's rule and no comparison: it separates round-off
// from the rest for the same discrete problem.
#pragma once

#include "solve/galerkin.hpp"

#include <optional>
#include <string>
#include <vector>

namespace enrich::solve {

/// Points added for the comparison rule.
inline constexpr int quadrature_step = 2;

struct QuadraturePlan {
  std::optional<int> fixed;         ///< the scene's points per cell; none: auto
  int start = 1;                    ///< auto: the first rule tried (at least p + 1)
  std::optional<int> error_points;  ///< the scene's error_quadrature; none: the rule's + 4
  bool compare = true;              ///< false: one solve with `fixed` (the twin)
};

struct QuadratureOutcome {
  int points = 0;         ///< the rule of the reported solution
  int compared_with = 0;  ///< the other rule of the estimate (0: none)
  int error_points = 0;   ///< the rule of the error norms
  int next_start = 0;     ///< where the next level's auto choice starts
  /// "met": the estimate is within its share of the error in both norms;
  /// "round-off" (auto): it stopped falling first; "limit" (auto): the
  /// largest rule was reached first; "not met" (fixed rule): above its
  /// share; "single": no comparison.
  std::string status;
  std::vector<int> tried;
};

template <class S>
struct GalerkinResult {
  Vector<S> coeff;
  ErrorNorms<S> error;
  std::optional<ErrorNorms<S>> estimate;  ///< squares of ‖u_a − u_b‖ (none: no comparison)
  QuadratureOutcome quadrature;
  long nnz = 0;
  SolveInfo info;  ///< the solver; its times summed over every rule tried
  double assembly_seconds = 0, error_seconds = 0;  ///< summed over every rule tried
};

/// The share of the error that the quadrature estimate may take: 1/100.
inline constexpr int quadrature_share_inverse = 100;

namespace detail {

// One level's solves with several rules and the errors of their solutions,
// every time and solver summed into the result.
template <class S>
class RuleTrials {
 public:
  RuleTrials(const SolveSpec& spec, const Problem<S>& pb, const EnrichedSpace& space, const std::vector<int>& dropped,
             const QuadraturePlan& plan, GalerkinResult<S>& r)
      : spec_(spec), pb_(pb), space_(space), dropped_(dropped), plan_(plan), r_(r), u_(spec.target, 2) {}

  Vector<S> solve(int points) {
    RuleSolution<S> s = solve_with_rule(spec_, pb_, space_, dropped_, points);
    r_.quadrature.tried.push_back(points);
    r_.nnz = s.nnz;
    r_.info.solver = s.info.solver;
    r_.info.factor_seconds += s.info.factor_seconds;
    r_.info.solve_seconds += s.info.solve_seconds;
    r_.assembly_seconds += s.assembly_seconds;
    return s.coeff;
  }
  // The error of `coeff` and, given `other`, the estimate ‖other − coeff‖.
  void measure(const Vector<S>& coeff, int points, const Vector<S>* other) {
    const auto t0 = std::chrono::steady_clock::now();
    ErrorNorms<S> d{S(0), S(0)};
    r_.quadrature.error_points = plan_.error_points.value_or(std::min(points + 4, SolveLimits::max_quadrature));
    r_.error = error_norms(pb_, space_, coeff, &u_, r_.quadrature.error_points, other, &d);
    if (other) r_.estimate = d;
    r_.error_seconds += seconds_since(t0);
  }
  // Whether a square of the estimate is within its share of the error's.
  bool within_share(const S& estimate_sq, const S& error_sq) const { return estimate_sq <= share_sq_ * error_sq; }

 private:
  const SolveSpec& spec_;
  const Problem<S>& pb_;
  const EnrichedSpace& space_;
  const std::vector<int>& dropped_;
  const QuadraturePlan& plan_;
  GalerkinResult<S>& r_;
  const model::TargetAt<S> u_;
  const S share_sq_ = S(1) / S(quadrature_share_inverse * quadrature_share_inverse);  // squares of norms
};

// A fixed rule n: u_a, and the estimate against n + 2 unless no comparison.
template <class S>
void fixed_rule(RuleTrials<S>& trials, int n, bool compare, GalerkinResult<S>& r) {
  r.coeff = trials.solve(n);
  r.quadrature.points = n;
  r.quadrature.next_start = n;
  if (!compare) {
    r.quadrature.status = "single";
    trials.measure(r.coeff, n, nullptr);
    return;
  }
  const Vector<S> b = trials.solve(n + quadrature_step);
  r.quadrature.compared_with = n + quadrature_step;
  trials.measure(r.coeff, n, &b);
  const bool met = trials.within_share(r.estimate->l2_sq, r.error.l2_sq) &&
                   trials.within_share(r.estimate->h1_sq, r.error.h1_sq);
  r.quadrature.status = met ? "met" : "not met";
}

// auto: compare n with n + 2 until the estimate is within its share.
template <class S>
void auto_rule(RuleTrials<S>& trials, int n, int lowest, GalerkinResult<S>& r) {
  Vector<S> a = trials.solve(n);
  std::optional<ErrorNorms<S>> last;
  for (;;) {
    const int nb = n + quadrature_step;
    Vector<S> b = trials.solve(nb);
    trials.measure(b, nb, &a);
    const ErrorNorms<S>& d = *r.estimate;
    const bool l2_met = trials.within_share(d.l2_sq, r.error.l2_sq), h1_met = trials.within_share(d.h1_sq, r.error.h1_sq);
    // Stalled: more than half the last estimate (squares: a quarter).
    const bool l2_stalled = last && d.l2_sq * S(4) > last->l2_sq, h1_stalled = last && d.h1_sq * S(4) > last->h1_sq;
    r.coeff = std::move(b);
    r.quadrature.points = nb;
    r.quadrature.compared_with = n;
    r.quadrature.next_start = n;
    if (l2_met && h1_met) {
      r.quadrature.status = "met";
      return;
    }
    if ((l2_met || l2_stalled) && (h1_met || h1_stalled)) {
      r.quadrature.status = "round-off";
      // Round-off grows with the level while the quadrature's relative error
      // stays: the next level tries one rule fewer, so that it can see the
      // estimate stall again instead of adding points that round-off hides.
      r.quadrature.next_start = std::max(n - quadrature_step, lowest);
      return;
    }
    if (nb + quadrature_step > SolveLimits::max_quadrature) {
      r.quadrature.status = "limit";
      return;
    }
    last = d;
    a = std::move(r.coeff);
    n = nb;
  }
}

}  // namespace detail

/// The level's Galerkin solution in S with the plan's rule (fixed, or chosen
/// as above), its error against the target, and the quadrature estimate.
template <class S>
GalerkinResult<S> galerkin_solve(const SolveSpec& spec, const Problem<S>& pb, const EnrichedSpace& space,
                                 const std::vector<int>& dropped, const QuadraturePlan& plan) {
  GalerkinResult<S> r;
  detail::RuleTrials<S> trials(spec, pb, space, dropped, plan, r);
  if (plan.fixed) detail::fixed_rule(trials, *plan.fixed, plan.compare, r);
  else detail::auto_rule(trials, std::max(plan.start, space.order + 1), space.order + 1, r);
  return r;
}

/// The same, instantiating the level in S.
template <class S>
GalerkinResult<S> galerkin_solve(const SolveSpec& spec, const SceneSpec& level, const EnrichedSpace& space,
                                 const std::vector<int>& dropped, const QuadraturePlan& plan) {
  return galerkin_solve<S>(spec, instantiate<S>(level), space, dropped, plan);
}

}  // namespace enrich::solve
