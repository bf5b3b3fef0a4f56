// S_{r,0}(x) = Σ_i (x − x_i)^r N_i^h(x) for r ≥ p + 1 in product form, the
// accurate way to evaluate the right-hand side T(x) of (2.7) near FE nodes.
//
// For fixed x, g(y) = (x − y)^r has g(x) = 0, so S_{r,0}(x) = (I_h g)(x) =
// −(g − I_h g)(x) = −ω(x) g[x_0, …, x_p, x] with ω(x) = Π_i (x − x_i) (the
// interpolation error in Newton form; compare (3.2), (3.12)). The divided
// difference of (x − y)^r = (−1)^r (y − x)^r over those nodes is
// (−1)^r h_{r−p−1}(x_0 − x, …, x_p − x), h_d the complete homogeneous
// symmetric polynomial of degree d. Hence
//     S_{r,0}(x) = (−1)^(r+1) ω(x) h_{r−p−1}(x_0 − x, …, x_p − x),
// which vanishes like ω(x) at the nodes with no cancellation: the direct sum
// has terms of size h^r and loses all relative accuracy as x nears a node.
// (p = 1, r = 2: S = (x − x_0)(x_1 − x), as the direct sum also gives.)
#pragma once

#include "fe_mesh.hpp"

#include <vector>

namespace enrich {

/// value[r], bound[r] for r = 0..rmax; entries r ≤ p are 0 (Lemma 3.3, (3.4)).
/// bound[r] = |ω(x)| h_{r−p−1}(|x_0 − x|, …): the same recursion on |·|.
template <class S>
std::pair<std::vector<S>, std::vector<S>> remainder_sums(const FeMesh<S>& mesh, int e, const S& x,
                                                         int rmax) {
  using std::abs;
  const int p = mesh.order(), first = mesh.first_node(e);
  std::vector<S> value(rmax + 1, S(0)), bound(rmax + 1, S(0));
  if (rmax <= p) return {value, bound};
  const int dmax = rmax - p - 1;
  S omega(1);
  std::vector<S> h(dmax + 1, S(0)), habs(dmax + 1, S(0));  // h_d over the nodes seen so far
  h[0] = S(1);
  habs[0] = S(1);
  for (int i = 0; i <= p; ++i) {
    const S y = mesh.node(first + i) - x;
    omega *= -y;
    const S ya = abs(y);
    for (int d = 1; d <= dmax; ++d) {  // h_d(y_0..y_i) = h_d(y_0..y_{i−1}) + y_i h_{d−1}(y_0..y_i)
      h[d] += y * h[d - 1];
      habs[d] += ya * habs[d - 1];
    }
  }
  for (int r = p + 1; r <= rmax; ++r) {
    const S v = omega * h[r - p - 1];
    value[r] = (r % 2 == 1) ? v : S(-v);
    bound[r] = abs(omega) * habs[r - p - 1];
  }
  return {value, bound};
}

}  // namespace enrich
