// The particle shape functions of the enrichment, evaluated at one point x:
//   M(x) and its derivatives        (2.8), Lemma 3.2,
//   T(x) = P(0) − Σ_i P(z_i) N_i^h  (2.7), (3.21),
//   α(x) = M⁻¹ T and its derivatives by the recursion in the proof of Lemma 3.6,
//   N_j^ρ(x) and its derivatives    (2.4), (3.24),
// with z = (x − x_j)/ρ exactly as in the paper, so dz/dx = 1/ρ.
#pragma once

#include "lagrange.hpp"
#include "polynomial_basis.hpp"
#include "problem.hpp"
#include "remainder_product.hpp"

#include <Eigen/LU>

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
};

/// Evaluates every object of Section 2 at x ∈ [a, b] for derivative orders
/// 0..K (K ≤ min(p, smoothness of φ), checked by the scene reader).
/// `x_text` names the point in the error raised when M(x) is singular.
template <class S>
PointEvaluation<S> evaluate(const Problem<S>& pb, const S& x, int K, const std::string& x_text) {
  using std::abs;
  const int m = pb.m;
  const S& rho = pb.particles.rho();
  PointEvaluation<S> ev{x, K, lagrange(pb.mesh, pb.mesh.element_of(x), x, K), {}, {}, {}, {}, 0,
                        {}, {}, 0};

  std::vector<S> rho_pow(K + 1);  // ρ^k
  rho_pow[0] = S(1);
  for (int k = 1; k <= K; ++k) rho_pow[k] = rho_pow[k - 1] * rho;

  // Per neighbour j: G_j^(s) = d^s[P(z) φ(z)]/dz^s at z_j (Leibniz), the
  // factor of (3.24), and the z-derivatives of P.
  const auto [first, last] = pb.particles.neighbours(x);
  const int n = last - first;
  ev.first_particle = first;
  std::vector<Matrix<S>> G(n), P(n);
  std::vector<S> phi(K + 1);
  for (int j = 0; j < n; ++j) {
    const S z = (x - pb.particles.position(first + j)) / rho;
    pb.window.derivatives(z, K, phi.data());
    if (phi[0] > S(0)) ++ev.positive_window;
    P[j] = monomial_derivatives(z, m, K);
    G[j] = Matrix<S>::Zero(m + 1, K + 1);
    for (int s = 0; s <= K; ++s)
      for (int t = 0; t <= s; ++t) G[j].col(s) += binomial<S>(s, t) * phi[s - t] * P[j].col(t);
  }
  if (ev.positive_window < m + 1) throw SingularGram(x_text, n, ev.positive_window, m + 1);

  // M^(k) = ρ^(−k) Σ_j d^k/dz^k [P Pᵀ φ] = ρ^(−k) Σ_j Σ_t C(k,t) P^(t) (G^(k−t))ᵀ  (Lemma 3.2).
  ev.gram.assign(K + 1, Matrix<S>::Zero(m + 1, m + 1));
  for (int k = 0; k <= K; ++k) {
    for (int j = 0; j < n; ++j)
      for (int t = 0; t <= k; ++t)
        ev.gram[k] += binomial<S>(k, t) * P[j].col(t) * G[j].col(k - t).transpose();
    ev.gram[k] /= rho_pow[k];
  }

  // T^(k) = δ_k0 P(0) − Σ_i Σ_t C(k,t) ρ^(−t) P^(t)(z_i) d^(k−t)N_i^h/dx^(k−t), z_i = (x − x_i)/ρ.
  ev.T.assign(K + 1, Vector<S>::Zero(m + 1));
  ev.T_bound.assign(K + 1, Vector<S>::Zero(m + 1));
  ev.T[0](0) = S(1);
  ev.T_bound[0](0) = S(1);
  for (int i = 0; i < ev.fe.d.rows(); ++i) {
    const S zi = (x - pb.mesh.node(ev.fe.first_node + i)) / rho;
    const Matrix<S> Pi = monomial_derivatives(zi, m, K);
    for (int k = 0; k <= K; ++k)
      for (int t = 0; t <= k; ++t) {
        const S c = binomial<S>(k, t) / rho_pow[t];
        ev.T[k] -= (c * ev.fe.d(i, k - t)) * Pi.col(t);
        ev.T_bound[k] += (c * ev.fe.bound(i, k - t)) * Pi.col(t).cwiseAbs();
      }
  }
  // Exact structure, used in every scalar: T_r^(k) = 0 for r ≤ p (Lemma 3.4,
  // (3.14)), and for k = 0, r > p, T_r = −ρ^(−r) S_{r,0} in product form
  // (remainder_product.hpp), accurate to a few ε relative even where x is
  // next to an FE node and the sum above cancels.
  for (int k = 0; k <= K; ++k) ev.T[k].head(std::min(pb.p(), m) + 1).setZero();
  {
    const auto [S0, S0_bound] = remainder_sums(pb.mesh, ev.fe.element, x, m);
    S rho_r(1);
    for (int r = 1; r <= m; ++r) {
      rho_r *= rho;
      if (r <= pb.p()) continue;
      ev.T[0](r) = -S0[r] / rho_r;
      ev.T_bound[0](r) = S0_bound[r] / rho_r;
    }
  }

  // α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)]  (proof of Lemma 3.6).
  // One LU factorisation serves every k; partial pivoting is exact in rationals.
  const Eigen::PartialPivLU<Matrix<S>> lu(ev.gram[0]);
  ev.alpha.resize(K + 1);
  for (int k = 0; k <= K; ++k) {
    Vector<S> rhs = ev.T[k];
    for (int s = 0; s < k; ++s) rhs -= binomial<S>(k, s) * (ev.gram[k - s] * ev.alpha[s]);
    ev.alpha[k] = lu.solve(rhs);
  }

  // d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) α^(s)ᵀ G_j^(k−s)  (3.24).
  ev.N = Matrix<S>::Zero(n, K + 1);
  ev.N_bound = Matrix<S>::Zero(n, K + 1);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k <= K; ++k)
      for (int s = 0; s <= k; ++s) {
        const S c = binomial<S>(k, s) / rho_pow[k - s];
        ev.N(j, k) += c * ev.alpha[s].dot(G[j].col(k - s));
        ev.N_bound(j, k) += c * ev.alpha[s].cwiseAbs().dot(G[j].col(k - s).cwiseAbs());
      }
  return ev;
}

}  // namespace enrich
