// C^M = sup_x ‖M⁻¹(x)‖∞ (Corollary 3.1) over the whole domain, enclosed.
//
// On a piece between breakpoints M⁻¹ = adj(M)/det M with polynomial entries
// (prove_scene.hpp), so ‖M⁻¹(x)‖∞ = max_a Σ_b |adj_ab(x)| / |det M(x)|.
// Branch and bound over every piece at once, in the piece's coordinate
// s ∈ [−1, 1]: a box's lower bound is the value at its centre (Arb, tight),
// its upper bound the mean-value form |p(c)| + r sup_box |p′| for every
// numerator and |det(c)| − r sup_box |det′| for the denominator. The box
// with the largest upper bound is halved until that bound is within the
// relative width asked of the best lower bound.
#pragma once

#include "arith/numeric_types.hpp"
#include "prove/exact_poly.hpp"

#include <vector>

namespace enrich::prove {

/// One piece [lo, lo + w·U] of the chart of prove_scene.cpp, with adj(M)
/// (row-major, (m + 1)² entries) and det M as polynomials in its u ∈ [0, U].
struct InversePiece {
  Rational lo, w, U;
  std::vector<Poly> adj;
  Poly det;
};

struct InverseNormSup {
  Rational lo, hi;   ///< lo ≤ C^M ≤ hi
  Rational argmax;   ///< an exact point where ‖M⁻¹‖∞ ≥ lo
  long boxes = 0;    ///< boxes evaluated
  bool converged = false;  ///< (hi − lo) ≤ relative_width · hi within the box budget
};

InverseNormSup sup_inverse_norm(const std::vector<InversePiece>& pieces, int m1, double relative_width = 1e-6,
                                long max_boxes = 400000);

}  // namespace enrich::prove
