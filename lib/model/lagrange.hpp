// Lagrange shape functions N_i^h of order p on one element, (2.2), and their
// derivatives d^k N_i^h / dx^k for 0 ≤ k ≤ K ≤ p (one-sided in that element).
#pragma once

#include "arith/inplace.hpp"
#include "model/fe_mesh.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace enrich {

template <class S>
using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// Derivatives of the p + 1 local shape functions of one element at x.
template <class S>
struct LagrangeValues {
  int element = 0;
  int first_node = 0;  ///< global index of local node 0
  Matrix<S> d;      ///< d(l, k) = d^k N_{first+l}^h / dx^k (x)
  Matrix<S> bound;  ///< running-error companion: the same recursion on |·|,
                    ///< so |fl(d) − d| ≤ γ_{2p+1} · bound entrywise
  /// lagrange_into's scratch (the running derivatives and factors), kept so
  /// that a sweep allocates nothing per point in MPFR or GMP.
  std::vector<S> scratch;
};

/// N_l(x) = Π_{n≠l} (x − ξ_n) / Π_{n≠l} (ξ_l − ξ_n). The numerator's
/// derivatives are built one linear factor at a time with
/// (f·g)^(k) = f·g^(k) + k·g^(k−1) for f = x − ξ: exact in rationals, and in
/// floating point each step is a multiply-add on the running derivatives.
/// The values go into `out`, whose matrices and scratch are reused when they
/// already have the size (the commands' sweeps call it at every point), with
/// arithmetic in place (inplace.hpp: the same roundings as the
/// expressions, no temporary per operation); lagrange() below returns new
/// ones. Without `with_bound`, out.bound is left as it is (the sweeps do not
/// read it).
template <class S>
void lagrange_into(const FeMesh<S>& mesh, int e, const S& x, int K, LagrangeValues<S>& out, bool with_bound = true) {
  using Op = InPlace<S>;
  const int p = mesh.order();
  out.element = e;
  out.first_node = mesh.first_node(e);
  out.d.resize(p + 1, K + 1);
  if (with_bound) out.bound.resize(p + 1, K + 1);
  // D[k], B[k]: the running derivatives and their |·| companions; then the
  // factor f = x − ξ_n, |f|, the denominator w, |w|, a product, k as S.
  const std::size_t n1 = static_cast<std::size_t>(K + 1);
  if (out.scratch.size() != 2 * n1 + 6) out.scratch.assign(2 * n1 + 6, S(0));
  S* D = out.scratch.data();
  S* B = D + n1;
  S& f = B[n1];
  S& fabs = B[n1 + 1];
  S& w = B[n1 + 2];
  S& wabs = B[n1 + 3];
  S& t = B[n1 + 4];
  S& kS = B[n1 + 5];
  for (int l = 0; l <= p; ++l) {
    const S& xi_l = mesh.node(out.first_node + l);
    for (int k = 0; k <= K; ++k) D[k] = B[k] = k == 0 ? 1 : 0;
    w = 1;
    for (int n = 0; n <= p; ++n) {
      if (n == l) continue;
      const S& xi_n = mesh.node(out.first_node + n);
      Op::sub(f, x, xi_n);
      Op::abs(fabs, f);
      for (int k = K; k >= 1; --k) {  // D[k] = f·D[k] + k·D[k−1], likewise B with |f|
        kS = k;
        Op::mul(D[k], f, D[k]);
        Op::mul(t, kS, D[k - 1]);
        Op::add(D[k], D[k], t);
        if (!with_bound) continue;
        Op::mul(B[k], fabs, B[k]);
        Op::mul(t, kS, B[k - 1]);
        Op::add(B[k], B[k], t);
      }
      Op::mul(D[0], f, D[0]);
      if (with_bound) Op::mul(B[0], fabs, B[0]);
      Op::sub(t, xi_l, xi_n);
      Op::mul(w, w, t);
    }
    Op::abs(wabs, w);
    for (int k = 0; k <= K; ++k) {
      Op::div(out.d(l, k), D[k], w);
      if (with_bound) Op::div(out.bound(l, k), B[k], wabs);
    }
  }
}

template <class S>
LagrangeValues<S> lagrange(const FeMesh<S>& mesh, int e, const S& x, int K) {
  LagrangeValues<S> out;
  lagrange_into(mesh, e, x, K, out);
  return out;
}

}  // namespace enrich
