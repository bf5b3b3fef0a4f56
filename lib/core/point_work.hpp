// The batch kernel's work space (batch_kernel.hpp), for any scalar, and
// T^(k) of a point.
#pragma once

#include "arith/inplace.hpp"
#include "core/kernel_common.hpp"
#include "core/right_hand_side.hpp"
#include "model/problem.hpp"

#include <type_traits>

namespace enrich::core::detail {

/// One chunk's work space: the factors every point shares and the scratch
/// values of the phases (phases.hpp), created once. MPFR and rationals keep
/// the LDLᵀ's scratch here too (one lane); hardware floats keep it on the stack.
template <class S, int Cap = capacity>
struct Work {
  static constexpr int moments = 2 * Cap - 1;
  S q[max_derivative + 1][max_derivative + 1];  // q_s^(t)(z_j)
  S rho_pow[max_derivative + 1], coef[max_derivative + 1][max_derivative + 1];
  // Integer factors as scalars, built once: C(k,t) (n)_t of the Hankel
  // sequences, C(k,t), and the derivative coefficients β_(s,t) of q_s^(t).
  S hankel_coef[max_derivative + 1][max_derivative + 1][moments], binomial[max_derivative + 1][max_derivative + 1];
  S beta[max_derivative + 1][max_derivative + 1][Cap];
  S one = 1, r, t, u, v, w;
  struct SolveScratch {
    S F[Cap][Cap][1], inv_d[Cap][1], w[Cap][1], b[Cap][1];
  };
  struct None {};
  std::conditional_t<std::is_floating_point_v<S>, None, SolveScratch> solve;
  InPlace<S> ops;
};

/// T^(k)(x), k = 0..KK, on element e into T[k · Cap + a] (right_hand_side.hpp,
/// the product form evaluate() uses); with Bound also T_bound, the
/// running-error companion.
template <class S, int KK, bool Bound = false, int Cap>
[[gnu::always_inline]] inline void remainder_terms(const Problem<S>& pb, const S& x, int e, RightHandSide<S, KK>& rhs,
                                                   S (&T)[max_derivative + 1][Cap], S (&T_bound)[max_derivative + 1][Cap]) {
  const S* nodes = &pb.mesh.nodes()[static_cast<std::size_t>(pb.mesh.first_node(e))];
  rhs.template operator()<Bound>(nodes, x, pb.particles.rho(), &T[0][0], &T_bound[0][0], Cap);
}

}  // namespace enrich::core::detail
