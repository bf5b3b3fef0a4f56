// Per-value forward-error allowances of a point-cloud evaluation
// (core/cloud_evaluator.hpp) in a floating engine, for `golden check` and
// `golden compare` of the d-dimensional golden files: an upper bound on
// |computed − exact| for M(x), every ∂^s N_j and every GMLS coefficient
// c_j^(s), from the conditioning at the point. The same convention as the 1D
// allowances (allowance.hpp): an allowance is c·ε·A with A the magnitude of
// the value (the computation on absolute values) and c the number of
// roundings on its longest chain; ε = 2u leaves a factor two over the
// first-order bound for the second-order terms.
//
// Inputs. z_i = (x_i − x_j,i)/ρ is computed with a relative error of 2
// roundings, s = ‖z‖² with d + 4, r = √s with d + 5. A window piece is a
// polynomial evaluated by Horner in its variable t (r, 1 − r, s or 1 − s,
// model/window.hpp, model/cloud_window.hpp), so the computed φ^(k) is within
// c_w ε of Φ_k = |φ|^(k)(t) + τ |φ|^(k+1)(t): |φ|^(k) the Horner sum with
// absolute coefficients (golden/window_magnitude.hpp) and τ the absolute
// size of t's input error over ε (r for a piece in r or 1 − r, s for one in
// s or 1 − s, |z_i| for a tensor factor). The term τ|φ|^(k+1) matters where t
// cancels, at the edge of the support. The slots' formulas (2ψ′z_i,
// φ′z_i/r) carry these magnitudes through with their own roundings; a
// tensor product's magnitude is Σ_i Φ_i Π_(k≠i) |f_k|, one factor's error at a time. Each monomial of P_j is a product of at most m factors z_i:
// 3m roundings.
//
// Assembly. M^(s) = Σ_j ∂^s w_j P_j P_jᵀ, two products and a sum of n terms:
// |δM^(s)| ≤ c_M ε A^(s), A^(s) = Σ_j Ω_j^(s) |P_j||P_j|ᵀ (Ω the window
// magnitudes), c_M = c_w + 6m + n + 2.
//
// Solve. The LU with partial pivoting gives (M̂ + ΔM) α̂ = r̂ with |ΔM| ≤
// γ(3L) Pᵀ|L̂||Û| (Higham, Thm 9.4), and r̂^(s) = T^(s) − Σ_(u,t) M̂^(u) α̂^(t)
// is rounded within γ(L + 4)(|T^(s)| + Σ|M^(u)||α^(t)|). So exactly
//   α̂^(s) − α^(s) = Σ_t A_(s,t) e^(t),   A_(s,s) = M⁻¹,
//   A_(s,t) = −M⁻¹ Σ_((u,t′) of s) M^(u) A_(t′,t),
// with the local errors e^(t) = (c_M ε A^(0) + γ(3L) Pᵀ|L̂||Û|)|α̂^(t)|
// + Σ_(u,t′) c_M ε A^(u)|α̂^(t′)| + γ(L + 4)(|T| + Σ|M^(u)||α̂^(t′)|).
//
// Shape functions. ρ^|s| ∂^s N_j = Σ_((u,t) ∈ {(0,s)} ∪ terms(s)) ∂^u w_j P_jᵀ α^(t):
// the error from α is Σ_t′ |Σ_(u,t) ∂^u w_j P_jᵀ A_(t,t′)| e^(t′), the signs
// kept inside (N_j is far better conditioned than α); the inputs' errors
// (c_w + 3m) ε Σ Ω_j^(u)|P_j|ᵀ|α^(t)|, the dot products and the sum (L + 7) ε
// times the same magnitude; then the division by ρ^|s| (2 roundings).
// The GMLS coefficients c_j^(s) = w_j P_jᵀ β^(s), M β^(s) = T^(s) (T exact):
// |w_j P_jᵀ M⁻¹| (c_M ε A^(0) + γ(3L) Pᵀ|L̂||Û|)|β^(s)| + (c_w + 3m + L + 7) ε Ω_j|P_j|ᵀ|β^(s)|,
// the division by ρ^|s| included.
//
// M⁻¹ is formed in the engine's precision, a relative perturbation O(κ u) of
// it: second order, inside the factor two. A particle that the floating
// support test takes or leaves against the exact one lies within a few ε of
// the support's edge, where a window that is C¹ there weighs O(ε²).
#pragma once

#include "core/cloud_evaluator.hpp"
#include "golden/allowance.hpp"
#include "golden/window_magnitude.hpp"

#include <vector>

namespace enrich::golden {

/// The roundings of one window value and its z-derivatives in d dimensions
/// (the 1D count at order K + 1, the slots' formulas and the d factors).
inline int cloud_window_count(const CloudWindow& w, int d, int K) { return count::window(w.window(), K + 1) + 3 * d + 12; }

/// Ω: the magnitudes of w and its z-derivatives at z, slot by slot (see the
/// header comment); zeros outside the support.
template <class S>
void cloud_window_magnitudes(const CloudWindow& w, const S* z, int d, int K, S* out) {
  using std::abs;
  using std::sqrt;
  for (int q = 0; q < derivative_slots(d, K); ++q) out[q] = S(0);
  if (!w.contains(z, d)) return;
  S mag[4];
  if (w.form() == WindowForm::tensor) {
    // A product of d factors, each within c_w ε Φ of its value: to first
    // order within c_w ε Σ_i Φ_i Π_(k≠i) |f_k| (the product's own d − 1
    // roundings are relative to |w|, which this bounds).
    S f[max_dimension][3], F[max_dimension][3];
    for (int i = 0; i < d; ++i) {
      window_magnitudes(w.window(), z[i], K + 1, mag);
      w.window().derivatives(z[i], K, f[i]);
      for (int o = 0; o <= K; ++o) {
        F[i][o] = mag[o] + S(abs(z[i])) * mag[o + 1];
        f[i][o] = abs(f[i][o]);
      }
    }
    auto product = [&](int i1, int i2) {
      S sum(0);
      for (int i = 0; i < d; ++i) {
        S v(1);
        for (int k = 0; k < d; ++k) {
          const int o = (k == i1 ? 1 : 0) + (k == i2 ? 1 : 0);
          v *= k == i ? F[k][o] : f[k][o];
        }
        sum += v;
      }
      return sum;
    };
    out[0] = product(-1, -1);
    if (K >= 1)
      for (int i = 0; i < d; ++i) out[gradient_slot(i)] = product(i, -1);
    if (K >= 2)
      for (int i = 0; i < d; ++i)
        for (int k = i; k < d; ++k) out[hessian_slot(d, i, k)] = product(i, k);
    return;
  }
  S s(0);
  for (int i = 0; i < d; ++i) s += z[i] * z[i];
  S phi[3] = {S(0), S(0), S(0)};
  if (w.in_squares()) {
    // ψ(s) on its piece, by Horner in t = s or 1 − s with |coefficients|.
    const auto& piece = w.square_piece(s);
    const S t = abs(piece.in_t ? S(S(1) - s) : s);
    const int top = static_cast<int>(piece.c.size()) - 1;
    for (int k = 0; k <= K + 1; ++k) {
      S v(0);
      for (int n = top; n >= k; --n)
        v = v * t + ScalarTraits<S>::from_rational(Rational(abs(piece.c[static_cast<std::size_t>(n)]) * falling(n, k)));
      mag[k] = v;
    }
    for (int k = 0; k <= K; ++k) phi[k] = mag[k] + s * mag[k + 1];
    out[0] = phi[0];
    if (K >= 1)
      for (int i = 0; i < d; ++i) out[gradient_slot(i)] = S(2) * phi[1] * S(abs(z[i]));
    if (K >= 2)
      for (int i = 0; i < d; ++i)
        for (int k = i; k < d; ++k)
          out[hessian_slot(d, i, k)] = S(4) * phi[2] * S(abs(z[i])) * S(abs(z[k])) + (i == k ? S(2) * phi[1] : S(0));
    return;
  }
  const S r = sqrt(s);
  window_magnitudes(w.window(), r, K + 1, mag);
  for (int k = 0; k <= K; ++k) phi[k] = mag[k] + r * mag[k + 1];
  out[0] = phi[0];
  const bool origin = r == S(0);
  if (K >= 1)
    for (int i = 0; i < d; ++i) out[gradient_slot(i)] = origin ? S(0) : S(phi[1] * S(abs(z[i])) / r);
  if (K >= 2)
    for (int i = 0; i < d; ++i)
      for (int k = i; k < d; ++k) {
        if (origin) {
          out[hessian_slot(d, i, k)] = i == k ? phi[2] : S(0);
        } else {
          const S u = abs(S(z[i] * z[k] / s));
          out[hessian_slot(d, i, k)] = phi[2] * u + phi[1] / r * ((i == k ? S(1) : S(0)) + u);
        }
      }
}

/// The allowances and magnitudes of one evaluated point, entrywise.
template <class S>
struct CloudAllowances {
  Bounds<S> gram;     ///< L × L, M^(0) in z-units
  Bounds<S> N;        ///< n × slots, ∂^s N_j in x-units
  Bounds<S> diffuse;  ///< n × slots, c_j^(s) in x-units (orders ≤ m; empty without diffuse)
};

/// The allowances of the evaluator's last point (a floating S; reinit true).
template <class S>
CloudAllowances<S> cloud_allowances(const CloudEvaluator<S>& ev, bool diffuse) {
  using std::abs;
  const Cloud<S>& cloud = ev.cloud();
  const int d = cloud.d, m = cloud.m, L = ev.basis().size(), slots = ev.slots();
  const int n = static_cast<int>(ev.neighbours().size());
  const int K = slot_order(d, slots - 1);
  const S eps = ScalarTraits<S>::epsilon();
  const Matrix<S>& P = ev.basis_values();
  const Matrix<S> Pabs = P.cwiseAbs();

  // Ω_j^(s) from the neighbours' z, and A^(s).
  const int cw = cloud_window_count(cloud.window, d, K);
  const S cM = S(cw + 6 * m + n + 2) * eps;
  Matrix<S> Omega = Matrix<S>::Zero(n, slots);
  std::vector<S> row(static_cast<std::size_t>(slots));
  S z[max_dimension];
  for (int q = 0; q < n; ++q) {
    const S* p = cloud.point(ev.neighbours()[static_cast<std::size_t>(q)]);
    for (int i = 0; i < d; ++i) z[i] = (ev.point()[i] - p[i]) / cloud.rho;
    cloud_window_magnitudes(cloud.window, z, d, K, row.data());
    for (int s = 0; s < slots; ++s) Omega(q, s) = row[static_cast<std::size_t>(s)];
  }
  std::vector<Matrix<S>> A(static_cast<std::size_t>(slots), Matrix<S>::Zero(L, L));
  for (int s = 0; s < slots; ++s)
    for (int q = 0; q < n; ++q) A[static_cast<std::size_t>(s)] += Omega(q, s) * (Pabs.row(q).transpose() * Pabs.row(q));

  CloudAllowances<S> out;
  out.gram = {cM * A[0], A[0]};

  const Matrix<S> Minv = ev.gram_solver().inverse();
  const Matrix<S> E0 = cM * A[0] + S(3 * L) * eps * ev.gram_solver().backward_scale();
  const S c_rhs = S(L + 4) * eps;
  // A_(s,t) and e^(t).
  std::vector<std::vector<Matrix<S>>> Aop(static_cast<std::size_t>(slots),
                                          std::vector<Matrix<S>>(static_cast<std::size_t>(slots), Matrix<S>::Zero(L, L)));
  std::vector<Vector<S>> local(static_cast<std::size_t>(slots)), size(static_cast<std::size_t>(slots));
  for (int s = 0; s < slots; ++s) {
    const auto terms = ev.recursion_terms(s);
    auto& As = Aop[static_cast<std::size_t>(s)];
    As[static_cast<std::size_t>(s)] = Minv;
    for (int t = 0; t < s; ++t) {
      Matrix<S> sum = Matrix<S>::Zero(L, L);
      for (const auto& [u, tp] : terms) sum += ev.gram(u) * Aop[static_cast<std::size_t>(tp)][static_cast<std::size_t>(t)];
      As[static_cast<std::size_t>(t)] = -(Minv * sum);
    }
    const Vector<S> as = ev.alpha(s).cwiseAbs();
    Vector<S> e = E0 * as;
    Vector<S> terms_magnitude = ev.rhs(s).cwiseAbs();
    Vector<S> sz = ev.rhs(s).cwiseAbs() + A[0] * as;
    for (const auto& [u, tp] : terms) {
      const Vector<S> at = ev.alpha(tp).cwiseAbs();
      e += cM * (A[static_cast<std::size_t>(u)] * at);
      terms_magnitude += ev.gram(u).cwiseAbs() * at;
      sz += A[static_cast<std::size_t>(u)] * at;
    }
    local[static_cast<std::size_t>(s)] = e + c_rhs * terms_magnitude;
    // The size the local errors are relative to: a value's scale, where its
    // exact value is 0 (then its ulps are counted at this scale).
    size[static_cast<std::size_t>(s)] = sz;
  }

  const S c_inputs = S(cw + 3 * m) * eps, c_dot = S(L + 7) * eps;
  out.N = {Matrix<S>::Zero(n, slots), Matrix<S>::Zero(n, slots)};
  for (int s = 0; s < slots; ++s) {
    auto terms = ev.recursion_terms(s);
    terms.insert(terms.begin(), {0, s});
    const S scale_x = ev.rho_power(s);
    for (int q = 0; q < n; ++q) {
      S propagated(0), spread(0), direct(0);
      for (int tp = 0; tp <= s; ++tp) {
        Matrix<S> r = Matrix<S>::Zero(1, L);
        for (const auto& [u, t] : terms) r += ev.windows()(q, u) * (P.row(q) * Aop[static_cast<std::size_t>(t)][static_cast<std::size_t>(tp)]);
        propagated += r.cwiseAbs().row(0).dot(local[static_cast<std::size_t>(tp)]);
        spread += r.cwiseAbs().row(0).dot(size[static_cast<std::size_t>(tp)]);
      }
      for (const auto& [u, t] : terms) direct += Omega(q, u) * Pabs.row(q).dot(ev.alpha(t).cwiseAbs());
      out.N.allowance(q, s) = (propagated + (c_inputs + c_dot + S(2) * eps) * direct) / scale_x;
      out.N.scale(q, s) = (direct + spread) / scale_x;
    }
  }
  if (diffuse) {
    out.diffuse = {Matrix<S>::Zero(n, slots), Matrix<S>::Zero(n, slots)};
    for (int s = 0; s < slots; ++s) {
      if (slot_order(d, s) > m) continue;
      const Vector<S> beta = ev.gram_solver().solve(ev.rhs(s));
      const Vector<S> eb = E0 * beta.cwiseAbs();
      const S scale_x = ev.rho_power(s);
      for (int q = 0; q < n; ++q) {
        const Matrix<S> r = ev.windows()(q, 0) * (P.row(q) * Minv);
        const S direct = Omega(q, 0) * Pabs.row(q).dot(beta.cwiseAbs());
        const S allowance = r.cwiseAbs().row(0).dot(eb) + (c_inputs + S(L + 7) * eps) * direct;
        const S magnitude = direct + r.cwiseAbs().row(0).dot(Vector<S>(ev.rhs(s).cwiseAbs() + A[0] * beta.cwiseAbs()));
        out.diffuse.allowance(q, s) = allowance / scale_x;
        out.diffuse.scale(q, s) = magnitude / scale_x;
      }
    }
  }
  return out;
}

}  // namespace enrich::golden
