// The particle shape functions of the enrichment, evaluated at one point x:
//   M(x) and its derivatives        (2.8), Lemma 3.2,
//   T(x) = P(0) − Σ_i P(z_i) N_i^h  (2.7), (3.21),
//   α(x) = M⁻¹ T and its derivatives by the recursion in the proof of Lemma 3.6,
//   N_j^ρ(x) and its derivatives    (2.4), (3.24),
// with z = (x − x_j)/ρ exactly as in the paper, so dz/dx = 1/ρ.
//
// One chain computes them: the batch core of core/batch_kernel.hpp called
// for one point, so `run`, `eval`, `golden`, `prove`, `audit` and the
// commands' sweeps share one computation, value for value. The point
// evaluator, Evaluator<S>, is set up once for a problem with update flags
// (what to keep), options (the basis, the α solve) and a precision policy
// (where a point is redone in a wider scalar, what a singular M(x) does):
// evaluation_settings.hpp. reinit(x) evaluates, accessors read.
#pragma once

#include "arith/extended_precision.hpp"
#include "core/batch_evaluator.hpp"
#include "core/evaluation_settings.hpp"
#include "core/gram_solver.hpp"
#include "model/basis_kind.hpp"
#include "model/lagrange.hpp"
#include "model/problem.hpp"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

/// M(x) is singular: fewer than m + 1 particles have φ((x − x_j)/ρ) > 0
/// (Remark 2.3 (i); in 1D distinct particles never form a degenerate
/// pattern (ii), and repeated positions are refused by the scene reader).
struct SingularGram : std::runtime_error {
  SingularGram(std::string x_text, int in_support, int positive, int needed)
      : std::runtime_error("M(x) is singular at x = " + x_text + ": " +
                           std::to_string(positive) + " particle(s) with φ > 0 (" +
                           std::to_string(in_support) + " in I_x^ρ), m + 1 = " +
                           std::to_string(needed) + " needed (Remark 2.3)"),
        in_support(in_support), positive(positive), needed(needed) {}
  int in_support, positive, needed;
};

/// Everything the engine computes at one point, for derivative orders 0..K.
template <class S>
struct PointEvaluation {
  S x;
  int K;
  LagrangeValues<S> fe;          ///< N_i^h and derivatives on the element of x
  std::vector<Matrix<S>> gram;   ///< M^(k), k = 0..K
  std::vector<Vector<S>> T;      ///< T^(k)
  std::vector<Vector<S>> T_bound;///< Σ of |terms| of T^(k) (running-error companion)
  std::vector<Vector<S>> alpha;  ///< α^(k)
  int first_particle = 0;        ///< I_x^ρ = [first_particle, first_particle + rows)
  Matrix<S> N;                   ///< N(j, k) = d^k N_j^ρ / dx^k, j over I_x^ρ
  Matrix<S> N_bound;             ///< Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |D^(k−s)[Pφ]|
  int positive_window = 0;       ///< particles with φ(z_j) > 0
  bool extended = false;         ///< redone in Wider<S> by the precision policy (Evaluator)
};

using core::EvalOptions;

/// Every object of Section 2 at points x ∈ [a, b], for derivative orders
/// 0..K (K ≤ min(2, smoothness of φ), m ≤ 30, p ≤ 12: the scene limits, else
/// BadInput from the constructor), through the batch core
/// (core/batch_evaluator.hpp, evaluate_one): M^(k) (Lemma 3.2: Hankel
/// sequences in the scaled basis, outer products in the others), T^(k) in
/// product form (right_hand_side.hpp), α^(k) by the recursion in the proof
/// of Lemma 3.6, N_j^ρ by (3.24) and, in double, long double and float128,
/// the running-error bound η in units of ε. The constructor throws
/// BadInput outside the limits.
///
///   Evaluator<double> ev(pb, K, core::update_default | core::update_inverse);
///   ev.reinit(x, "0.25");
///   ev.shapes()(j, k);  ev.alpha(k);  ev.gram_solver().inverse();
///
/// In the exact engine every option gives the exact values. With the
/// default policy a double or long double point solved by ldlt keeps its
/// plain values (bit for bit) where η ≤ 128 ε and is redone in a wider
/// scalar elsewhere, so N_j^ρ stays within a few hundred ε of the exact
/// value of the rounded problem up to κ(M) ≈ 1/ε_float128.
template <class S>
class Evaluator {
 public:
  Evaluator(const Problem<S>& pb, int K, core::UpdateFlags update = core::update_default, EvalOptions options = {},
            core::PrecisionPolicy policy = {});

  /// Evaluates at x; `x_text` names the point in a SingularGram. With
  /// Singular::report a singular M(x) leaves singular() true and no values.
  const PointEvaluation<S>& reinit(const S& x, const std::string& x_text);

  bool singular() const { return singular_; }
  /// Everything of the last reinit (the objects not asked for are empty).
  const PointEvaluation<S>& values() const& { return point_; }
  PointEvaluation<S> values() && { return std::move(point_); }

  const LagrangeValues<S>& fe() const { return point_.fe; }
  /// N(j, k) = d^k N_j^ρ / dx^k for j over I_x^ρ, from first_particle().
  const Matrix<S>& shapes() const { return point_.N; }
  int first_particle() const { return point_.first_particle; }
  const Vector<S>& alpha(int k) const { return at(point_.alpha, k, core::update_alpha, "update_alpha"); }
  const Matrix<S>& gram(int k) const { return at(point_.gram, k, core::update_gram, "update_gram"); }
  const Vector<S>& rhs(int k) const { return at(point_.T, k, core::update_gram, "update_gram"); }
  /// η of the evaluation in S (before any widening), in units of S's ε.
  const S& error_bound() const;
  /// The point was redone in Wider<S> (PrecisionPolicy::Promotion::widen).
  bool extended() const { return point_.extended; }
  /// M^(0) of the last point factorised (update_inverse).
  const GramSolver<S>& gram_solver() const;
  /// The problem the last point was evaluated in: the evaluator's own, or
  /// with a per-target support the one-ρ problem ρ = ε(x) at that point.
  const Problem<S>& problem() const { return local_ ? *local_ : pb_; }

 private:
  template <class>
  friend class Evaluator;
  /// The wider evaluator's: the allowance in units of S's ε.
  Evaluator(const Problem<S>& pb, int K, core::UpdateFlags update, EvalOptions options, core::PrecisionPolicy policy,
            const S& allowed);
  template <class V>
  const typename V::value_type& at(const V& items, int k, core::UpdateFlags flag, const char* name) const;
  void require(core::UpdateFlags flag, const char* name) const;
  /// The batch core for x in S, as it comes; η into eta_ when `bound`.
  void plain(const S& x, const std::string& x_text, bool bound);
  /// The point again in W = Wider<S>: the element of x and the neighbours
  /// I_x^ρ converted exactly into W, evaluated there (with W's own policy
  /// step) and rounded back into S. Rows keep the numbering of the plain
  /// evaluation (a neighbour W finds just outside the support, |x − x_j| >
  /// ρ, has N_j^ρ = 0 exactly).
  template <class W>
  void widen(const std::string& x_text);

  const Problem<S>& pb_;
  std::optional<Problem<S>> local_;  ///< per-target: the problem at the last point
  std::shared_ptr<const core::detail::WindowTables<S>> tables_;  ///< the window in S, made once
  int K_;
  core::UpdateFlags update_;
  EvalOptions options_;
  core::PrecisionPolicy policy_;
  S allowed_;
  PointEvaluation<S> point_;
  bool singular_ = false;
  std::optional<S> eta_;
  std::optional<GramSolver<S>> solver_;
};

template <class S>
Evaluator<S>::Evaluator(const Problem<S>& pb, int K, core::UpdateFlags update, EvalOptions options,
                        core::PrecisionPolicy policy)
    : Evaluator(pb, K, update, options, policy, S(policy.threshold)) {}

template <class S>
Evaluator<S>::Evaluator(const Problem<S>& pb, int K, core::UpdateFlags update, EvalOptions options,
                        core::PrecisionPolicy policy, const S& allowed)
    : pb_(pb), K_(K), update_(update), options_(options), policy_(policy), allowed_(allowed) {
  if (has(update_, core::update_inverse)) update_ = update_ | core::update_gram;
  core::BatchEvaluatorOf<S>::check_limits(pb, K, options.diffuse);
  tables_ = core::BatchEvaluatorOf<S>::window_tables(pb.window);
}

template <class S>
void Evaluator<S>::require(core::UpdateFlags flag, const char* name) const {
  if (!has(update_, flag)) throw std::logic_error(std::string("Evaluator: the value asked for needs ") + name);
}

template <class S>
template <class V>
const typename V::value_type& Evaluator<S>::at(const V& items, int k, core::UpdateFlags flag, const char* name) const {
  require(flag, name);
  return items.at(static_cast<std::size_t>(k));
}

template <class S>
const S& Evaluator<S>::error_bound() const {
  require(core::update_error_bound, "update_error_bound");
  if (!eta_) throw std::logic_error("Evaluator: no error bound in " + ScalarTraits<S>::name() + " (hardware floats only)");
  return *eta_;
}

template <class S>
const GramSolver<S>& Evaluator<S>::gram_solver() const {
  require(core::update_inverse, "update_inverse");
  return *solver_;
}

template <class S>
void Evaluator<S>::plain(const S& x, const std::string& x_text, bool bound) {
  core::BatchOf<S> out;
  // The core keeps its details always: a singular point is named with its
  // count of positive windows. They are copied out with update_gram.
  core::BatchOptions options(core::update_alpha | core::update_gram, options_);
  options.error_bound = bound;
  core::BatchEvaluatorOf<S>::evaluate_one(problem(), K_, options, x, out, tables_.get());
  const int m1 = problem().m + 1;
  const bool details = has(update_, core::update_gram);
  singular_ = out.singular[0] != 0;
  if (singular_) {
    const auto [lo, hi] = problem().particles.neighbours(x);
    if (policy_.singular == core::PrecisionPolicy::Singular::raise) throw SingularGram(x_text, hi - lo, out.positive[0], m1);
    point_ = PointEvaluation<S>{};
    point_.x = x;
    point_.K = K_;
    point_.fe = lagrange(problem().mesh, problem().mesh.element_of(x), x, K_);
    point_.first_particle = lo;
    point_.positive_window = out.positive[0];
    return;
  }
  PointEvaluation<S> ev{x, K_, lagrange(problem().mesh, problem().mesh.element_of(x), x, K_), {}, {}, {}, {}, out.first[0],
                        {}, {}, out.positive[0]};
  const int n = out.count[0];
  ev.alpha.assign(K_ + 1, Vector<S>(m1));
  ev.N.resize(n, K_ + 1);
  if (details) {
    ev.gram.assign(K_ + 1, Matrix<S>(m1, m1));
    ev.T.assign(K_ + 1, Vector<S>(m1));
    ev.T_bound.assign(K_ + 1, Vector<S>(m1));
    ev.N_bound.resize(n, K_ + 1);
  }
  for (int k = 0; k <= K_; ++k) {
    for (int a = 0; a < m1; ++a) {
      ev.alpha[k](a) = out.alpha[out.alpha_index(0, k, a)];
      if (!details) continue;
      for (int b = 0; b < m1; ++b) ev.gram[k](a, b) = out.gram[out.gram_index(0, k, a, b)];
      ev.T[k](a) = out.T[out.alpha_index(0, k, a)];
      ev.T_bound[k](a) = out.T_bound[out.alpha_index(0, k, a)];
    }
    for (int j = 0; j < n; ++j) {
      ev.N(j, k) = out.N[out.shape_index(0, j, k)];
      if (details) ev.N_bound(j, k) = out.N_bound[out.shape_index(0, j, k)];
    }
  }
  if (bound) eta_ = out.eta[0];
  point_ = std::move(ev);
}

template <class S>
template <class W>
void Evaluator<S>::widen(const std::string& x_text) {
  const PointEvaluation<S>& p = point_;
  const int e = p.fe.element, n = static_cast<int>(p.N.rows());
  std::vector<W> positions, dilations;
  for (int j = 0; j < n; ++j) {
    positions.push_back(W(problem().particles.position(p.first_particle + j)));
    if (problem().particles.per_particle()) dilations.push_back(W(problem().particles.dilation(p.first_particle + j)));
  }
  // The element with S's own node coordinates (not recomputed in W): the
  // wider evaluation is of the same rounded problem.
  std::vector<W> nodes;
  for (int l = 0; l <= problem().p(); ++l) nodes.push_back(W(problem().mesh.node(problem().mesh.first_node(e) + l)));
  const Problem<W> local{FeMesh<W>({W(problem().mesh.vertices()[e]), W(problem().mesh.vertices()[e + 1])}, problem().p(), nodes),
                         Particles<W>(positions, W(problem().particles.rho()), dilations, std::nullopt,
                                      W(problem().particles.support_slope())),
                         problem().window, problem().m, problem().mode};
  // The same absolute allowance in W's ε (a power of 2: exact).
  const W allowed = W(allowed_) * (W(ScalarTraits<S>::epsilon()) / ScalarTraits<W>::epsilon());
  Evaluator<W> wider(local, K_, static_cast<core::UpdateFlags>(update_ & ~core::update_inverse), options_, policy_,
                     allowed);
  const PointEvaluation<W>& wide = wider.reinit(W(p.x), x_text);
  // Through long double when W is float128 (Boost converts float128 to the
  // built-in types); at most one extra rounding, below ε of S.
  using Via = std::conditional_t<std::is_same_v<W, Quad>, long double, W>;
  auto down = [](const auto& mat) { return mat.template cast<Via>().template cast<S>().eval(); };
  PointEvaluation<S> ev = p;
  ev.fe.d = down(wide.fe.d);
  ev.fe.bound = down(wide.fe.bound);
  for (int k = 0; k <= K_; ++k) {
    ev.alpha[k] = down(wide.alpha[k]);
    if (ev.gram.empty()) continue;
    ev.gram[k] = down(wide.gram[k]);
    ev.T[k] = down(wide.T[k]);
    ev.T_bound[k] = down(wide.T_bound[k]);
  }
  ev.N.setZero();
  ev.N.middleRows(wide.first_particle, wide.N.rows()) = down(wide.N);
  if (ev.N_bound.size()) {
    ev.N_bound.setZero();
    ev.N_bound.middleRows(wide.first_particle, wide.N.rows()) = down(wide.N_bound);
  }
  ev.positive_window = wide.positive_window;
  ev.extended = true;
  point_ = std::move(ev);
}

template <class S>
const PointEvaluation<S>& Evaluator<S>::reinit(const S& x, const std::string& x_text) {
  using W = typename Wider<S>::type;
  eta_.reset();
  solver_.reset();
  // A per-target support: at x, the problem of the one dilation ε(x).
  if (pb_.particles.per_target()) {
    if (local_)
      local_->particles.move_to_target(pb_.particles, x);
    else
      local_.emplace(Problem<S>{pb_.mesh, pb_.particles.at_target(x), pb_.window, pb_.m, pb_.mode});
  }
  const bool hardware = !is_exact_v<S> && std::is_floating_point_v<S>;
  const bool widening =
      !std::is_void_v<W> && policy_.widens() && options_.factorisation == core::Factorisation::ldlt;
  plain(x, x_text, hardware && (widening || has(update_, core::update_error_bound)));
  if (singular_) return point_;
  if constexpr (!std::is_void_v<W>)
    if (widening && !(*eta_ <= allowed_)) widen<W>(x_text);
  if (has(update_, core::update_inverse)) solver_.emplace(point_.gram[0]);
  return point_;
}

/// The point evaluator's values at x in one call:
/// Evaluator<S>(pb, K, update_default, options).reinit(x, x_text).
template <class S>
PointEvaluation<S> evaluate(const Problem<S>& pb, const S& x, int K, const std::string& x_text,
                            const EvalOptions& options = {}) {
  Evaluator<S> ev(pb, K, core::update_default, options);
  ev.reinit(x, x_text);
  return std::move(ev).values();
}

// The point evaluator is compiled once per engine scalar, in
// evaluator_<scalar>.cpp; every other translation unit links those copies
// instead of instantiating it again (in the sanitizer build six files that
// did so took three to four minutes each). The long double file also holds
// float128's, the last widening step. A file compiled with
// ENRICH_EVALUATE_EVERYWHERE instantiates its own copy (the mutation
// guards, tests/mutation/: a mutant header must reach them).
#ifndef ENRICH_EVALUATE_EVERYWHERE
extern template class Evaluator<double>;
extern template class Evaluator<long double>;
extern template class Evaluator<Quad>;
extern template class Evaluator<Mpfr>;
extern template class Evaluator<Rational>;
#endif

}  // namespace enrich
