// One point's work in the batch kernel (batch_kernel.hpp), for any scalar:
// the work space, the unpivoted LDLᵀ of M^(0) and its solves, and T^(k).
#pragma once

#include "fast/inplace.hpp"
#include "fast/kernel_common.hpp"
#include "problem.hpp"
#include "right_hand_side.hpp"

#include <algorithm>
#include <vector>

namespace enrich::fast::detail {

/// One chunk's work space: every S the kernel writes, created once.
template <class S, int Cap = capacity>
struct Work {
  Work(int stride, int K)
      : z(static_cast<std::size_t>(stride)), phi(static_cast<std::size_t>(stride) * (K + 1)) {}
  std::vector<S> z, phi;                            // z_j, φ^(i)(z_j) per neighbour
  static constexpr int moments = 2 * Cap - 1;
  S power[moments], nu[max_derivative + 1][moments];  // powers (scratch); ν_(i,n)
  S hankel[max_derivative + 1][moments];            // M^(k)_ab = hankel[k][a + b], k ≥ 1
  S F[Cap][Cap];                                    // LDLᵀ of M^(0), lower triangle
  S ldl_w[Cap], inv_d[Cap];
  S T[max_derivative + 1][Cap], alpha[max_derivative + 1][Cap];
  S T_bound[max_derivative + 1][Cap];  // Σ|terms| of T^(k)
  S q[max_derivative + 1][max_derivative + 1];      // q_s^(t)(z_j)
  S rho_pow[max_derivative + 1], coef[max_derivative + 1][max_derivative + 1];
  // Integer factors as scalars, built once: C(k,t) (n)_t of the Hankel
  // sequences, C(k,t), and the derivative coefficients β_(s,t) of q_s^(t).
  S hankel_coef[max_derivative + 1][max_derivative + 1][moments], binomial[max_derivative + 1][max_derivative + 1];
  S beta[max_derivative + 1][max_derivative + 1][Cap];
  S r, t, u, v, w;
  InPlace<S> ops;
};

/// In-place LDLᵀ of F (lower triangle; unit L below the diagonal, D on it),
/// without pivoting, keeping 1/D in W.inv_d. False on a pivot that is not
/// positive. Sizes are compile-time for M1 > 0.
template <class S, int M1, int Cap>
[[gnu::always_inline]] inline bool ldlt_in_place(Work<S, Cap>& W, int m1_run) {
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
template <class S, int M1, int Cap>
[[gnu::always_inline]] inline void ldlt_solve(Work<S, Cap>& W, int m1_run, S* b) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  const auto& F = W.F;
  for (int i = 1; i < m1; ++i)
    for (int k = 0; k < i; ++k) W.ops.mul_sub(b[i], F[i][k], b[k]);
  for (int i = 0; i < m1; ++i) InPlace<S>::mul(b[i], b[i], W.inv_d[i]);
  for (int i = m1 - 2; i >= 0; --i)
    for (int k = i + 1; k < m1; ++k) W.ops.mul_sub(b[i], F[k][i], b[k]);
}

/// T^(k)(x), k = 0..KK, on element e into W.T (right_hand_side.hpp, the
/// product form evaluate() uses); with Bound (hardware floats) also W.T_bound,
/// the running-error companion.
template <class S, int KK, bool Bound = false, int Cap>
[[gnu::always_inline]] inline void remainder_terms(const Problem<S>& pb, const S& x, int e, RightHandSide<S, KK>& rhs,
                                                   Work<S, Cap>& W) {
  const S* nodes = &pb.mesh.nodes()[static_cast<std::size_t>(pb.mesh.first_node(e))];
  rhs.template operator()<Bound>(nodes, x, pb.particles.rho(), &W.T[0][0], &W.T_bound[0][0], Cap);
}

}  // namespace enrich::fast::detail
