// One point's work in the batch kernel (batch_kernel.hpp), for any scalar:
// the work space, the unpivoted LDLᵀ of M^(0) and its solves, and T^(k).
#pragma once

#include "fast/inplace.hpp"
#include "fast/kernel_common.hpp"
#include "problem.hpp"

#include <algorithm>
#include <vector>

namespace enrich::fast::detail {

/// One chunk's work space: every S the kernel writes, created once.
template <class S>
struct Work {
  Work(int stride, int K)
      : z(static_cast<std::size_t>(stride)), phi(static_cast<std::size_t>(stride) * (K + 1)) {}
  std::vector<S> z, phi;                            // z_j, φ^(i)(z_j) per neighbour
  S power[moments], nu[max_derivative + 1][moments];  // powers (scratch); ν_(i,n)
  S hankel[max_derivative + 1][moments];            // M^(k)_ab = hankel[k][a + b], k ≥ 1
  S F[capacity][capacity];                          // LDLᵀ of M^(0), lower triangle
  S ldl_w[capacity], inv_d[capacity];
  S T[max_derivative + 1][capacity], alpha[max_derivative + 1][capacity];
  S T_bound[max_derivative + 1][capacity], h_abs[capacity];  // Σ|terms| of T^(k); h_d(|y|)
  S q[max_derivative + 1][max_derivative + 1];      // q_s^(t)(z_j)
  S lagrange[max_fe_order + 1][max_derivative + 1];  // d^k N_l^h/dx^k (T, k ≥ 1)
  S h[capacity], rho_pow[max_derivative + 1], coef[max_derivative + 1][max_derivative + 1];
  // Integer factors as scalars, built once: C(k,t) (n)_t of the Hankel
  // sequences, C(k,t), and the derivative coefficients β_(s,t) of q_s^(t).
  S hankel_coef[max_derivative + 1][max_derivative + 1][moments], binomial[max_derivative + 1][max_derivative + 1];
  S beta[max_derivative + 1][max_derivative + 1][capacity];
  S r, t, u, v, w;
  InPlace<S> ops;
};

/// In-place LDLᵀ of F (lower triangle; unit L below the diagonal, D on it),
/// without pivoting, keeping 1/D in W.inv_d. False on a pivot that is not
/// positive. Sizes are compile-time for M1 > 0.
template <class S, int M1>
[[gnu::always_inline]] inline bool ldlt_in_place(Work<S>& W, int m1_run) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  auto& F = W.F;
  for (int j = 0; j < m1; ++j) {
    S& d = F[j][j];
    for (int k = 0; k < j; ++k) {
      InPlace<S>::mul(W.ldl_w[k], F[j][k], F[k][k]);  // L(j,k) D(k)
      W.ops.mul_sub(d, F[j][k], W.ldl_w[k]);
    }
    if (!(d > 0)) return false;
    W.inv_d[j] = 1;
    InPlace<S>::div(W.inv_d[j], W.inv_d[j], d);
    for (int i = j + 1; i < m1; ++i) {
      S& v = F[i][j];
      for (int k = 0; k < j; ++k) W.ops.mul_sub(v, F[i][k], W.ldl_w[k]);
      InPlace<S>::mul(v, v, W.inv_d[j]);
    }
  }
  return true;
}

/// Solves L D Lᵀ y = b in place for the factor of ldlt_in_place.
template <class S, int M1>
[[gnu::always_inline]] inline void ldlt_solve(Work<S>& W, int m1_run, S* b) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  const auto& F = W.F;
  for (int i = 1; i < m1; ++i)
    for (int k = 0; k < i; ++k) W.ops.mul_sub(b[i], F[i][k], b[k]);
  for (int i = 0; i < m1; ++i) InPlace<S>::mul(b[i], b[i], W.inv_d[i]);
  for (int i = m1 - 2; i >= 0; --i)
    for (int k = i + 1; k < m1; ++k) W.ops.mul_sub(b[i], F[k][i], b[k]);
}

/// T^(k)(x), k = 0..KK, on element e (see the file comment); with Bound
/// (hardware floats) also W.T_bound, the sum of the absolute values of the
/// terms each entry is formed from (evaluate()'s T_bound; 0 where T_r = 0
/// exactly, r ≤ p).
template <class S, int KK, bool Bound = false>
[[gnu::always_inline]] inline void remainder_terms(const Problem<S>& pb, const S& x, int e, int m1, Work<S>& W) {
  using std::abs;
  const int m = m1 - 1, p = pb.p();
  const int first_node = pb.mesh.first_node(e);
  for (int k = 0; k <= KK; ++k)
    for (int r = 0; r < m1; ++r) {
      W.T[k][r] = 0;
      if constexpr (Bound) W.T_bound[k][r] = 0;
    }
  if constexpr (KK >= 1) {
    // d^k N_l^h/dx^k at x by the product rule over (x − ξ_n)/(ξ_l − ξ_n).
    for (int l = 0; l <= p; ++l) {
      S* D = W.lagrange[l];
      D[0] = 1;
      for (int k = 1; k <= KK; ++k) D[k] = 0;
      W.w = 1;
      for (int n = 0; n <= p; ++n) {
        if (n == l) continue;
        InPlace<S>::sub(W.u, x, pb.mesh.node(first_node + n));
        for (int k = KK; k >= 1; --k) {
          InPlace<S>::mul(D[k], D[k], W.u);
          W.v = D[k - 1];
          scale(W.v, k);
          D[k] += W.v;
        }
        InPlace<S>::mul(D[0], D[0], W.u);
        InPlace<S>::sub(W.v, pb.mesh.node(first_node + l), pb.mesh.node(first_node + n));
        InPlace<S>::mul(W.w, W.w, W.v);
      }
      for (int k = 0; k <= KK; ++k) InPlace<S>::div(D[k], D[k], W.w);
    }
    // T^(k) = −Σ_i Σ_t C(k,t) ρ^(−t) d^(k−t)N_i^h · P^(t)(z_i), z_i = (x − ξ_i)/ρ.
    for (int i = 0; i <= p; ++i) {
      InPlace<S>::sub(W.u, x, pb.mesh.node(first_node + i));
      InPlace<S>::div(W.u, W.u, pb.particles.rho());
      W.power[0] = 1;
      for (int n = 1; n < m1; ++n) InPlace<S>::mul(W.power[n], W.power[n - 1], W.u);
      for (int k = 1; k <= KK; ++k)
        for (int t = 0; t <= k; ++t) {
          InPlace<S>::div(W.v, W.lagrange[i][k - t], W.rho_pow[t]);
          scale(W.v, binom(k, t));
          for (int n = std::max(t, std::min(p, m) + 1); n < m1; ++n) {
            InPlace<S>::mul(W.w, W.v, W.power[n - t]);
            scale(W.w, falling(n, t));
            W.T[k][n] -= W.w;
            if constexpr (Bound) W.T_bound[k][n] += abs(W.w);
          }
        }
    }
  }
  // T_r^(0) = −ρ^(−r) S_(r,0) for r > p, S_(r,0) = (−1)^(r+1) ω h_(r−p−1).
  const int dmax = m - p - 1;
  W.v = 1;  // ω = Π (x − ξ_i)
  for (int d = 0; d <= std::max(dmax, 0); ++d) W.h[d] = d == 0 ? 1 : 0;
  if constexpr (Bound)
    for (int d = 0; d <= std::max(dmax, 0); ++d) W.h_abs[d] = d == 0 ? 1 : 0;
  for (int i = 0; i <= p; ++i) {
    InPlace<S>::sub(W.u, pb.mesh.node(first_node + i), x);  // y_i = ξ_i − x
    InPlace<S>::mul(W.v, W.v, W.u);
    InPlace<S>::neg(W.v);
    for (int d = 1; d <= dmax; ++d) W.ops.mul_add(W.h[d], W.u, W.h[d - 1]);
    if constexpr (Bound)
      for (int d = 1; d <= dmax; ++d) W.h_abs[d] += abs(W.u) * W.h_abs[d - 1];
  }
  W.w = 1;  // ρ^r
  for (int r = 1; r <= m; ++r) {
    InPlace<S>::mul(W.w, W.w, pb.particles.rho());
    if (r <= p) continue;
    InPlace<S>::mul(W.u, W.v, W.h[r - p - 1]);
    InPlace<S>::div(W.T[0][r], W.u, W.w);
    if (r % 2 == 1) InPlace<S>::neg(W.T[0][r]);
    if constexpr (Bound) W.T_bound[0][r] = abs(W.v) * W.h_abs[r - p - 1] / W.w;  // |ω| h(|y|) / ρ^r
  }
}

}  // namespace enrich::fast::detail
