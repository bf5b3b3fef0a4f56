// Conditioning of the Gram matrix M(x) of (2.8) at one point, in the
// reference arithmetic R (exact rationals, or MPFR at 256 bits for the
// Gaussian window): card I_x^ρ, the rank of M and, where it is short, the
// reason per Remark 2.3; ‖M⁻¹‖∞ (the C^M of Corollary 3.1), κ₁ and κ∞,
// and κ₂ from singular values in MPFR.
#pragma once

#include "arith/scalar.hpp"
#include "model/basis_values.hpp"
#include "model/problem.hpp"

#include <optional>
#include <string>

namespace enrich::audit {

struct GramFigures {
  int card = 0;      ///< card I_x^ρ = #{j : |x − x_j| ≤ ρ}
  int positive = 0;  ///< #{j : φ((x − x_j)/ρ) > 0}
  int rank = 0;      ///< rank of M(x): exact (rationals), or by Remark 2.3 in 1D (MPFR)
  int size = 0;      ///< m + 1
  std::string singular_reason;  ///< empty when M(x) is regular
  std::optional<Rational> inv_norm_inf, kappa_1, kappa_inf;  ///< regular points only
  std::optional<double> kappa_2;
  bool regular() const { return rank == size; }
};

/// M(x) = Σ_j b_j b_jᵀ φ(z_j) in `basis` (b_j of basis_values.hpp).
template <class R>
Matrix<R> gram_matrix(const Problem<R>& pb, const R& x, Basis basis, int* card, int* positive) {
  const auto [first, last] = pb.particles.neighbours(x);
  Matrix<R> M = Matrix<R>::Zero(pb.m + 1, pb.m + 1);
  *card = last - first;
  *positive = 0;
  for (int j = first; j < last; ++j) {
    const R& xj = pb.particles.position(j);
    R phi;
    pb.window.derivatives(R((x - xj) / pb.particles.dilation(j)), 0, &phi);
    if (!(phi > R(0))) continue;
    ++*positive;
    const Vector<R> b = basis_at(basis, xj, x, pb.particles.rho(), pb.m, 0).col(0);
    M += phi * b * b.transpose();
  }
  return M;
}

/// The figures at x. Defined for R = Rational and R = Mpfr (gram_figures.cpp).
template <class R>
GramFigures gram_figures(const Problem<R>& pb, const R& x, Basis basis);

}  // namespace enrich::audit
