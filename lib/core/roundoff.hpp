// Round-off allowances for the floating engines.
//
// A floating identity "holds" at a point when |residual| ≤ c·ε·A, where ε is
// the scalar's machine epsilon (2u, u the unit round-off), A is the sum of the
// absolute values of every term that enters the computed quantity (the
// running-error companions carried beside each value: LagrangeValues::bound,
// PointEvaluation::T_bound and N_bound, FeMomentSums::bound), and c counts the
// roundings on the longest chain of operations that produce one term plus the
// length of the sums. This is the first-order form of the classical bound
// |fl(Σ t) − Σ t| ≤ γ_c Σ|t|, γ_c = c u / (1 − c u) (Higham, Accuracy and
// Stability of Numerical Algorithms, §3.1); writing c·ε = 2c·u leaves a
// factor two for the second-order terms. In the exact engine ε = 0, so every
// allowance is exactly 0 and an identity holds only with a zero residual.
#pragma once

#include "model/basis_kind.hpp"

namespace enrich::roundoff {

/// d^k N_i^h by lagrange(): p factors, two operations each on the running
/// derivatives, x − ξ_n one more, and the division by w (itself p products
/// of differences): 4p + 2.
constexpr int lagrange(int p) { return 4 * p + 2; }

/// S_{r,k} = Σ_i (x − x_i)^r N_i^(k): one difference, r products, one
/// product with N_i^(k), and a sum of p + 1 terms.
constexpr int moment_sum(int p, int r) { return lagrange(p) + 1 + r + 1 + (p + 1); }

/// d^k t_r from the S sums (lemmas.hpp): ρ^r (r products), the division, a
/// product with an exact integer and a sum of at most K + 1 terms.
constexpr int t_from_sums(int p, int r, int K) { return moment_sum(p, r) + r + 1 + 1 + (K + 1); }

/// T^(k) in product form (right_hand_side.hpp), the longest chain of one
/// term: y_i = x_i − x (1); ω^(s) over p + 1 factors, a product, a scaling
/// and a sum each (3(p + 1) + 1 with u_i = x − x_i); h_d over p + 1 values,
/// a product and a sum per level and value (2(d + p + 1) ≤ 2m); ω·h and the
/// integer factor (2); the sum over t (K + 1); ρ^r and the division (m + 1).
/// The global basis has no ρ but absorbs x K + 1 more times into h
/// (3p + 2m + 3K + 9); the Legendre basis adds its coefficients (2m + 2,
/// Bonnet's recursion and a division), a product and a sum of m + 1 terms.
constexpr int rhs(int p, int m, int K, Basis basis = Basis::scaled) {
  switch (basis) {
    case Basis::global: return 3 * p + 2 * m + 3 * K + 9;
    case Basis::legendre: return 3 * p + 3 * m + K + 9 + 3 * m + 4;
    case Basis::scaled: break;
  }
  return 3 * p + 3 * m + K + 9;
}

/// The consistency sums of Lemma 3.1. Through (2.4), Σ_j (x_j − x)^r N_j^ρ(k)
/// reproduces the rows of M α^(k) (and of the Leibniz terms M^(k−s) α^(s)),
/// so its residual is the backward error of the LU solves for α — 3(m+1)
/// roundings in the factorisation and substitutions — on top of forming M
/// (n particle terms of P φ products: m + K + 4), T (rhs), the dot products
/// with G_j (m + 1), the sum over s (K + 1), the power (x_j − x)^r (r + 1),
/// and the final sum over n + p + 1 functions. `n` is card I_x^ρ.
constexpr int consistency(int p, int m, int K, int n, int r) {
  return rhs(p, m, K) + 3 * (m + 1) + (m + K + 4) + n + (m + 1) + (K + 1) + (r + 1) + (n + p + 1);
}

/// N_j^ρ(x_k) at an FE node: T(x_k) = 0 in exact arithmetic, so the computed
/// value is the propagated error of T, bounded by
/// φ |P(z_j)|ᵀ |M⁻¹| (c_T ε T_bound) with c_T = rhs(); the LU and the dot
/// product add 4(m + 1).
constexpr int hierarchy(int p, int m) { return rhs(p, m, 0) + 4 * (m + 1); }

/// A bound B = μ h^(r−k) (or λ h^(r−k)/ρ^r) evaluated in floating point:
/// at most 2r + 2 roundings.
constexpr int bound_value(int r) { return 2 * r + 2; }

/// Identity (3.9) in floating point: term_k = r!/(r−k)! takes k products,
/// each later term two more operations (at most 2r + k in all) and the sum
/// of r − k + 1 terms: 3r + 4 covers both.
constexpr int identity39(int r) { return 3 * r + 4; }

}  // namespace enrich::roundoff
