// The values a golden file holds at one point, in one fixed order, built from
// a PointEvaluation in any scalar: the exact engine writes them, the floating
// engines recompute them in the same order for `enrich golden check`.
//
//   quantity  indices   value
//   N_h       i;k       d^k N_i^h/dx^k (x), i a global FE node of the element of x   (2.2)
//   S         r;k       S_{r,k}(x) = Σ_i (x − x_i)^r d^k N_i^h/dx^k, r = 0..m + 1     Lemma 3.3
//   M         a;b;k     d^k M_ab/dx^k, a ≤ b (M is symmetric), z = (x − x_j)/ρ         (2.8)
//   T         r;k       d^k T_r/dx^k, the right-hand side of (2.7) (P(0) in MLS mode)
//   alpha     r;k       d^k α_r/dx^k, α = M⁻¹ T                                      (2.7)
//   N_rho     j;k       d^k N_j^ρ/dx^k, j a global particle index in I_x^ρ            (2.4), (3.24)
//   diffuse   j;k       c_j^(k)(x), the diffuse (GMLS) operator coefficient of order
//                       k = 0..sample.diffuse (MLS mode; core/right_hand_side.hpp)
//
// An MLS scene ([enrichment] mode = "mls") has no N_h and no S entries.
// Indices a, b, r count from 0 (a is the power of z in P(z) = (1, z, ..., z^m)).
#pragma once

#include "golden/allowance.hpp"

#include <string>
#include <vector>

namespace enrich::golden {

template <class S>
struct Entry {
  std::string quantity;
  std::vector<int> indices;
  S value;
  S allowance{0}, scale{0};  ///< from PointAllowances (zero when none is given)
};

template <class S>
std::vector<Entry<S>> point_entries(const Problem<S>& pb, const PointEvaluation<S>& ev,
                                    const PointAllowances<S>* al) {
  const int m = pb.m, K = ev.K;
  std::vector<Entry<S>> out;
  auto add = [&](const char* q, std::vector<int> idx, const S& v, const Bounds<S>* b, int row, int col) {
    out.push_back({q, std::move(idx), v, b ? b->allowance(row, col) : S(0), b ? b->scale(row, col) : S(0)});
  };
  if (!pb.mls()) {  // an MLS scene has no FE part
    for (int l = 0; l < ev.fe.d.rows(); ++l)
      for (int k = 0; k <= K; ++k) add("N_h", {ev.fe.first_node + l, k}, ev.fe.d(l, k), al ? &al->fe : nullptr, l, k);
    const auto sums = fe_moment_sums(pb.mesh, ev.fe, ev.x, m + 1);
    for (int r = 0; r <= m + 1; ++r)
      for (int k = 0; k <= K; ++k) add("S", {r, k}, sums.value(r, k), al ? &al->sums : nullptr, r, k);
  }
  for (int a = 0; a <= m; ++a)
    for (int b = a; b <= m; ++b)
      for (int k = 0; k <= K; ++k) add("M", {a, b, k}, ev.gram[k](a, b), al ? &al->gram[k] : nullptr, a, b);
  for (int r = 0; r <= m; ++r)
    for (int k = 0; k <= K; ++k) add("T", {r, k}, ev.T[k](r), al ? &al->T[k] : nullptr, r, 0);
  for (int r = 0; r <= m; ++r)
    for (int k = 0; k <= K; ++k) add("alpha", {r, k}, ev.alpha[k](r), al ? &al->alpha[k] : nullptr, r, 0);
  for (int j = 0; j < ev.N.rows(); ++j)
    for (int k = 0; k <= K; ++k) add("N_rho", {ev.first_particle + j, k}, ev.N(j, k), al ? &al->N : nullptr, j, k);
  return out;
}

/// The diffuse entries of one point, particle by particle and order by order,
/// from the evaluations of the orders k = 0..D at it (EvalOptions::diffuse,
/// K = 0) and, in a floating engine, their allowances (the N_j^ρ allowance of
/// each order's evaluation: the same chain with T = D^k P).
template <class S>
std::vector<Entry<S>> diffuse_entries(const std::vector<PointEvaluation<S>>& ops,
                                      const std::vector<PointAllowances<S>>* al) {
  std::vector<Entry<S>> out;
  if (ops.empty()) return out;
  for (int j = 0; j < ops.front().N.rows(); ++j)
    for (std::size_t k = 0; k < ops.size(); ++k)
      out.push_back({"diffuse", {ops[k].first_particle + j, static_cast<int>(k)}, ops[k].N(j, 0),
                     al ? (*al)[k].N.allowance(j, 0) : S(0), al ? (*al)[k].N.scale(j, 0) : S(0)});
  return out;
}

/// The quantities in file order (for tables).
inline const std::vector<std::string>& quantity_names() {
  static const std::vector<std::string> names{"N_h", "S", "M", "T", "alpha", "N_rho", "diffuse"};
  return names;
}

}  // namespace enrich::golden
