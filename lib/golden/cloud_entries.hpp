// The values a point cloud's golden file holds at one point, in one fixed
// order, from a CloudEvaluator in any scalar: the exact (or MPFR reference)
// engine writes them, the floating engines recompute them in the same order.
//
//   quantity  indices          value
//   M         a;b              M_ab(x) = Σ_j w(z_j) P_a(z_j) P_b(z_j), a ≤ b, z_j = (x − x_j)/ρ,
//                              P the graded monomials of multi_index.hpp (the d-dimensional (2.8))
//   N_rho     j;e_1;…;e_d      ∂^e N_j(x), |e| ≤ K, j a particle whose support holds x (2.4)
//   diffuse   j;e_1;…;e_d      c_j^(e)(x), the GMLS coefficient of ∂^e, |e| ≤ min(K, m)
//
// The derivative exponents e are those of the slots (model/cloud_window.hpp):
// the value, ∂/∂x_i, then the Hessian's upper triangle row by row.
#pragma once

#include "golden/cloud_allowance.hpp"
#include "golden/entries.hpp"

#include <vector>

namespace enrich::golden {

template <class S>
std::vector<Entry<S>> cloud_point_entries(const CloudEvaluator<S>& ev, bool diffuse, const CloudAllowances<S>* al) {
  const int d = ev.cloud().d, L = ev.basis().size(), slots = ev.slots();
  std::vector<Entry<S>> out;
  auto indices = [&](int j, int s) {
    std::vector<int> idx{j};
    const Exponent e = slot_exponent(d, s);
    for (int i = 0; i < d; ++i) idx.push_back(e[static_cast<std::size_t>(i)]);
    return idx;
  };
  for (int a = 0; a < L; ++a)
    for (int b = a; b < L; ++b)
      out.push_back({"M", {a, b}, ev.gram(0)(a, b), al ? al->gram.allowance(a, b) : S(0), al ? al->gram.scale(a, b) : S(0)});
  const auto& nb = ev.neighbours();
  for (std::size_t q = 0; q < nb.size(); ++q)
    for (int s = 0; s < slots; ++s) {
      const auto r = static_cast<Eigen::Index>(q);
      out.push_back({"N_rho", indices(nb[q], s), ev.shape(static_cast<int>(q), s), al ? al->N.allowance(r, s) : S(0),
                     al ? al->N.scale(r, s) : S(0)});
    }
  if (diffuse)
    for (std::size_t q = 0; q < nb.size(); ++q)
      for (int s = 0; s < slots; ++s) {
        if (slot_order(d, s) > ev.cloud().m) continue;
        const auto r = static_cast<Eigen::Index>(q);
        out.push_back({"diffuse", indices(nb[q], s), ev.diffuse(static_cast<int>(q), s),
                       al ? al->diffuse.allowance(r, s) : S(0), al ? al->diffuse.scale(r, s) : S(0)});
      }
  return out;
}

}  // namespace enrich::golden
