// Lagrange shape functions N_i^h of order p on one element, (2.2), and their
// derivatives d^k N_i^h / dx^k for 0 ≤ k ≤ K ≤ p (one-sided in that element).
#pragma once

#include "fe_mesh.hpp"

#include <Eigen/Core>

#include <array>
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
};

/// N_l(x) = Π_{n≠l} (x − ξ_n) / Π_{n≠l} (ξ_l − ξ_n). The numerator's
/// derivatives are built one linear factor at a time with
/// (f·g)^(k) = f·g^(k) + k·g^(k−1) for f = x − ξ: exact in rationals, and in
/// floating point each step is a multiply-add on the running derivatives.
/// The values go into `out`, whose matrices are reused when they already
/// have the size (the commands' sweeps call it at every point); lagrange()
/// below returns new ones.
template <class S>
void lagrange_into(const FeMesh<S>& mesh, int e, const S& x, int K, LagrangeValues<S>& out) {
  using std::abs;
  const int p = mesh.order();
  constexpr int max_k = 16;
  if (K >= max_k) throw std::logic_error("lagrange: derivative order " + std::to_string(K) + " above 15");
  out.element = e;
  out.first_node = mesh.first_node(e);
  out.d.resize(p + 1, K + 1);
  out.bound.resize(p + 1, K + 1);
  // Scratch for the running derivatives: on the stack for hardware floats.
  std::conditional_t<std::is_floating_point_v<S>, std::array<S, max_k>, std::vector<S>> D{}, B{};
  if constexpr (!std::is_floating_point_v<S>) {
    D.resize(static_cast<std::size_t>(K + 1));
    B.resize(static_cast<std::size_t>(K + 1));
  }
  for (int l = 0; l <= p; ++l) {
    const S& xi_l = mesh.node(out.first_node + l);
    for (int k = 0; k <= K; ++k) D[k] = B[k] = S(k == 0 ? 1 : 0);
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
}

template <class S>
LagrangeValues<S> lagrange(const FeMesh<S>& mesh, int e, const S& x, int K) {
  LagrangeValues<S> out;
  lagrange_into(mesh, e, x, K, out);
  return out;
}

}  // namespace enrich
