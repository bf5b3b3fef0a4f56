// Per-value round-off allowances for `enrich golden check` in a floating
// engine: for every value the engine computes at a point (N_i^h, S_{r,k},
// M^(k), T^(k), α^(k), N_j^ρ(k)), an upper bound on |computed − exact| built
// from the conditioning at that point, not one global tolerance.
//
// Convention (as in roundoff.hpp): an allowance is c·ε·A, where A is the
// running-error magnitude of the value (the same recursion on absolute
// values), c counts the roundings on the longest chain that produces one
// term plus the length of its sums, and ε = 2u, so c·ε = 2c·u leaves a factor
// two over the first-order bound γ_c A ≈ c u A (Higham, Accuracy and Stability
// of Numerical Algorithms, §3.1) for the second-order terms and for the
// magnitudes being themselves computed in floating point.
//
// How each quantity is bounded:
//   N_i^h, S_{r,k}         the engine's own companions LagrangeValues::bound,
//                          FeMomentSums::bound with the counts of roundoff.hpp;
//   T^(k)                  the engine's product form (PointEvaluation::T_bound,
//                          roundoff::rhs) plus the direct sum of the definition
//                          (2.7), |T|_def^(k) = Σ_i Σ_t C(k,t) ρ^(−t) |P^(t)(z_i)| |N_i^h|^(k−t)
//                          (count::rhs_definition): another code may evaluate T
//                          either way, and the first carries no error at the
//                          entries r ≤ p that the second rounds;
//   M^(k)                  |M|^(k) = ρ^(−k) Σ_j Σ_t C(k,t) |P^(t)(z_j)| |G|_j^(k−t)ᵀ,
//                          |G|_j^(s) = Σ_t C(s,t) |φ|^(s−t)(z_j) |P^(t)(z_j)|
//                          (Lemma 3.2), |φ| from window_magnitude.hpp;
//   α^(k)                  the computed α̂ solves (M + δM + ΔM) α̂ = r̂, with δM
//                          the error in forming M, ΔM the backward error of the
//                          solve and r̂ the computed right-hand side of the
//                          recursion in the proof of Lemma 3.6, so exactly
//                            α̂ − α = M⁻¹ (r̂ − r − (δM + ΔM) α̂),
//                          so δα^(k) = Σ_{t≤k} A_{k,t} e^(t) with the local errors
//                            e^(t) = |δT^(t)| + Σ_{s<t} C(t,s) |δM^(t−s)| |α̂^(s)|
//                                    + |rounding of r̂^(t)| + (|δM^(0)| + |ΔM|) |α̂^(t)|
//                          and the signed operators A_{k,t} of the recursion
//                          (A_{k,k} = M⁻¹); |δα^(k)| ≤ Σ_t |A_{k,t}| e^(t);
//                          |ΔM| ≤ γ_{3(m+1)} Pᵀ|L̂||Û| for Gaussian elimination with
//                          partial pivoting (Higham, Theorem 9.4). |M⁻¹| is formed
//                          in the engine's precision, which perturbs it relatively
//                          by O(κ(M) u): a second-order effect, inside the factor two.
//                          A more accurate solver (iterative refinement, a better
//                          conditioned basis) only shrinks α̂ − α, so the bound stays
//                          an upper bound for any solver whose backward error is
//                          no worse than GEPP's;
//   N_j^ρ(k)               (3.24): Σ_t |Σ_s C(k,s) ρ^(s−k) G_j^(k−s)ᵀ A_{s,t}| e^(t)
//                          (the signs kept inside: N is much better conditioned
//                          than the α_r it is built from) + Σ_s C(k,s) ρ^(s−k)
//                          |α̂^(s)|ᵀ |δG_j^(k−s)| + the rounding of the dot
//                          products and of the sum over s (ε Σ |α̂|ᵀ|G|: the
//                          engine's dot products cancel, and that is real).
// The κ(M) of the monomial basis enters α and N_j^ρ through M⁻¹: that is
// why their allowances (and errors) are hundreds to thousands of ε on
// well-conditioned scenes while N_i^h is within a few ε.
//
// Each value also gets a `scale`: the magnitude its allowance is proportional
// to. Errors of values whose exact value is 0 are measured in ulps of it.
#pragma once

#include "core/evaluator.hpp"
#include "core/lemmas.hpp"
#include "core/roundoff.hpp"
#include "golden/window_magnitude.hpp"
#include "model/polynomial_basis.hpp"


#include <algorithm>
#include <vector>

namespace enrich::golden {

/// Rounding counts (units of ε, see above) of the quantities not already in roundoff.hpp.
namespace count {
/// P^(t)(z) entries n!/(n−t)! z^(n−t): z = (x − x_j)/ρ has 2 roundings, its
/// n-th power 3n − 1, the falling factorial one more: 3m.
constexpr int basis(int m) { return 3 * m; }
/// φ^(k) by Horner in r = |z| of degree d (counted as at least 4): one
/// rounding in each rational coefficient, two per step (2d), and r's own 2
/// roundings times the degree (2d). The Gaussian: the 17 of its value (u = z/c, u², the exponentials, the
/// difference and the quotient, as a degree-4 Horner sum would cost) and 4 per
/// step of the recursion q_(k+1) = −2a (z q_k + k q_(k−1)).
inline int window(const Window& w, int K) { return w.kind() == WindowKind::gaussian ? 17 + 4 * K : 4 * std::max(w.degree(), 4) + 1; }
/// With per-particle dilations: u_j = (x − x_j)/ρ_j (one more rounding) and
/// the factor (ρ/ρ_j)^k of the z-derivatives (k + 1 more). With a support
/// moving with x (slope b): g = 1 − b z (2), φ′ g (1) and
/// (φ″ g − 2b φ′) g (4): 3K + 1 covers K = 1, 2.
inline int window(const Window& w, int K, bool per_particle, bool moving) {
  return window(w, K) + (per_particle ? K + 2 : 0) + (moving && K > 0 ? 3 * K + 1 : 0);
}
/// G_j^(s) = Σ_t C(s,t) φ^(s−t) P^(t): two products and a sum of K + 1 terms;
/// wc = window(w, K).
constexpr int leibniz(int m, int K, int wc) { return basis(m) + wc + 2 + (K + 1); }
/// M^(k): two products P^(t) G^(k−t) C(k,t), a sum of n (K + 1) terms, ρ^k and the division.
/// The engine forms M from window moments (Hankel, core/batch_kernel.hpp): z^(a+b) with
/// a + b ≤ 2m costs 6m − 1 ≤ 2·basis(m), φ^(i) window(), and the sums and ρ^(−k) no more
/// than the terms counted here, so the same count covers it.
constexpr int gram(int m, int K, int n, int wc) { return basis(m) + leibniz(m, K, wc) + 2 + n * (K + 1) + (K + 1); }
/// T^(k) by the direct sum of (2.7): z_i = (x − x_i)/ρ (2), z^(n−t) (m),
/// C/ρ^t (t + 1 ≤ K + 1), the product with N_i^(k−t) (1) and a sum of
/// (p + 1)(K + 1) terms, on top of N_i^h's own count.
constexpr int rhs_definition(int p, int m, int K) { return roundoff::lagrange(p) + 2 + m + (K + 1) + 1 + (p + 1) * (K + 1); }
/// Gaussian elimination with partial pivoting and the two substitutions: γ_{3(m+1)}.
constexpr int solve(int m) { return 3 * (m + 1); }
/// r^(k) = T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s): a product of m + 1 terms, the
/// binomial, and k ≤ K subtractions.
constexpr int recursion_rhs(int m, int K) { return (m + 1) + 2 + K; }
/// N_j^ρ(k): the dot product α^(s)·G (m + 1), C(k,s)/ρ^(k−s) (K + 1), its
/// product (1) and the sum over s (K + 1).
constexpr int shape_dot(int m, int K) { return (m + 1) + (K + 1) + 1 + (K + 1); }
}  // namespace count

/// An allowance and the magnitude it scales, entrywise for one value array.
template <class S>
struct Bounds {
  Matrix<S> allowance, scale;
};

template <class S>
struct PointAllowances {
  Bounds<S> fe;                  ///< (p + 1) × (K + 1), like LagrangeValues::d
  Bounds<S> sums;                ///< (m + 2) × (K + 1), S_{r,k} for r = 0..m + 1
  std::vector<Bounds<S>> gram;   ///< per k, (m + 1) × (m + 1)
  std::vector<Bounds<S>> T;      ///< per k, (m + 1) × 1
  std::vector<Bounds<S>> alpha;  ///< per k, (m + 1) × 1
  Bounds<S> N;                   ///< card I_x^ρ × (K + 1), like PointEvaluation::N
};

namespace detail {

/// The magnitudes every phase shares: |P^(t)(z_j)| and |G|_j^(s) per
/// neighbour, G_j^(s) itself, and the powers of ρ.
template <class S>
struct Magnitudes {
  std::vector<Matrix<S>> Pabs, Gabs, G;
  std::vector<S> rho_pow;
};

template <class S>
Magnitudes<S> magnitudes(const Problem<S>& pb, const PointEvaluation<S>& ev) {
  using std::abs;
  const int m = pb.m, K = ev.K, n = static_cast<int>(ev.N.rows());
  const S& rho = pb.particles.rho();
  Magnitudes<S> g{std::vector<Matrix<S>>(n), std::vector<Matrix<S>>(n), std::vector<Matrix<S>>(n), std::vector<S>(K + 1, S(1))};
  std::vector<S> phi_abs(K + 1), phi(K + 1);
  for (int j = 0; j < n; ++j) {
    const S d = ev.x - pb.particles.position(ev.first_particle + j), z = d / rho;
    // Per-particle dilations: the window at u = (x − x_j)/ρ_j, its
    // z-derivatives (ρ/ρ_j)^k φ^(k)(u) (phases.hpp, window_values).
    const S& rho_j = pb.particles.dilation(ev.first_particle + j);
    window_magnitudes(pb.window, S(d / rho_j), K, phi_abs.data());
    pb.window.derivatives(S(d / rho_j), K, phi.data());
    if (pb.particles.per_particle()) {
      const S ratio = rho / rho_j;
      S f(1);
      for (int k = 1; k <= K; ++k) {
        f *= ratio;
        phi_abs[k] *= f;
        phi[k] *= f;
      }
    }
    // A support moving with x at slope b (phases.hpp, window_values): φ′ g
    // and (φ″ g − 2b φ′) g with g = 1 − b z; the magnitudes take 1 + |b z|.
    const S& b = pb.particles.support_slope();
    if (K > 0 && b != 0) {
      const S g = 1 - b * z, gabs = 1 + abs(b * z);
      if (K > 1) {
        phi[2] = (phi[2] * g - 2 * b * phi[1]) * g;
        phi_abs[2] = (phi_abs[2] * gabs + 2 * abs(b) * phi_abs[1]) * gabs;
      }
      phi[1] *= g;
      phi_abs[1] *= gabs;
    }
    const Matrix<S> P = monomial_derivatives(z, m, K);
    g.Pabs[j] = P.cwiseAbs();
    g.Gabs[j] = Matrix<S>::Zero(m + 1, K + 1);
    g.G[j] = Matrix<S>::Zero(m + 1, K + 1);
    for (int s = 0; s <= K; ++s)
      for (int t = 0; t <= s; ++t) {
        g.Gabs[j].col(s) += binomial<S>(s, t) * phi_abs[s - t] * g.Pabs[j].col(t);
        g.G[j].col(s) += binomial<S>(s, t) * phi[s - t] * P.col(t);
      }
  }
  for (int k = 1; k <= K; ++k) g.rho_pow[k] = g.rho_pow[k - 1] * rho;
  return g;
}

/// T^(k): the product form's companion and the definition's, |T|_def; returns
/// |T^(k)|, the magnitude the α phase scales by.
template <class S>
std::vector<Vector<S>> rhs_allowances(const Problem<S>& pb, const PointEvaluation<S>& ev, PointAllowances<S>& out) {
  const S eps = ScalarTraits<S>::epsilon();
  const int p = pb.p(), m = pb.m, K = ev.K;
  const S& rho = pb.particles.rho();
  std::vector<Vector<S>> T_magnitude(K + 1);
  for (int k = 0; k <= K; ++k) {
    Vector<S> definition = Vector<S>::Zero(m + 1);
    definition(0) = k == 0 ? S(1) : S(0);  // |P(0)|
    // MLS: T is the basis at the point (or D^k of it, a diffuse operator)
    // and has no FE sum: the definition is T itself.
    if (pb.mls()) definition = ev.T[k].cwiseAbs();
    for (int i = 0; !pb.mls() && i <= p; ++i) {
      const S z = (ev.x - pb.mesh.node(ev.fe.first_node + i)) / rho;
      const Matrix<S> Pi = monomial_derivatives(z, m, k).cwiseAbs();
      S rho_t(1);
      for (int t = 0; t <= k; ++t) {
        definition += (binomial<S>(k, t) / rho_t * ev.fe.bound(i, k - t)) * Pi.col(t);
        rho_t *= rho;
      }
    }
    T_magnitude[k] = ev.T_bound[k] + definition;
    out.T.push_back({S(roundoff::rhs(p, m, K)) * eps * ev.T_bound[k] + S(count::rhs_definition(p, m, K)) * eps * definition,
                     T_magnitude[k]});
  }
  return T_magnitude;
}

/// |M|^(k) from the neighbours' magnitudes (Lemma 3.2) and its allowance;
/// returns |M|^(k).
template <class S>
std::vector<Matrix<S>> gram_allowances(const Problem<S>& pb, const PointEvaluation<S>& ev, const Magnitudes<S>& g,
                                       PointAllowances<S>& out) {
  const S eps = ScalarTraits<S>::epsilon();
  const int m = pb.m, K = ev.K, n = static_cast<int>(ev.N.rows());
  std::vector<Matrix<S>> Mabs(K + 1, Matrix<S>::Zero(m + 1, m + 1));
  for (int k = 0; k <= K; ++k) {
    for (int j = 0; j < n; ++j)
      for (int t = 0; t <= k; ++t) Mabs[k] += binomial<S>(k, t) * g.Pabs[j].col(t) * g.Gabs[j].col(k - t).transpose();
    Mabs[k] /= g.rho_pow[k];
    out.gram.push_back(
        {S(count::gram(m, K, n, count::window(pb.window, K, pb.particles.per_particle(), pb.particles.support_slope() != 0))) * eps * Mabs[k], Mabs[k]});
  }
  return Mabs;
}

/// What the α phase leaves to the N phase: the operators A_{k,t}, the local
/// errors e^(t) and the magnitudes they are proportional to.
template <class S>
struct AlphaPropagation {
  std::vector<std::vector<Matrix<S>>> A;
  std::vector<Vector<S>> local, magnitude;
};

/// α^(k), see the header comment. The local errors e^(t) enter α^(k) through
/// the signed operators A_{k,t}: A_{k,k} = M⁻¹ and, for t < k,
/// A_{k,t} = −M⁻¹ Σ_{t ≤ u < k} C(k,u) M^(k−u) A_{u,t} (the recursion of
/// Lemma 3.6 applied to a perturbation), so |δα^(k)| ≤ Σ_t |A_{k,t}| e^(t).
template <class S>
AlphaPropagation<S> alpha_allowances(const Problem<S>& pb, const PointEvaluation<S>& ev, const GramSolver<S>& solver,
                                     const std::vector<Vector<S>>& T_magnitude, const std::vector<Matrix<S>>& Mabs,
                                     PointAllowances<S>& out) {
  const S eps = ScalarTraits<S>::epsilon();
  const int m = pb.m, K = ev.K;
  const Matrix<S> Minv = solver.inverse();
  const Matrix<S> E0 = S(count::solve(m)) * eps * solver.backward_scale() + out.gram[0].allowance;
  AlphaPropagation<S> a{std::vector<std::vector<Matrix<S>>>(K + 1, std::vector<Matrix<S>>(K + 1)),
                        std::vector<Vector<S>>(K + 1), std::vector<Vector<S>>(K + 1)};
  for (int k = 0; k <= K; ++k) {
    a.A[k][k] = Minv;
    for (int t = 0; t < k; ++t) {
      Matrix<S> sum = Matrix<S>::Zero(m + 1, m + 1);
      for (int u = t; u < k; ++u) sum += binomial<S>(k, u) * (ev.gram[k - u] * a.A[u][t]);
      a.A[k][t] = -(Minv * sum);
    }
    const Vector<S> ak = ev.alpha[k].cwiseAbs();
    a.local[k] = out.T[k].allowance.col(0) + E0 * ak;
    Vector<S> terms = ev.T[k].cwiseAbs();  // magnitude of r^(k), for its own rounding
    a.magnitude[k] = T_magnitude[k] + Mabs[0] * ak;
    for (int s = 0; s < k; ++s) {
      const S c = binomial<S>(k, s);
      const Vector<S> as = ev.alpha[s].cwiseAbs();
      a.local[k] += c * (out.gram[k - s].allowance * as);
      terms += c * (Mabs[k - s] * as);
      a.magnitude[k] += c * (Mabs[k - s] * as);
    }
    a.local[k] += S(count::recursion_rhs(m, K)) * eps * terms;
    Bounds<S> b{Matrix<S>::Zero(m + 1, 1), Matrix<S>::Zero(m + 1, 1)};
    for (int t = 0; t <= k; ++t) {
      b.allowance += a.A[k][t].cwiseAbs() * a.local[t];
      b.scale += a.A[k][t].cwiseAbs() * a.magnitude[t];
    }
    out.alpha.push_back(b);
  }
  return a;
}

/// N_j^ρ(k) by (3.24): Σ_s C(k,s) ρ^(s−k) (α^(s)ᵀ G_j^(k−s)). Its error from
/// α's is the row vector Σ_s C(k,s) ρ^(s−k) G_j^(k−s)ᵀ A_{s,t} applied to
/// e^(t), taken with its signs before the absolute value: N_j^ρ is far better
/// conditioned than the individual α_r (Lemma 3.7's bound is on N, not α).
template <class S>
void shape_allowances(const Problem<S>& pb, const PointEvaluation<S>& ev, const Magnitudes<S>& g,
                      const AlphaPropagation<S>& a, PointAllowances<S>& out) {
  const S eps = ScalarTraits<S>::epsilon();
  const int m = pb.m, K = ev.K, n = static_cast<int>(ev.N.rows());
  out.N = {Matrix<S>::Zero(n, K + 1), Matrix<S>::Zero(n, K + 1)};
  for (int j = 0; j < n; ++j) {
    const Matrix<S> dG = S(count::leibniz(m, K, count::window(pb.window, K, pb.particles.per_particle(), pb.particles.support_slope() != 0))) * eps * g.Gabs[j];
    for (int k = 0; k <= K; ++k) {
      for (int t = 0; t <= k; ++t) {
        Matrix<S> row = Matrix<S>::Zero(1, m + 1);
        for (int s = t; s <= k; ++s)
          row += (binomial<S>(k, s) / g.rho_pow[k - s]) * (g.G[j].col(k - s).transpose() * a.A[s][t]);
        out.N.allowance(j, k) += row.cwiseAbs().row(0).dot(a.local[t]);
        out.N.scale(j, k) += row.cwiseAbs().row(0).dot(a.magnitude[t]);
      }
      for (int s = 0; s <= k; ++s) {
        const S c = binomial<S>(k, s) / g.rho_pow[k - s];
        const Vector<S> as = ev.alpha[s].cwiseAbs();
        const S dot = as.dot(g.Gabs[j].col(k - s));
        out.N.allowance(j, k) += c * (as.dot(dG.col(k - s)) + S(count::shape_dot(m, K)) * eps * dot);
        out.N.scale(j, k) += c * dot;
      }
    }
  }
}

}  // namespace detail

/// The allowances of every value of the point evaluator's last point
/// (update_default | update_inverse: M⁻¹ from its GramSolver).
template <class S>
PointAllowances<S> point_allowances(const Problem<S>& pb, const Evaluator<S>& point) {
  const PointEvaluation<S>& ev = point.values();
  const S eps = ScalarTraits<S>::epsilon();
  const int p = pb.p(), m = pb.m;
  PointAllowances<S> out;
  out.fe = {S(roundoff::lagrange(p)) * eps * ev.fe.bound, ev.fe.bound};
  const auto sums = fe_moment_sums(pb.mesh, ev.fe, ev.x, m + 1);
  out.sums.scale = sums.bound;
  out.sums.allowance = sums.bound;
  for (int r = 0; r <= m + 1; ++r)
    out.sums.allowance.row(r) *= S(roundoff::moment_sum(p, r)) * eps;
  const std::vector<Vector<S>> T_magnitude = detail::rhs_allowances(pb, ev, out);
  const detail::Magnitudes<S> g = detail::magnitudes(pb, ev);
  const std::vector<Matrix<S>> Mabs = detail::gram_allowances(pb, ev, g, out);
  const detail::AlphaPropagation<S> a = detail::alpha_allowances(pb, ev, point.gram_solver(), T_magnitude, Mabs, out);
  detail::shape_allowances(pb, ev, g, a, out);
  return out;
}

}  // namespace enrich::golden
