// The lean double-only path for N_i^h, N_j^ρ and their first derivatives.
//
// The same formulas as evaluate() (enrichment.hpp), specialised to K = 1 and
// to fixed-capacity arrays (m ≤ max_m), so that millions of
// quadrature points allocate nothing:
//   M  = Σ_j P Pᵀ φ,  M′ = ρ⁻¹ Σ_j (P′Pᵀφ + PP′ᵀφ + PPᵀφ′)          (2.8), Lemma 3.2
//   T  = P(0) − Σ_i P(z_i) N_i^h,  T′ = −Σ_i (ρ⁻¹P′(z_i) N_i^h + P(z_i) N_i^h′)   (2.7)
//   α  = M⁻¹T,  α′ = M⁻¹(T′ − M′α)                                 (proof of Lemma 3.6)
//   N_j^ρ = αᵀPφ,  N_j^ρ′ = α′ᵀPφ + ρ⁻¹αᵀ(P′φ + Pφ′)                (3.24)
// with z = (x − x_j)/ρ. evaluate() solves with an LU with partial pivoting;
// here M (symmetric positive definite where regular) is factored by
// Cholesky, so the two paths differ by rounding of the order of
// cond(M)·ε (tested against evaluate() in tests/solve_shape_fast.cpp).
#pragma once

#include "enrichment.hpp"

#include <cmath>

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
    if (pb.m > max_m || pb.window.kind() == WindowKind::gaussian) return slow(pb, x, first_particle, pa0, pa1);
    const int m = pb.m, n1 = m + 1;
    const double rho = pb.particles.rho(), irho = 1.0 / rho;
    const auto [first, last] = pb.particles.neighbours(x);
    first_particle = first;
    const int n = last - first;
    G0_.resize(static_cast<std::size_t>(n) * n1);
    G1_.resize(static_cast<std::size_t>(n) * n1);
    double M[N][N] = {}, dM[N][N] = {}, T[N] = {}, dT[N] = {}, P[N], dP[N];
    int positive = 0;
    for (int j = 0; j < n; ++j) {
      const double z = (x - pb.particles.position(first + j)) * irho;
      double phi, dphi;
      window(pb.window, z, phi, dphi);
      if (phi > 0) ++positive;
      powers(z, m, P, dP);
      double* g0 = &G0_[static_cast<std::size_t>(j) * n1];
      double* g1 = &G1_[static_cast<std::size_t>(j) * n1];
      for (int a = 0; a < n1; ++a) {
        g0[a] = P[a] * phi;
        g1[a] = dP[a] * phi + P[a] * dphi;
      }
      // Lower triangles of the symmetric M and M′.
      for (int a = 0; a < n1; ++a)
        for (int b = 0; b <= a; ++b) {
          M[a][b] += g0[a] * P[b];
          dM[a][b] += (dP[a] * g0[b] + P[a] * g1[b]) * irho;
        }
    }
    if (positive < n1) throw SingularGram("a quadrature point", n, positive, n1);
    T[0] = 1.0;
    for (int i = 0; i <= p; ++i) {
      const double zi = (x - pb.mesh.node(first_node + i)) * irho;
      powers(zi, m, P, dP);
      for (int a = 0; a < n1; ++a) {
        T[a] -= fe0[i] * P[a];
        dT[a] -= irho * fe0[i] * dP[a] + fe1[i] * P[a];
      }
    }
    // M is symmetric positive definite where it is regular (a Gram matrix
    // with positive weights): Cholesky M = LLᵀ in place, then α = M⁻¹T and
    // α′ = M⁻¹(T′ − M′α).
    for (int a = 0; a < n1; ++a) {
      for (int b = 0; b < a; ++b) {
        double s = M[a][b];
        for (int k = 0; k < b; ++k) s -= M[a][k] * M[b][k];
        M[a][b] = s / M[b][b];
      }
      double d = M[a][a];
      for (int k = 0; k < a; ++k) d -= M[a][k] * M[a][k];
      if (!(d > 0)) throw SingularGram("a quadrature point (numerically)", n, positive, n1);
      M[a][a] = std::sqrt(d);
    }
    double alpha[N], dalpha[N];
    cholesky_solve(M, n1, T, alpha);
    for (int a = 0; a < n1; ++a) {
      double s = dT[a];
      for (int b = 0; b < n1; ++b) s -= (b <= a ? dM[a][b] : dM[b][a]) * alpha[b];
      dT[a] = s;
    }
    cholesky_solve(M, n1, dT, dalpha);
    pa0.resize(n);
    pa1.resize(n);
    for (int j = 0; j < n; ++j) {
      const double* g0 = &G0_[static_cast<std::size_t>(j) * n1];
      const double* g1 = &G1_[static_cast<std::size_t>(j) * n1];
      double v0 = 0, v1 = 0, w1 = 0;
      for (int a = 0; a < n1; ++a) {
        v0 += alpha[a] * g0[a];
        v1 += dalpha[a] * g0[a];
        w1 += alpha[a] * g1[a];
      }
      pa0[j] = v0;
      pa1[j] = v1 + irho * w1;
    }
  }

 private:
  static constexpr int N = max_m + 1;

  // P(z) = (1, z, ..., z^m) and P′(z) = (0, 1, 2z, ..., m z^(m−1)).
  static void powers(double z, int m, double* P, double* dP) {
    P[0] = 1.0;
    dP[0] = 0.0;
    for (int k = 1; k <= m; ++k) {
      P[k] = P[k - 1] * z;
      dP[k] = k * P[k - 1];
    }
  }

  // L Lᵀ y = b with L in the lower triangle of M.
  static void cholesky_solve(const double (&L)[N][N], int n1, const double* b, double* y) {
    for (int a = 0; a < n1; ++a) {
      double s = b[a];
      for (int k = 0; k < a; ++k) s -= L[a][k] * y[k];
      y[a] = s / L[a][a];
    }
    for (int a = n1 - 1; a >= 0; --a) {
      double s = y[a];
      for (int k = a + 1; k < n1; ++k) s -= L[k][a] * y[k];
      y[a] = s / L[a][a];
    }
  }

  // φ(z) and dφ/dz of the two splines (window.hpp), Horner in r = |z| with
  // the coefficients in double: 2/3 and 4/3 are the only inexact ones, and
  // round as in Window::derivatives.
  static void window(const Window& w, double z, double& phi, double& dphi) {
    const double r = std::abs(z);
    if (r > 1.0) {
      phi = dphi = 0.0;
      return;
    }
    double d;
    if (w.kind() == WindowKind::quartic_spline) {
      phi = 1.0 + r * r * (-6.0 + r * (8.0 - 3.0 * r));
      d = r * (-12.0 + r * (24.0 - 12.0 * r));
    } else if (2.0 * r <= 1.0) {
      phi = 2.0 / 3.0 + r * r * (-4.0 + 4.0 * r);
      d = r * (-8.0 + 12.0 * r);
    } else {
      phi = 4.0 / 3.0 + r * (-4.0 + r * (4.0 - (4.0 / 3.0) * r));
      d = -4.0 + r * (8.0 - 4.0 * r);
    }
    dphi = z < 0 ? -d : d;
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

  std::vector<double> G0_, G1_;  ///< Pφ and (Pφ)′ per neighbour, reused
};

}  // namespace enrich::solve
