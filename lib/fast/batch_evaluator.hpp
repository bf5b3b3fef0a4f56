// A batched path for the particle shape functions N_j^ρ(x) and their
// derivatives (3.24), for users who sweep many points, in every scalar the
// engine has: double for speed, Mpfr and Rational for a fast twin. The same
// mathematics as evaluate() in enrichment.hpp — M^(k) by Lemma 3.2, T^(k) with
// T_r = 0 for r ≤ p (Lemma 3.4) and the product form of S_{r,0}
// (remainder_product.hpp), α^(k) by the recursion in the proof of Lemma 3.6 —
// but
//   * M^(k) are Hankel matrices in 1D with the scaled basis, so a point
//     accumulates 2m + 1 window moments per derivative instead of (m+1)²
//     entries (batch_kernel.hpp gives the formulas);
//   * many points per call, with one work space per chunk and in-place
//     arithmetic (inplace.hpp): no heap allocation per point, and none per
//     operation for MPFR and GMP; compile-time sizes for double, m = 2, 3, 4;
//   * the neighbour range I_x^ρ and the element of x are advanced from the
//     previous point when the points ascend (binary search otherwise), with
//     the same predicates as Particles::neighbours and FeMesh::element_of, so
//     the sets are those evaluate() uses;
//   * only N_j^ρ(k) is returned (no running-error companions);
//   * M^(0) is factored by an unpivoted LDLᵀ (it is symmetric positive
//     definite when regular, Remark 2.3), partial-pivoting LU if a pivot is
//     not positive.
// In double and MPFR the results agree with evaluate() within the per-value
// round-off allowances of lib/golden/allowance.hpp; in rationals they are
// equal (tests/test_fast_batch.cpp). evaluate() is untouched and stays the
// reference.
#pragma once

#include "numeric_types.hpp"
#include "problem.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace enrich::fast {

inline constexpr int max_consistency = 12;  ///< m ≤ 12
inline constexpr int max_derivative = 2;    ///< K ≤ 2 (the splines are C²)
inline constexpr int max_fe_order = 12;     ///< p ≤ 12 (SceneLimits::max_order)

/// The output of a batch: for point q, N_j^ρ(k) for j = first[q] + i,
/// i < count[q], at N[(q · stride + i) · (K + 1) + k]; pivoted[q] = 1 where
/// the unpivoted LDLᵀ met a pivot that was not positive and partial-pivoting
/// LU solved instead (round-off on a nearly singular M(x); never in rationals).
template <class S>
struct BatchOf {
  int K = 0, stride = 0;
  std::vector<int> first, count;
  std::vector<unsigned char> pivoted;
  std::vector<S> N;
  const S& shape(std::size_t q, int i, int k) const {
    return N[(q * static_cast<std::size_t>(stride) + static_cast<std::size_t>(i)) *
                 static_cast<std::size_t>(K + 1) + static_cast<std::size_t>(k)];
  }
};

template <class S>
class BatchEvaluatorOf {
 public:
  /// Throws BadInput when m is outside 2..12, K > min(2, smoothness of φ) or p > 12.
  BatchEvaluatorOf(const Problem<S>& pb, int K);

  /// The most particles any point can have in I_x^ρ (the batch stride).
  int max_neighbours() const { return stride_; }
  int K() const { return K_; }

  /// Evaluates every x (best ascending: the searches are then shared) into
  /// `out`, resized only when it is too small. `threads` > 1 splits the batch
  /// into contiguous chunks, one std::thread each (an MPFR batch runs at the
  /// precision of the calling thread's MpfrPrecisionScope in every chunk).
  /// Throws SingularGram where M(x) is singular.
  void evaluate(std::span<const S> x, BatchOf<S>& out, int threads = 1) const;

  /// The chunk [begin, end) of `x` into `out` (already sized), on this thread.
  void evaluate_range(const S* x, std::size_t begin, std::size_t end, BatchOf<S>& out) const;

 private:
  const Problem<S>& pb_;
  int K_, stride_;
};

// Instantiated in batch_evaluator.cpp (double) and batch_twins.cpp.
extern template class BatchEvaluatorOf<double>;
extern template class BatchEvaluatorOf<Mpfr>;
extern template class BatchEvaluatorOf<Rational>;

using Batch = BatchOf<double>;
using BatchEvaluator = BatchEvaluatorOf<double>;

}  // namespace enrich::fast
