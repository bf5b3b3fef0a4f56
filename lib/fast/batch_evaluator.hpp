// A batched double path for the particle shape functions N_j^ρ(x) and their
// derivatives (3.24), for users who sweep many points: the same mathematics
// as evaluate() in enrichment.hpp — M^(k) by Lemma 3.2, T^(k) with T_r = 0
// for r ≤ p (Lemma 3.4) and the product form of S_{r,0} (remainder_product.hpp),
// α^(k) by the recursion in the proof of Lemma 3.6 — but
//   * many points per call, in fixed-size storage chosen per m at compile
//     time (m ≤ 12, K ≤ 2): no heap allocation per point;
//   * the neighbour range I_x^ρ and the element of x are advanced from the
//     previous point when the points ascend (binary search otherwise), with
//     the same predicates as Particles::neighbours and FeMesh::element_of, so
//     the sets are those evaluate() uses;
//   * only N_j^ρ(k) is returned (no running-error companions);
//   * M^(0) is factored by an unpivoted LDLᵀ (it is symmetric positive
//     definite when regular, Remark 2.3), partial-pivoting LU if a pivot is
//     not positive.
// The results agree with evaluate() within the per-value round-off allowances
// of lib/golden/allowance.hpp (tests/test_fast_batch.cpp); evaluate() itself is
// untouched and stays the reference.
#pragma once

#include "problem.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace enrich::fast {

inline constexpr int max_consistency = 12;  ///< m ≤ 12 (compile-time kernels for m + 1 = 2..13)
inline constexpr int max_derivative = 2;    ///< K ≤ 2 (the splines are C²)
inline constexpr int max_fe_order = 12;     ///< p ≤ 12 (SceneLimits::max_order)

/// The output of a batch: for point q, N_j^ρ(k) for j = first[q] + i,
/// i < count[q], at N[(q · stride + i) · (K + 1) + k].
struct Batch {
  int K = 0, stride = 0;
  std::vector<int> first, count;
  std::vector<double> N;
  double shape(std::size_t q, int i, int k) const {
    return N[(q * static_cast<std::size_t>(stride) + static_cast<std::size_t>(i)) *
                 static_cast<std::size_t>(K + 1) + static_cast<std::size_t>(k)];
  }
};

class BatchEvaluator {
 public:
  /// Throws BadInput when m > 12 or K > min(2, smoothness of φ).
  BatchEvaluator(const Problem<double>& pb, int K);

  /// The most particles any point can have in I_x^ρ (the batch stride).
  int max_neighbours() const { return stride_; }
  int K() const { return K_; }

  /// Evaluates every x (best ascending: the searches are then shared) into
  /// `out`, resized only when it is too small. `threads` > 1 splits the batch
  /// into contiguous chunks, one std::thread each. Throws SingularGram where
  /// M(x) is singular.
  void evaluate(std::span<const double> x, Batch& out, int threads = 1) const;

  /// The chunk [begin, end) of `x` into `out` (already sized), on this thread.
  void evaluate_range(const double* x, std::size_t begin, std::size_t end, Batch& out) const;

 private:
  const Problem<double>& pb_;
  int K_, stride_;
};

}  // namespace enrich::fast
