// The batch call for the particle shape functions N_j^ρ(x) and their
// derivatives (3.24) at many points, in every scalar the engine has (double,
// long double, Mpfr, Rational, and float128 for the engine's last widening
// step). The commands' sweeps (core/sweep_points.hpp: converge, plot, the
// solve's nullity), the Galerkin solve's shape values
// (lib/solve/shape_values.hpp) and the point evaluator (evaluator.hpp,
// Evaluator::reinit: one point, with BatchOptions::details) run on it;
// enrich-bench times it beside the baseline. The mathematics of Section 2 —
// M^(k) by Lemma 3.2, T^(k) with T_r = 0 for r ≤ p (Lemma 3.4) and the
// product form of S_{r,0} (right_hand_side.hpp), α^(k) by the recursion in
// the proof of Lemma 3.6, N_j^ρ by (3.24) — with, in the scaled basis,
//   * M^(k) are Hankel matrices in 1D with the scaled basis, so a point
//     accumulates 2m + 1 window moments per derivative instead of (m+1)²
//     entries (batch_kernel.hpp gives the formulas);
//   * many points per call, with one work space per chunk and in-place
//     arithmetic (inplace.hpp): no heap allocation per point, and none per
//     operation for MPFR and GMP; compile-time sizes for double, m = 2, 3, 4;
//   * the neighbour range I_x^ρ and the element of x are advanced from the
//     previous point when the points ascend (binary search otherwise), with
//     the same predicates as Particles::neighbours and FeMesh::element_of, so
//     the sets are those the point evaluator uses;
//   * N_j^ρ(k) is returned, α^(k) on request, and in double and long double
//     on request the running-error bound η with a per-point status saying
//     where it exceeds the engine's threshold (BatchOptions);
//   * M^(0) is factored by an unpivoted LDLᵀ (it is symmetric positive
//     definite when regular, Remark 2.3), partial-pivoting LU if a pivot is
//     not positive.
// In double and MPFR the results agree with the outer-product form
// (BatchOptions::outer_products) within the per-value round-off allowances of
// lib/golden/allowance.hpp; in rationals they are equal; and the point evaluator gives
// the sweep's values bit for bit (tests/test_fast_batch.cpp).
#pragma once

#include "arith/extended_precision.hpp"
#include "arith/numeric_types.hpp"
#include "core/evaluation_settings.hpp"
#include "model/problem.hpp"

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace enrich::core {

namespace detail {
template <class S>
struct WideTwin;  // batch_kernel.hpp
template <class S>
struct WindowTables;  // window_tables.hpp
}  // namespace detail

inline constexpr int max_consistency = 30;  ///< m ≤ 30 (SceneLimits::max_consistency)
inline constexpr int max_derivative = 2;    ///< K ≤ 2 (the splines are C²)
inline constexpr int max_fe_order = 12;     ///< p ≤ 12 (SceneLimits::max_order)

/// What a batch computes and keeps beside N_j^ρ(k), made from the update
/// flags and the method of evaluation_settings.hpp (the kernel reads the
/// fields).
struct BatchOptions {
  BatchOptions() = default;
  explicit BatchOptions(UpdateFlags update, EvalOptions method = {})
      : alpha(has(update, update_alpha)),
        error_bound(has(update, update_error_bound)),
        details(has(update, update_gram | update_inverse)),
        basis(method.basis),
        factorisation(method.factorisation),
        outer_products(method.outer_products),
        diffuse(method.diffuse) {}
  bool alpha = false;        ///< α^(k) of every point (BatchOf::alpha)
  bool error_bound = false;  ///< hardware floats: η of every point and needs_engine (BatchOf::eta)
  bool details = false;      ///< M^(k), T^(k), T_bound, N_bound, positive (BatchOf)
  Basis basis = Basis::scaled;
  Factorisation factorisation = Factorisation::ldlt;
  bool outer_products = false;
  int diffuse = -1;  ///< EvalOptions::diffuse
};

/// The output of a batch: for point q, N_j^ρ(k) for j = first[q] + i,
/// i < count[q], at N[(q · stride + i) · (K + 1) + k]; singular[q] = 1 where
/// fewer than m + 1 windows are positive, so M(x) is singular (Remark 2.3):
/// count[q] = 0 and no values there (the batch's status per point, never an
/// exception; the point evaluator names such a point in its SingularGram); pivoted[q] = 1 where
/// the unpivoted LDLᵀ met a pivot that was not positive and partial-pivoting
/// LU solved instead (round-off on a nearly singular M(x); never in rationals).
/// With BatchOptions::alpha, α^(k)_a at alpha[(q · (K + 1) + k) · (m + 1) + a].
/// With BatchOptions::error_bound (double, long double), eta[q] is the
/// first-order running-error bound η (phases.hpp, error_bound), in
/// units of ε, for the batch's own M, T and α (phases.hpp, error_bound), and
/// needs_engine[q] = 1 where η > the policy's threshold: there the batch's
/// values are not certified to the engine's goal and the point must be
/// redone by the point evaluator, which widens it (evaluator.hpp). With the
/// policy's widening the batch first redoes such points itself as the point
/// evaluator would, at the batch's speed: in Wider<S> on the problem
/// converted exactly, kept where that meets the same absolute bound (128 ε
/// of S), else in float128 (from
/// double: long double first), the last resort, kept without a bound; such
/// a point's values are rounded back, widened[q] = 1, needs_engine[q] = 0
/// and eta[q] is the wider bound in S's ε (NaN from float128). A point
/// whose I_x^ρ differs in the wider scalar keeps needs_engine[q] = 1.
/// With BatchOptions::details: M^(k)_ab = gram[gram_index(q, k, a, b)]
/// (Lemma 3.2), T^(k)_a and its Σ|terms| at T[alpha_index(q, k, a)] and
/// T_bound[…], N_bound (Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |D^(k−s)[Pφ]|, laid out
/// as N) and positive[q], the particles with φ(z_j) > 0 (set also where
/// M(x) is singular).
template <class S>
struct BatchOf {
  int K = 0, stride = 0, m = 0;
  std::vector<int> first, count, positive;
  std::vector<unsigned char> pivoted, needs_engine, widened, singular;
  std::vector<S> N, alpha, eta, gram, T, T_bound, N_bound;
  std::size_t shape_index(std::size_t q, int i, int k) const {
    return (q * static_cast<std::size_t>(stride) + static_cast<std::size_t>(i)) * static_cast<std::size_t>(K + 1) +
           static_cast<std::size_t>(k);
  }
  std::size_t alpha_index(std::size_t q, int k, int a) const {
    return (q * static_cast<std::size_t>(K + 1) + static_cast<std::size_t>(k)) * static_cast<std::size_t>(m + 1) +
           static_cast<std::size_t>(a);
  }
  std::size_t gram_index(std::size_t q, int k, int a, int b) const {
    return ((q * static_cast<std::size_t>(K + 1) + static_cast<std::size_t>(k)) * static_cast<std::size_t>(m + 1) +
            static_cast<std::size_t>(a)) * static_cast<std::size_t>(m + 1) + static_cast<std::size_t>(b);
  }
  const S& shape(std::size_t q, int i, int k) const { return N[shape_index(q, i, k)]; }
  const S& alpha_of(std::size_t q, int k, int a) const { return alpha[alpha_index(q, k, a)]; }
};

template <class S>
class BatchEvaluatorOf {
 public:
  /// Throws BadInput when m is outside 2..30 (1..30 in MLS mode), K > min(2, smoothness of φ) or p > 12.
  /// With options.error_bound, a point's values are kept where η ≤
  /// policy.threshold·ε and, with the policy's widening, redone in the
  /// wider scalar elsewhere (BatchOf).
  BatchEvaluatorOf(const Problem<S>& pb, int K, BatchOptions options = {}, PrecisionPolicy policy = {});
  /// The same with the allowance `allowed` in units of S's ε (the wider
  /// batch's, which keeps the narrow one's absolute allowance).
  BatchEvaluatorOf(const Problem<S>& pb, int K, BatchOptions options, PrecisionPolicy policy, const S& allowed);

  /// The most particles any point can have in I_x^ρ (the batch stride).
  int max_neighbours() const { return stride_; }
  int K() const { return K_; }
  const BatchOptions& options() const { return options_; }

  /// Evaluates every x (best ascending: the searches are then shared) into
  /// `out`, resized only when it is too small. `threads` > 1 splits the batch
  /// into contiguous chunks, one worker each (for_each_part: an MPFR batch
  /// runs at the calling thread's precision in every chunk).
  /// A singular M(x) sets out.singular (no exception).
  void evaluate(std::span<const S> x, BatchOf<S>& out, int threads = 1) const;

  /// The chunk [begin, end) of `x` into `out` (already sized), on this thread.
  void evaluate_range(const S* x, std::size_t begin, std::size_t end, BatchOf<S>& out) const;

  /// The batch for the single point x into `out` (point 0), with the stride
  /// of x's own neighbours: no set-up that grows with the particles. No
  /// widening (options.error_bound gives η; the point evaluator decides).
  /// This is Evaluator::reinit's call. Throws BadInput as the constructor does.
  /// `tables`: the window's tables in S, made once by window_tables and kept
  /// by the caller across points (null: made here for this point).
  static void evaluate_one(const Problem<S>& pb, int K, BatchOptions options, const S& x, BatchOf<S>& out,
                           const detail::WindowTables<S>* tables = nullptr);
  /// The window's coefficients converted into S, once (window_tables.hpp).
  static std::shared_ptr<const detail::WindowTables<S>> window_tables(const Window& window);

  /// BadInput when m is outside 2..30 (1..30 in MLS mode), K > min(2,
  /// smoothness of φ) or p > 12: the core's limits (the scene limits); with
  /// a diffuse order, also when it is outside 0..m, K ≠ 0 or the mode is not MLS.
  static void check_limits(const Problem<S>& pb, int K, int diffuse = -1);

 private:
  /// The points of `x` with needs_engine set, again in Wider<S> (hardware
  /// floats with error_bound; see BatchOf).
  void widen(std::span<const S> x, BatchOf<S>& out) const;

  const Problem<S>& pb_;
  int K_, stride_;
  BatchOptions options_;
  S allowed_;
  std::shared_ptr<const detail::WideTwin<S>> wide_;
  std::shared_ptr<const detail::WindowTables<S>> tables_;
};

// Instantiated in batch_evaluator.cpp (double, long double, float128) and batch_twins.cpp.
extern template class BatchEvaluatorOf<double>;
extern template class BatchEvaluatorOf<long double>;
extern template class BatchEvaluatorOf<Quad>;
extern template class BatchEvaluatorOf<Mpfr>;
extern template class BatchEvaluatorOf<Rational>;

using Batch = BatchOf<double>;
using BatchEvaluator = BatchEvaluatorOf<double>;

}  // namespace enrich::core
