// A direct MLS computation for the tests, sharing nothing with the core but
// Window::derivatives: M = Σ_j φ_j p_j p_jᵀ with the windows φ_j =
// φ((x − x_j)/ρ_j) and the scaled basis p_j = (1, z_j, …, z_j^m), z_j =
// (x − x_j)/ρ (N_j is the same in every basis), α from M α = e_0 by Eigen's
// LU in rationals, N_j = φ_j p_jᵀ α and N_j′ by the product rule, M α′ =
// −M′ α (test_window_kernel, test_dilations).
#pragma once

#include "arith/scalar.hpp"
#include "model/window.hpp"

#include <doctest/doctest.h>

#include <Eigen/LU>

#include <vector>

namespace enrich::test {

struct DirectMls {
  std::vector<int> index;  ///< the particles with |x − x_j| ≤ ρ_j
  std::vector<Rational> N, dN;
};

/// N_j and, for K ≥ 1, N_j′ at x; radii[j] = ρ_j, ρ the basis scale.
inline DirectMls direct_mls(const Window& w, const std::vector<Rational>& xs, const std::vector<Rational>& radii,
                            const Rational& rho, int m, const Rational& x, int K) {
  using MatrixQ = Eigen::Matrix<Rational, Eigen::Dynamic, Eigen::Dynamic>;
  using VectorQ = Eigen::Matrix<Rational, Eigen::Dynamic, 1>;
  const int m1 = m + 1;
  MatrixQ M = MatrixQ::Zero(m1, m1), dM = MatrixQ::Zero(m1, m1);
  std::vector<Rational> phi, dphi;
  std::vector<VectorQ> p, dp;
  DirectMls out;
  for (int j = 0; j < static_cast<int>(xs.size()); ++j) {
    const Rational& rj = radii[static_cast<std::size_t>(j)];
    const Rational u = (x - xs[static_cast<std::size_t>(j)]) / rj, z = (x - xs[static_cast<std::size_t>(j)]) / rho;
    if (abs(u) > 1) continue;
    Rational v[2];
    w.derivatives(u, K, v);
    VectorQ pj(m1), dpj(m1);
    for (int n = 0; n < m1; ++n) {
      pj(n) = n == 0 ? Rational(1) : Rational(pj(n - 1) * z);
      dpj(n) = n == 0 ? Rational(0) : Rational(n * (n == 1 ? Rational(1) : Rational(pj(n - 2) * z)) / rho);
    }
    const Rational dv = K > 0 ? Rational(v[1] / rj) : Rational(0);
    M += v[0] * pj * pj.transpose();
    dM += dv * pj * pj.transpose() + v[0] * (dpj * pj.transpose() + pj * dpj.transpose());
    out.index.push_back(j);
    phi.push_back(v[0]);
    dphi.push_back(dv);
    p.push_back(pj);
    dp.push_back(dpj);
  }
  const Eigen::FullPivLU<MatrixQ> lu(M);
  REQUIRE(lu.isInvertible());
  VectorQ e0 = VectorQ::Zero(m1);
  e0(0) = 1;
  const VectorQ a = lu.solve(e0), da = lu.solve(VectorQ(-(dM * a)));
  for (std::size_t i = 0; i < out.index.size(); ++i) {
    out.N.push_back(phi[i] * p[i].dot(a));
    out.dN.push_back(dphi[i] * p[i].dot(a) + phi[i] * (dp[i].dot(a) + p[i].dot(da)));
  }
  return out;
}

}  // namespace enrich::test
