// The straightforward baseline of issue 7, the code a user would write first
// from Section 2 of the paper: per point, find I_x^ρ, loop over its particles
// accumulating M(x) = Σ_j φ(z_j) P(z_j) P(z_j)ᵀ (2.8) and its x-derivatives in
// an Eigen fixed-size matrix, form T(x) = P(0) − Σ_i P(z_i) N_i^h(x) (2.7) by
// its direct sum, solve with LDLᵀ (α = M⁻¹T and the recursion of Lemma 3.6),
// and evaluate N_j^ρ = αᵀ P(z_j) φ(z_j) (2.4) and its derivatives (3.24).
// The same template runs over double, MPFR and GMP rationals (Boost
// Multiprecision types, expression templates off as in numeric_types.hpp).
#pragma once

#include "model/problem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <array>
#include <stdexcept>
#include <vector>

namespace enrich::bench {

template <class S, int M1>
class Baseline {
 public:
  static constexpr int max_neighbours = 64;
  using Vec = Eigen::Matrix<S, M1, 1>;
  using Mat = Eigen::Matrix<S, M1, M1>;

  Baseline(const Problem<S>& pb, int K) : pb_(pb), K_(K) {
    if (pb.m + 1 != M1) throw std::logic_error("baseline: m + 1 differs from the compile-time size");
    if (pb.window.kind() == WindowKind::gaussian) throw std::logic_error("baseline: a polynomial window");
    // The window as a user's code holds it: each piece's end and the
    // coefficients of its derivatives in S, rounded once here.
    for (const auto& piece : pb.window.pieces()) {
      Piece q{ScalarTraits<S>::from_rational(piece.end), piece.in_s, {}};
      for (int k = 0; k <= 2; ++k)
        for (int n = k; n < static_cast<int>(piece.c.size()); ++n)
          q.c[k].push_back(ScalarTraits<S>::from_rational(Rational(piece.c[static_cast<std::size_t>(n)] * falling(n, k))));
      pieces_.push_back(std::move(q));
    }
  }

  /// N_j^ρ(k) of the particles j = first.. of I_x^ρ into N[j][k]; returns card I_x^ρ.
  int point(const S& x, std::array<std::array<S, 3>, max_neighbours>& N, int& first) const {
    const S& rho = pb_.particles.rho();
    const auto [lo, hi] = pb_.particles.neighbours(x);
    const int n = hi - lo;
    if (n > max_neighbours) throw std::logic_error("baseline: too many neighbours");
    first = lo;

    // Per particle: D^s[P φ] (z-derivatives) and M^(k) = d^k/dx^k Σ φ P Pᵀ.
    std::array<std::array<Vec, 3>, max_neighbours> Pphi;
    std::array<Mat, 3> M;
    for (auto& Mk : M) Mk.setZero();
    for (int j = 0; j < n; ++j) {
      const S z = (x - pb_.particles.position(lo + j)) / rho;
      S phi[3];
      window(z, phi);
      Vec P, dP, ddP;
      S power(1);
      for (int r = 0; r < M1; ++r) {
        P(r) = power;
        dP(r) = r >= 1 ? S(S(r) * P(r - 1)) : S(0);
        ddP(r) = r >= 2 ? S(S(r * (r - 1)) * P(r - 2)) : S(0);
        power *= z;
      }
      Pphi[j][0] = phi[0] * P;
      M[0] += Pphi[j][0] * P.transpose();
      if (K_ >= 1) {
        Pphi[j][1] = phi[1] * P + phi[0] * dP;
        M[1] += (Pphi[j][1] * P.transpose() + Pphi[j][0] * dP.transpose()) / rho;
      }
      if (K_ >= 2) {
        Pphi[j][2] = phi[2] * P + S(2) * phi[1] * dP + phi[0] * ddP;
        M[2] += (Pphi[j][2] * P.transpose() + S(2) * Pphi[j][1] * dP.transpose() +
                 Pphi[j][0] * ddP.transpose()) / (rho * rho);
      }
    }

    // T^(k) = δ_k0 P(0) − Σ_i d^k/dx^k [P((x − x_i)/ρ) N_i^h(x)], N_i^h by the product formula.
    std::array<Vec, 3> T;
    for (auto& Tk : T) Tk.setZero();
    T[0](0) = S(1);
    const int e = pb_.mesh.element_of(x), p = pb_.p(), f = pb_.mesh.first_node(e);
    for (int i = 0; i <= p; ++i) {
      S Nh[3] = {S(1), S(0), S(0)};  // N_i^h and its x-derivatives, one factor at a time
      for (int l = 0; l <= p; ++l) {
        if (l == i) continue;
        const S den = pb_.mesh.node(f + i) - pb_.mesh.node(f + l);
        const S fac = (x - pb_.mesh.node(f + l)) / den, dfac = S(1) / den;
        Nh[2] = fac * Nh[2] + S(2) * dfac * Nh[1];
        Nh[1] = fac * Nh[1] + dfac * Nh[0];
        Nh[0] = fac * Nh[0];
      }
      const S zi = (x - pb_.mesh.node(f + i)) / rho;
      Vec P, dP, ddP;
      S power(1);
      for (int r = 0; r < M1; ++r) {
        P(r) = power;
        dP(r) = r >= 1 ? S(S(r) * P(r - 1) / rho) : S(0);
        ddP(r) = r >= 2 ? S(S(r * (r - 1)) * P(r - 2) / (rho * rho)) : S(0);
        power *= zi;
      }
      T[0] -= Nh[0] * P;
      if (K_ >= 1) T[1] -= Nh[1] * P + Nh[0] * dP;
      if (K_ >= 2) T[2] -= Nh[2] * P + S(2) * Nh[1] * dP + Nh[0] * ddP;
    }

    // α^(k) by LDLᵀ: M α = T, M α' = T' − M' α, M α'' = T'' − 2 M' α' − M'' α.
    const Eigen::LDLT<Mat> ldlt(M[0]);
    std::array<Vec, 3> alpha;
    alpha[0] = ldlt.solve(T[0]);
    if (K_ >= 1) alpha[1] = ldlt.solve(Vec(T[1] - M[1] * alpha[0]));
    if (K_ >= 2) alpha[2] = ldlt.solve(Vec(T[2] - S(2) * (M[1] * alpha[1]) - M[2] * alpha[0]));

    // N_j^ρ(k) = Σ_s C(k,s) α^(s)ᵀ d^(k−s)/dx^(k−s) [P φ]  (3.24).
    for (int j = 0; j < n; ++j) {
      N[j][0] = alpha[0].dot(Pphi[j][0]);
      if (K_ >= 1) N[j][1] = alpha[1].dot(Pphi[j][0]) + alpha[0].dot(Pphi[j][1]) / rho;
      if (K_ >= 2)
        N[j][2] = alpha[2].dot(Pphi[j][0]) + S(2) * alpha[1].dot(Pphi[j][1]) / rho +
                  alpha[0].dot(Pphi[j][2]) / (rho * rho);
    }
    return n;
  }

 private:
  struct Piece {
    S end;
    bool in_s;                        ///< a polynomial in s = 1 − r, else in r
    std::array<std::vector<S>, 3> c;  ///< d^k: the coefficients of t^(n−k), n = k..degree
  };

  /// φ^(k)(z), k ≤ K, by Horner on the piece that holds r = |z|.
  void window(const S& z, S* phi) const {
    using std::abs;
    const S r = abs(z);
    for (int k = 0; k <= K_; ++k) phi[k] = S(0);
    if (r > S(1) || (pb_.window.open() && r == S(1))) return;
    std::size_t p = 0;
    while (p + 1 < pieces_.size() && r > pieces_[p].end) ++p;
    const Piece& q = pieces_[p];
    const S t = q.in_s ? S(S(1) - r) : r;
    for (int k = 0; k <= K_; ++k) {
      S v(0);
      for (auto c = q.c[k].rbegin(); c != q.c[k].rend(); ++c) v = v * t + *c;
      const bool flip = (z < S(0) && k % 2 == 1) != (q.in_s && k % 2 == 1);
      phi[k] = flip ? S(-v) : v;
    }
  }

  const Problem<S>& pb_;
  int K_;
  std::vector<Piece> pieces_;
};

}  // namespace enrich::bench
