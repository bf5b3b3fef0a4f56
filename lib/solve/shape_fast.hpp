// The lean double-only path for N_i^h, N_j^ρ and their first derivatives.
//
// The same formulas as evaluate() (enrichment.hpp), specialised to K = 1 and
// to fixed-capacity Eigen matrices (m ≤ max_m), so that millions of
// quadrature points allocate nothing:
//   M  = Σ_j P Pᵀ φ,  M′ = ρ⁻¹ Σ_j (P′Pᵀφ + PP′ᵀφ + PPᵀφ′)          (2.8), Lemma 3.2
//   T  = P(0) − Σ_i P(z_i) N_i^h,  T′ = −Σ_i (ρ⁻¹P′(z_i) N_i^h + P(z_i) N_i^h′)   (2.7)
//   α  = M⁻¹T,  α′ = M⁻¹(T′ − M′α)                                 (proof of Lemma 3.6)
//   N_j^ρ = αᵀPφ,  N_j^ρ′ = α′ᵀPφ + ρ⁻¹αᵀ(P′φ + Pφ′)                (3.24)
// with z = (x − x_j)/ρ. The LU with partial pivoting is the one evaluate()
// uses, so the two paths differ only by the order of a few sums.
#pragma once

#include "enrichment.hpp"

#include <Eigen/LU>

#include <vector>

namespace enrich::solve {

class FastShapes {
 public:
  static constexpr int max_m = 9;  ///< larger m falls back to evaluate()

  void evaluate(const Problem<double>& pb, int e, double x, bool enriched, int& first_node,
                std::vector<double>& fe0, std::vector<double>& fe1, int& first_particle,
                std::vector<double>& pa0, std::vector<double>& pa1) {
    const int p = pb.p();
    first_node = pb.mesh.first_node(e);
    lagrange_values(pb.mesh, first_node, p, x, fe0, fe1);
    pa0.clear();
    pa1.clear();
    if (!enriched) return;
    if (pb.m > max_m) return slow(pb, x, first_particle, pa0, pa1);
    const int m = pb.m, n1 = m + 1;
    const double rho = pb.particles.rho(), irho = 1.0 / rho;
    const auto [first, last] = pb.particles.neighbours(x);
    first_particle = first;
    Mat M = Mat::Zero(n1, n1), dM = Mat::Zero(n1, n1);
    Vec T = Vec::Zero(n1), dT = Vec::Zero(n1);
    const int n = last - first;
    G0_.resize(n);
    G1_.resize(n);
    int positive = 0;
    double phi[2];
    Vec P(n1), dP(n1);
    for (int j = 0; j < n; ++j) {
      const double z = (x - pb.particles.position(first + j)) * irho;
      pb.window.derivatives(z, 1, phi);
      if (phi[0] > 0) ++positive;
      powers(z, m, P, dP);
      G0_[j] = P * phi[0];
      G1_[j] = dP * phi[0] + P * phi[1];
      M.noalias() += G0_[j] * P.transpose();
      dM.noalias() += (dP * G0_[j].transpose() + P * G1_[j].transpose()) * irho;
    }
    if (positive < n1) throw SingularGram("a quadrature point", n, positive, n1);
    T(0) = 1.0;
    for (int i = 0; i <= p; ++i) {
      const double zi = (x - pb.mesh.node(first_node + i)) * irho;
      powers(zi, m, P, dP);
      T -= fe0[i] * P;
      dT -= (irho * fe0[i]) * dP + fe1[i] * P;
    }
    Eigen::PartialPivLU<Mat> lu(M);
    const Vec alpha = lu.solve(T);
    const Vec dalpha = lu.solve(dT - dM * alpha);
    pa0.resize(n);
    pa1.resize(n);
    for (int j = 0; j < n; ++j) {
      pa0[j] = alpha.dot(G0_[j]);
      pa1[j] = dalpha.dot(G0_[j]) + irho * alpha.dot(G1_[j]);
    }
  }

 private:
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_m + 1, max_m + 1>;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_m + 1, 1>;

  // P(z) = (1, z, ..., z^m) and P′(z) = (0, 1, 2z, ..., m z^(m−1)).
  static void powers(double z, int m, Vec& P, Vec& dP) {
    P(0) = 1.0;
    dP(0) = 0.0;
    for (int k = 1; k <= m; ++k) {
      P(k) = P(k - 1) * z;
      dP(k) = k * P(k - 1);
    }
  }

  // N_l and N_l′ of one element by the product formula of lagrange.hpp.
  static void lagrange_values(const FeMesh<double>& mesh, int first, int p, double x, std::vector<double>& v0,
                              std::vector<double>& v1) {
    v0.resize(p + 1);
    v1.resize(p + 1);
    for (int l = 0; l <= p; ++l) {
      const double xl = mesh.node(first + l);
      double d0 = 1.0, d1 = 0.0, w = 1.0;
      for (int k = 0; k <= p; ++k) {
        if (k == l) continue;
        const double xk = mesh.node(first + k), f = x - xk;
        d1 = f * d1 + d0;
        d0 = f * d0;
        w *= xl - xk;
      }
      v0[l] = d0 / w;
      v1[l] = d1 / w;
    }
  }

  static void slow(const Problem<double>& pb, double x, int& first_particle, std::vector<double>& pa0,
                   std::vector<double>& pa1) {
    const auto ev = enrich::evaluate(pb, x, 1, "quadrature point");
    first_particle = ev.first_particle;
    pa0.resize(ev.N.rows());
    pa1.resize(ev.N.rows());
    for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
      pa0[j] = ev.N(j, 0);
      pa1[j] = ev.N(j, 1);
    }
  }

  std::vector<Vec> G0_, G1_;
};

}  // namespace enrich::solve
