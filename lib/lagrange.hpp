// Lagrange shape functions N_i^h of order p on one element, (2.2), and their
// derivatives d^k N_i^h / dx^k for 0 ≤ k ≤ K ≤ p (one-sided in that element).
#pragma once

#include "fe_mesh.hpp"

#include <Eigen/Core>

namespace enrich {

template <class S>
using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// Derivatives of the p + 1 local shape functions of one element at x.
template <class S>
struct LagrangeValues {
  int element;
  int first_node;   ///< global index of local node 0
  Matrix<S> d;      ///< d(l, k) = d^k N_{first+l}^h / dx^k (x)
  Matrix<S> bound;  ///< running-error companion: the same recursion on |·|,
                    ///< so |fl(d) − d| ≤ γ_{2p+1} · bound entrywise
};

/// N_l(x) = Π_{n≠l} (x − ξ_n) / Π_{n≠l} (ξ_l − ξ_n). The numerator's
/// derivatives are built one linear factor at a time with
/// (f·g)^(k) = f·g^(k) + k·g^(k−1) for f = x − ξ: exact in rationals, and in
/// floating point each step is a multiply-add on the running derivatives.
template <class S>
LagrangeValues<S> lagrange(const FeMesh<S>& mesh, int e, const S& x, int K) {
  using std::abs;
  const int p = mesh.order();
  LagrangeValues<S> out{e, mesh.first_node(e), Matrix<S>(p + 1, K + 1), Matrix<S>(p + 1, K + 1)};
  std::vector<S> D(K + 1), B(K + 1);
  for (int l = 0; l <= p; ++l) {
    const S& xi_l = mesh.node(out.first_node + l);
    std::fill(D.begin(), D.end(), S(0));
    std::fill(B.begin(), B.end(), S(0));
    D[0] = S(1);
    B[0] = S(1);
    S w(1);
    for (int n = 0; n <= p; ++n) {
      if (n == l) continue;
      const S& xi_n = mesh.node(out.first_node + n);
      const S f = x - xi_n, fabs = abs(f);
      for (int k = K; k >= 1; --k) {
        D[k] = f * D[k] + S(k) * D[k - 1];
        B[k] = fabs * B[k] + S(k) * B[k - 1];
      }
      D[0] = f * D[0];
      B[0] = fabs * B[0];
      w = w * (xi_l - xi_n);
    }
    const S wabs = abs(w);
    for (int k = 0; k <= K; ++k) {
      out.d(l, k) = D[k] / w;
      out.bound(l, k) = B[k] / wabs;
    }
  }
  return out;
}

}  // namespace enrich
