// The batch kernel's phases (batch_kernel.hpp), each written once for every
// scalar: the window values, the moments ν and the Hankel sequences of
// M^(k) (Lemma 3.2), the right-hand side of the α^(k) recursion (proof of
// Lemma 3.6), the LDLᵀ of M^(0) with its partial-pivoting LU fallback, the
// derivative coefficients β and (3.24), and, for hardware floats, the
// running-error bound η.
//
// Lanes. A hardware float takes the neighbour phases (window, moments,
// (3.24)) in blocks of lanes_of<S> = 4 neighbours with per-lane accumulators,
// and solves four points side by side: the LDLᵀ of a small M^(0) is one long
// chain of dependent operations (pivot, reciprocal, next pivot), so four
// points share its latency, and the compiler vectorises across lanes. MPFR
// and rationals take one lane: the same operations in the same order per
// value, written into a work space created once per chunk (inplace.hpp), so
// nothing is allocated per point or per operation. Where a phase needs
// scratch values, a hardware float keeps them in local arrays (what lets the
// compiler keep them in registers) and the other scalars in the work space;
// the phase's body is the same lambda over either storage.
#pragma once

#include "core/point_work.hpp"
#include "core/window_tables.hpp"
#include "model/basis_values.hpp"

#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace enrich::core::detail {

/// Lanes of the neighbour blocks and of the points solved side by side.
template <class S>
inline constexpr int lanes_of = std::is_floating_point_v<S> ? 4 : 1;

/// z_j and φ^(i)(z_j) of one point's neighbours, φ^(i)(z_j) at
/// phi[i · padded + j], padded to whole blocks of lanes_of<S> (padding lanes
/// get z = 2, outside the support, so φ = 0 and they add nothing). With
/// per-particle dilations ρ_j the window of particle j is w_j(z) =
/// φ(z ρ/ρ_j) in the basis variable z = (x − x_j)/ρ: u holds its argument
/// u_j = (x − x_j)/ρ_j, and phi[i] the z-derivatives (ρ/ρ_j)^i φ^(i)(u_j).
template <class S, int KK>
struct NeighbourValues {
  static constexpr int L = lanes_of<S>;
  explicit NeighbourValues(int stride)
      : padded((stride + L - 1) / L * L), z(static_cast<std::size_t>(padded)), u(z.size()),
        phi(static_cast<std::size_t>(padded) * (KK + 1)) {}
  const S& phi_at(int j, int i) const { return phi[static_cast<std::size_t>(i * padded + j)]; }
  int padded;
  std::vector<S> z, u, phi;
};

/// One point of a block: its neighbours, M^(k), T^(k), α^(k), and for
/// hardware floats M^(0)⁻¹ for the error bound. In the scaled basis M^(k) is
/// kept as Hankel sequences (ν, then M^(k)_ab = hankel[k][a + b]); in the
/// others (`general`) as full matrices, with the neighbours' basis vectors:
/// P_a^(t)(z_j) (z-unit derivatives, basis_values.hpp) and G_j^(s) =
/// d^s[P φ]/dz^s (z_j) at P, G[(j (KK+1) + t) (m+1) + a].
template <class S, int KK, int Cap>
struct Slot {
  Slot(int stride, int m1_, bool general) : V(stride), m1(m1_) {
    if (!general) return;
    P.resize(static_cast<std::size_t>(stride * (KK + 1) * m1));
    G.resize(P.size());
    gram.resize(static_cast<std::size_t>((KK + 1) * m1 * m1));
  }
  int lo = 0, n = 0, positive = 0;  ///< I_x^ρ = [lo, lo + n); windows with φ > 0
  bool singular = false;  ///< fewer than m + 1 windows positive: M(x) singular (Remark 2.3)
  NeighbourValues<S, KK> V;
  int m1;
  std::vector<S> P, G, gram;  ///< the general basis's vectors and M^(k)_ab at gram[(k (m+1) + a) (m+1) + b]
  std::size_t at(int j, int t, int a) const { return static_cast<std::size_t>((j * (KK + 1) + t) * m1 + a); }
  /// M^(k)_ab.
  template <bool General>
  const S& M(int k, int a, int b) const {
    if constexpr (General)
      return gram[static_cast<std::size_t>((k * m1 + a) * m1 + b)];
    else
      return hankel[k][a + b];
  }
  S hankel[max_derivative + 1][2 * Cap - 1];
  S T[max_derivative + 1][Cap], alpha[max_derivative + 1][Cap];
  S T_bound[max_derivative + 1][Cap];  ///< Σ of |terms| of T^(k) (with BatchOptions::error_bound or details)
  struct None {};
  std::conditional_t<std::is_floating_point_v<S>, S[Cap][Cap], None> inverse;  ///< M^(0)⁻¹ (error_bound)
};

/// z_j and φ^(i)(z_j) for the n neighbours from `xp`; returns how many have
/// φ > 0. Hardware floats evaluate both pieces of a window of at most two
/// pieces of degree ≤ 4 (WindowTables::branch_free) and select one,
/// branch-free, a block of lanes at a time; the other windows and scalars go
/// through WindowTables (the same Horner tables). `dil` (null with one ρ):
/// the neighbours' ρ_j, each window taken at u_j and scaled to z-derivatives.
/// `slope` (null unless the support moves with x): b = dε/dx of a
/// per-target support ε(x) with ρ = ε(x₀), where w_j(x) = φ((x − x_j)/ε(x))
/// has the z-derivatives φ′ g and φ″ g² − 2b φ′ g, g = 1 − b z_j.
template <class S, int KK, int Cap>
int window_values(const WindowTables<S>& w, const S& x, const S* xp, const S& rho, const S* dil, const S* slope,
                  int n, NeighbourValues<S, KK>& V, Work<S, Cap>& W) {
  using std::abs;
  constexpr int L = lanes_of<S>;
  const int nb = (n + L - 1) / L * L;
  S* z = V.z.data();
  S* phi = V.phi.data();
  if (dil)  // a loop of its own: the one-ρ loop below stays as it was
    for (int j = 0; j < n; ++j) {
      S& u = V.u[static_cast<std::size_t>(j)];
      InPlace<S>::sub(u, x, xp[j]);
      InPlace<S>::div(u, u, dil[j]);
    }
  for (int j = 0; j < n; ++j) {
    InPlace<S>::sub(z[j], x, xp[j]);
    InPlace<S>::div(z[j], z[j], rho);
  }
  for (int j = n; j < nb; ++j) z[j] = 2;
  if (dil) {
    for (int j = n; j < nb; ++j) V.u[static_cast<std::size_t>(j)] = 2;
    z = V.u.data();  // the windows' argument
  }
  if (!w.branch_free) {
    for (int j = 0; j < nb; ++j) w.template operator()<KK>(z[j], &phi[j], W.r, W.t, V.padded);
  } else if constexpr (std::is_floating_point_v<S>) {
    const auto& A = w.pieces.front();
    const auto& B = w.pieces.back();
    const S sa = A.in_s ? S(-1) : S(1), sb = B.in_s ? S(-1) : S(1);  // t = ±r + (0 or 1)
    const S oa = A.in_s ? S(1) : S(0), ob = B.in_s ? S(1) : S(0);
    for (int jb = 0; jb < nb; jb += L) {
      S r[L], ta[L], tb[L], sign[L];
      bool first[L], inside[L];
      for (int l = 0; l < L; ++l) {
        const S zz = z[jb + l];
        r[l] = abs(zz);
        ta[l] = sa * r[l] + oa;
        tb[l] = sb * r[l] + ob;
        sign[l] = zz < 0 ? S(-1) : S(1);
        first[l] = r[l] * 2 <= 1;
        inside[l] = r[l] <= 1;
      }
      for (int k = 0; k <= KK; ++k) {
        // d^k/dz^k = sign(z)^k d^k/dr^k, and d/dr = −d/ds on a piece in s.
        const S fa = k % 2 == 1 ? sa : S(1), fb = k % 2 == 1 ? sb : S(1);
        for (int l = 0; l < L; ++l) {
          S va = A.small[k][4], vb = B.small[k][4];
          for (int nn = 3; nn >= k; --nn) {  // Σ_n c_(k,n) t^(n−k)
            va = va * ta[l] + A.small[k][nn];
            vb = vb * tb[l] + B.small[k][nn];
          }
          const S v = first[l] ? S(fa * va) : S(fb * vb);
          const S signed_v = k % 2 == 1 ? S(sign[l] * v) : v;
          phi[k * V.padded + jb + l] = inside[l] ? signed_v : S(0);
        }
      }
    }
  }
  if (dil)  // d^i/dz^i φ(z ρ/ρ_j) = (ρ/ρ_j)^i φ^(i)(u_j)
    for (int j = 0; j < n; ++j) {
      InPlace<S>::div(W.u, rho, dil[j]);
      W.w = W.u;
      for (int i = 1; i <= KK; ++i) {
        InPlace<S>::mul(phi[i * V.padded + j], phi[i * V.padded + j], W.w);
        if (i < KK) InPlace<S>::mul(W.w, W.w, W.u);
      }
    }
  if constexpr (KK > 0)
    if (slope)
      for (int j = 0; j < n; ++j) {
        S& d1 = phi[V.padded + j];
        InPlace<S>::mul(W.u, *slope, z[j]);
        InPlace<S>::sub(W.u, S(1), W.u);  // g
        if constexpr (KK > 1) {
          S& d2 = phi[2 * V.padded + j];
          InPlace<S>::mul(d2, d2, W.u);
          InPlace<S>::mul(W.w, *slope, d1);
          InPlace<S>::add(W.w, W.w, W.w);  // 2b φ′
          InPlace<S>::sub(d2, d2, W.w);
          InPlace<S>::mul(d2, d2, W.u);    // (φ″ g − 2b φ′) g
        }
        InPlace<S>::mul(d1, d1, W.u);
      }
  int positive = 0;
  for (int j = 0; j < n; ++j) positive += phi[j] > 0;
  return positive;
}

/// The window moments ν_(i,k) = Σ_j φ^(i)(z_j) z_j^k, k < nm = 2m + 1 (NM at
/// compile time when known, else `nm_run`), into nu[i][k]: lane by lane,
/// the lanes' sums added pairwise at the end.
template <class S, int KK, int NM, int Cap>
void moments(int n, int nm_run, const NeighbourValues<S, KK>& V, Work<S, Cap>& W,
             S (&nu)[max_derivative + 1][2 * Cap - 1]) {
  constexpr int L = lanes_of<S>;
  const int nm = NM > 0 ? NM : nm_run;
  const int nb = (n + L - 1) / L * L;
  auto body = [&](auto&& acc, auto&& power) {  // acc(i, k, l): lane l's sum; power(l): φ^(i) z^k
    for (int i = 0; i <= KK; ++i)
      for (int k = 0; k < nm; ++k)
        for (int l = 0; l < L; ++l) acc(i, k, l) = 0;
    for (int jb = 0; jb < nb; jb += L)
      for (int i = 0; i <= KK; ++i) {
        for (int l = 0; l < L; ++l) power(l) = V.phi_at(jb + l, i);
        for (int k = 0; k < nm; ++k)
          for (int l = 0; l < L; ++l) {
            InPlace<S>::add(acc(i, k, l), acc(i, k, l), power(l));
            if (k + 1 < nm) InPlace<S>::mul(power(l), power(l), V.z[static_cast<std::size_t>(jb + l)]);
          }
      }
  };
  if constexpr (L == 1) {
    body([&](int i, int k, int) -> S& { return nu[i][k]; }, [&](int) -> S& { return W.w; });
  } else {
    static_assert(L == 4, "pairwise lane sums of four");
    S acc[KK + 1][NM > 0 ? NM : 2 * Cap - 1][L], power[L];
    body([&](int i, int k, int l) -> S& { return acc[i][k][l]; }, [&](int l) -> S& { return power[l]; });
    for (int i = 0; i <= KK; ++i)
      for (int k = 0; k < nm; ++k) nu[i][k] = (acc[i][k][0] + acc[i][k][1]) + (acc[i][k][2] + acc[i][k][3]);
  }
}

/// M^(k), k = 1..KK, as Hankel sequences from the moments, in place (k
/// descending, so every ν read is still a moment):
///   M^(k)_n = ρ^(−k) Σ_t C(k,t) (n)_t ν_(k−t, n−t)   (Lemma 3.2, Leibniz).
template <class S, int KK, int Cap>
[[gnu::always_inline]] inline void hankel_derivatives(S (&h)[max_derivative + 1][2 * Cap - 1], int nm, Work<S, Cap>& W) {
  for (int k = KK; k >= 1; --k)
    for (int nn = 0; nn < nm; ++nn) {
      S& hk = h[k][nn];  // t = 0: C(k,0) (n)_0 = 1
      for (int t = 1; t <= std::min(k, nn); ++t) W.ops.mul_add(hk, W.hankel_coef[k][t][nn], h[k - t][nn - t]);
      InPlace<S>::div(hk, hk, W.rho_pow[k]);
    }
}

/// The general basis: the neighbours' basis vectors P_j^(t) (basis_at),
/// G_j^(s) = Σ_t C(s,t) φ^(s−t)(z_j) P_j^(t) (Leibniz), and M^(k) by outer
/// products,
///   M^(k) = ρ^(−k) Σ_j Σ_t C(k,t) P_j^(t) (G_j^(k−t))ᵀ   (Lemma 3.2).
template <class S, int KK, int Cap>
void general_gram(Basis basis, const S& x, const S* xp, const S& rho, Slot<S, KK, Cap>& sl, Work<S, Cap>& W) {
  const int m1 = sl.m1;
  for (int j = 0; j < sl.n; ++j) {
    const Matrix<S> D = basis_at(basis, xp[j], x, rho, m1 - 1, KK);
    for (int t = 0; t <= KK; ++t)
      for (int a = 0; a < m1; ++a) sl.P[sl.at(j, t, a)] = D(a, t);
    for (int s = 0; s <= KK; ++s)
      for (int a = 0; a < m1; ++a) {
        S& g = sl.G[sl.at(j, s, a)];
        g = 0;
        for (int t = 0; t <= s; ++t) {
          InPlace<S>::mul(W.u, W.binomial[s][t], sl.V.phi_at(j, s - t));
          W.ops.mul_add(g, W.u, sl.P[sl.at(j, t, a)]);
        }
      }
  }
  for (int k = 0; k <= KK; ++k)
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b < m1; ++b) {
        S& v = sl.gram[static_cast<std::size_t>((k * m1 + a) * m1 + b)];
        v = 0;
        for (int j = 0; j < sl.n; ++j)
          for (int t = 0; t <= k; ++t) {
            InPlace<S>::mul(W.u, W.binomial[k][t], sl.P[sl.at(j, t, a)]);
            W.ops.mul_add(v, W.u, sl.G[sl.at(j, k - t, b)]);
          }
        InPlace<S>::div(v, v, W.rho_pow[k]);
      }
}

/// Entry a of the right-hand side T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s) of
/// the recursion (proof of Lemma 3.6) into `out`; `mv` is scratch.
template <bool General, class S, int KK, int Cap>
void recursion_rhs(S& out, S& mv, const Slot<S, KK, Cap>& sl, Work<S, Cap>& W, int k, int a, int m1) {
  out = sl.T[k][a];
  for (int s = 0; s < k; ++s) {  // Σ_{s<k}
    mv = 0;
    for (int c = 0; c < m1; ++c) W.ops.mul_add(mv, sl.template M<General>(k - s, a, c), sl.alpha[s][c]);
    W.ops.mul_sub(out, W.binomial[k][s], mv);
  }
}

/// α^(k) and, with `inverse`, M^(0)⁻¹ for the lanes of slots[0..count) by an
/// LDLᵀ without pivoting, side by side: F[a][b][l] holds the lower triangle
/// (unit L below the diagonal, D on it); inv_d, w, b and mv are scratch
/// (stack arrays for hardware floats, the work space's otherwise). solved[l]
/// is false where the lane is singular or a pivot was not positive.
template <bool General, class S, int M1, int KK, int Cap>
void ldlt_lanes(auto& F, auto& inv_d, auto& w, auto& b, auto& mv, bool (&solved)[lanes_of<S>],
                std::vector<Slot<S, KK, Cap>>& slots, int count, int m1_run, Work<S, Cap>& W, bool inverse) {
  constexpr int L = lanes_of<S>;
  const int m1 = M1 > 0 ? M1 : m1_run;
  for (int l = 0; l < L; ++l) {
    const bool used = l < count && !slots[static_cast<std::size_t>(l)].singular;
    solved[l] = used;
    for (int a = 0; a < m1; ++a)
      for (int c = 0; c <= a; ++c)
        if (used)
          F[a][c][l] = slots[static_cast<std::size_t>(l)].template M<General>(0, a, c);
        else
          F[a][c][l] = a == c ? 1 : 0;
  }
  for (int j = 0; j < m1; ++j) {
    for (int k = 0; k < j; ++k)
      for (int l = 0; l < L; ++l) {
        InPlace<S>::mul(w[k][l], F[j][k][l], F[k][k][l]);  // L(j,k) D(k)
        W.ops.mul_sub(F[j][j][l], F[j][k][l], w[k][l]);
      }
    for (int l = 0; l < L; ++l) {
      const S& d = F[j][j][l];
      solved[l] = solved[l] && d > 0;
      InPlace<S>::div(inv_d[j][l], W.one, d > 0 ? d : W.one);
    }
    for (int i = j + 1; i < m1; ++i)
      for (int l = 0; l < L; ++l) {
        S& v = F[i][j][l];
        for (int k = 0; k < j; ++k) W.ops.mul_sub(v, F[i][k][l], w[k][l]);
        InPlace<S>::mul(v, v, inv_d[j][l]);
      }
  }
  // L D Lᵀ y = b in place, every lane.
  auto solve_in_place = [&] {
    for (int i = 1; i < m1; ++i)
      for (int c = 0; c < i; ++c)
        for (int l = 0; l < L; ++l) W.ops.mul_sub(b[i][l], F[i][c][l], b[c][l]);
    for (int i = 0; i < m1; ++i)
      for (int l = 0; l < L; ++l) InPlace<S>::mul(b[i][l], b[i][l], inv_d[i][l]);
    for (int i = m1 - 2; i >= 0; --i)
      for (int c = i + 1; c < m1; ++c)
        for (int l = 0; l < L; ++l) W.ops.mul_sub(b[i][l], F[c][i][l], b[c][l]);
  };
  for (int k = 0; k <= KK; ++k) {
    for (int a = 0; a < m1; ++a)
      for (int l = 0; l < L; ++l)
        recursion_rhs<General>(b[a][l], mv, slots[static_cast<std::size_t>(l < count ? l : 0)], W, k, a, m1);
    solve_in_place();
    for (int l = 0; l < count; ++l)
      for (int a = 0; a < m1; ++a) slots[static_cast<std::size_t>(l)].alpha[k][a] = b[a][l];
  }
  if constexpr (std::is_floating_point_v<S>)
    for (int c = 0; inverse && c < m1; ++c) {
      for (int a = 0; a < m1; ++a)
        for (int l = 0; l < L; ++l) b[a][l] = S(a == c);
      solve_in_place();
      for (int l = 0; l < count; ++l)
        for (int a = 0; a < m1; ++a) slots[static_cast<std::size_t>(l)].inverse[a][c] = b[a][l];
    }
}

/// α^(k) and, with `inverse`, M^(0)⁻¹ of one slot by Eigen's decompositions:
/// partial-pivoting LU, or (weighted_qr, floating scalars) the column-pivoting
/// QR of the weighted Vandermonde rows √φ_j P(z_j)ᵀ, whose RᵀR is M^(0).
template <bool General, class S, int KK, int Cap>
void solve_by_decomposition(Slot<S, KK, Cap>& sl, int m1, Work<S, Cap>& W, bool inverse, Factorisation f) {
  using std::sqrt;
  using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  Mat M0(m1, m1);
  for (int a = 0; a < m1; ++a)
    for (int c = 0; c < m1; ++c) M0(a, c) = sl.template M<General>(0, a, c);
  const Eigen::PartialPivLU<Mat> lu(M0);
  std::function<Vec(const Vec&)> solve = [&](const Vec& r) { return Vec(lu.solve(r)); };
  std::optional<Eigen::ColPivHouseholderQR<Mat>> qr;
  if constexpr (!is_exact_v<S>) {
    if (f == Factorisation::weighted_qr) {
      Mat Wq(sl.n, m1);  // rows √φ_j P(z_j)ᵀ
      for (int j = 0; j < sl.n; ++j) {
        const S root = sqrt(sl.V.phi_at(j, 0));
        S power = 1;
        for (int a = 0; a < m1; ++a) {
          Wq(j, a) = root * (General ? sl.P[sl.at(j, 0, a)] : power);
          power *= sl.V.z[static_cast<std::size_t>(j)];
        }
      }
      qr.emplace(Wq);
      solve = [&](const Vec& r) {
        const auto R = qr->matrixR().topLeftCorner(m1, m1).template triangularView<Eigen::Upper>();
        Vec y = qr->colsPermutation().transpose() * r;
        R.transpose().solveInPlace(y);
        R.solveInPlace(y);
        return Vec(qr->colsPermutation() * y);
      };
    }
  }
  Vec rhs(m1);
  for (int k = 0; k <= KK; ++k) {
    for (int a = 0; a < m1; ++a) recursion_rhs<General>(rhs(a), W.v, sl, W, k, a, m1);
    const Vec y = solve(rhs);
    for (int a = 0; a < m1; ++a) sl.alpha[k][a] = y(a);
  }
  if constexpr (std::is_floating_point_v<S>)
    if (inverse) {
      const Mat inv = lu.inverse();
      for (int a = 0; a < m1; ++a)
        for (int c = 0; c < m1; ++c) sl.inverse[a][c] = inv(a, c);
    }
}

/// α^(k) of the recursion for slots[0..count), side by side, by the
/// factorisation `f`. ldlt: an LDLᵀ without pivoting per lane (M^(0) is
/// symmetric positive definite when regular, Remark 2.3); a lane whose pivot
/// is not positive is redone with Eigen's partial-pivoting LU and flagged in
/// `pivoted`. lu and weighted_qr solve every lane by Eigen's decompositions.
/// Singular slots are skipped. With `inverse` (hardware floats), M^(0)⁻¹ as
/// well: from the same LDLᵀ, column by column, or from an LU.
template <class S, int M1, int KK, int Cap, bool General>
void solve_slots(bool (&pivoted)[lanes_of<S>], std::vector<Slot<S, KK, Cap>>& slots, int count, int m1_run,
                 Work<S, Cap>& W, bool inverse, Factorisation f) {
  constexpr int L = lanes_of<S>;
  const int m1 = M1 > 0 ? M1 : m1_run;
  bool solved[L];  // by the LDLᵀ
  if (f == Factorisation::ldlt) {
    if constexpr (std::is_floating_point_v<S>) {
      S F[Cap][Cap][L], inv_d[Cap][L], w[Cap][L], b[Cap][L], mv;
      ldlt_lanes<General, S, M1>(F, inv_d, w, b, mv, solved, slots, count, m1, W, inverse);
    } else {
      ldlt_lanes<General, S, M1>(W.solve.F, W.solve.inv_d, W.solve.w, W.solve.b, W.v, solved, slots, count, m1, W,
                                 inverse);
    }
  } else {
    for (int l = 0; l < L; ++l) solved[l] = false;
  }
  for (int l = 0; l < count; ++l) {
    Slot<S, KK, Cap>& sl = slots[static_cast<std::size_t>(l)];
    pivoted[l] = f == Factorisation::ldlt && !solved[l] && !sl.singular;
    if (!solved[l] && !sl.singular) solve_by_decomposition<General>(sl, m1, W, inverse, f);
  }
}

/// β_(s,t),a = (a+t)_t α^(s)_(a+t), the coefficients of q_s^(t) (3.24), into W.beta.
template <class S, int KK, int Cap>
void derivative_coefficients(const Slot<S, KK, Cap>& sl, Work<S, Cap>& W, int m1) {
  for (int s = 0; s <= KK; ++s)
    for (int t = 1; t <= KK - s; ++t)
      for (int a = 0; a + t < m1; ++a) {
        W.beta[s][t][a] = falling(a + t, t);
        InPlace<S>::mul(W.beta[s][t][a], W.beta[s][t][a], sl.alpha[s][a + t]);
      }
}

/// (3.24) for the slot's n neighbours into Nq[j (KK+1) + k], with
/// q_s^(t)(z_j) by Horner over α^(s) (t = 0) or β_(s,t) (W.beta):
///   d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) Σ_t C(k−s,t) φ^(k−s−t)(z_j) q_s^(t)(z_j).
template <class S, int KK, int M1, int Cap>
void shapes(const Slot<S, KK, Cap>& sl, int m_run, Work<S, Cap>& W, S* Nq) {
  constexpr int L = lanes_of<S>;
  const int m = M1 > 0 ? M1 - 1 : m_run;
  const int n = sl.n, nb = (n + L - 1) / L * L;
  const NeighbourValues<S, KK>& V = sl.V;
  // One block of lanes from neighbour jb: q(s, t, l), v(l), u(l) are
  // scratch, out(l, k) receives lane l's d^k N/dx^k.
  auto block = [&](int jb, auto&& q, auto&& v, auto&& u, auto&& out) {
    for (int s = 0; s <= KK; ++s)
      for (int t = 0; t <= KK - s; ++t) {
        const S* c = t == 0 ? sl.alpha[s] : W.beta[s][t];
        for (int l = 0; l < L; ++l) {
          S& h = q(s, t, l);
          if (t > m) {  // the t-th derivative of a degree-m polynomial (m < K in MLS mode)
            h = 0;  // q_s^(t) = 0
            continue;
          }
          h = c[m - t];
          for (int a = m - t - 1; a >= 0; --a) W.ops.mul_add_to(h, h, V.z[static_cast<std::size_t>(jb + l)], c[a]);
        }
      }
    for (int k = 0; k <= KK; ++k)
      for (int l = 0; l < L; ++l) {
        S& N = out(l, k);
        N = 0;
        for (int s = 0; s <= k; ++s) {
          InPlace<S>::mul(v(l), V.phi_at(jb + l, k - s), q(s, 0, l));  // t = 0
          for (int t = 1; t <= k - s; ++t) {
            InPlace<S>::mul(u(l), V.phi_at(jb + l, k - s - t), q(s, t, l));
            W.ops.mul_add(v(l), W.binomial[k - s][t], u(l));
          }
          W.ops.mul_add(N, W.coef[k][s], v(l));
        }
      }
  };
  if constexpr (L == 1) {
    for (int j = 0; j < n; ++j)
      block(
          j, [&](int s, int t, int) -> S& { return W.q[s][t]; }, [&](int) -> S& { return W.v; },
          [&](int) -> S& { return W.u; }, [&](int, int k) -> S& { return Nq[j * (KK + 1) + k]; });
  } else {
    for (int jb = 0; jb < nb; jb += L) {
      S q[KK + 1][KK + 1][L], v[L], u[L], N[KK + 1][L];
      block(
          jb, [&](int s, int t, int l) -> S& { return q[s][t][l]; }, [&](int l) -> S& { return v[l]; },
          [&](int l) -> S& { return u[l]; }, [&](int l, int k) -> S& { return N[k][l]; });
      for (int l = 0; l < L && jb + l < n; ++l)
        for (int k = 0; k <= KK; ++k) Nq[(jb + l) * (KK + 1) + k] = N[k][l];
    }
  }
}

/// (3.24) in the general basis: d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) α^(s)ᵀ G_j^(k−s).
template <class S, int KK, int Cap>
void shapes_general(const Slot<S, KK, Cap>& sl, Work<S, Cap>& W, S* Nq) {
  for (int j = 0; j < sl.n; ++j)
    for (int k = 0; k <= KK; ++k) {
      S& N = Nq[j * (KK + 1) + k];
      N = 0;
      for (int s = 0; s <= k; ++s) {
        W.v = 0;
        for (int a = 0; a < sl.m1; ++a) W.ops.mul_add(W.v, sl.alpha[s][a], sl.G[sl.at(j, k - s, a)]);
        W.ops.mul_add(N, W.coef[k][s], W.v);
      }
    }
}

/// Bounds (in ε) of the residuals r^(k) of the α^(k) solves, the input and
/// rounding errors error_bound carries: those of T^(k) (T_bound), of
/// M α^(k) (the solve's backward error and M's own) and of the products
/// M^(k−s) α^(s) of the recursion's right-hand side:
///   res^(k) = T_bound^(k) + |M| |α^(k)| + Σ_{s<k} C(k,s) |M^(k−s)| |α^(s)|.
template <bool General, class S, int KK, int Cap>
void residual_bounds(const Slot<S, KK, Cap>& sl, const Work<S, Cap>& W, int m1, S (&res)[KK + 1][Cap]) {
  using std::abs;
  for (int k = 0; k <= KK; ++k)
    for (int a = 0; a < m1; ++a) {
      S t = sl.T_bound[k][a];
      for (int b = 0; b < m1; ++b) t += abs(sl.template M<General>(0, a, b)) * abs(sl.alpha[k][b]);
      for (int s = 0; s < k; ++s) {
        S u = 0;
        for (int b = 0; b < m1; ++b) u += abs(sl.template M<General>(k - s, a, b)) * abs(sl.alpha[s][b]);
        t += W.binomial[k][s] * u;
      }
      res[k][a] = t;
    }
}

/// The largest bound(j, k) over a slot's neighbours, per k, as a bound
/// computes them (error_bound, cheap_error_bound); a NaN or ±inf bound (M
/// singular in S: a zero pivot) is remembered, since std::max would skip it.
template <class S, int KK>
struct WorstBound {
  S value[KK + 1] = {};
  bool finite = true;
  void add(int k, const S& d) {
    if (!(d <= std::numeric_limits<S>::max()))
      finite = false;
    else
      value[k] = std::max(value[k], d);
  }
};

/// η = max_k max_j bound(j, k) / ‖N^(k)‖∞ over one slot's n neighbours
/// (k with N^(k) = 0 skipped: nothing to lose), the bounds' normwise
/// measure; a NaN or ±inf value or bound makes η infinite (`v <= max` fails
/// on NaN, which std::max alone would skip). The values are checked first:
/// a NaN N_j^ρ makes its bound NaN too, so this is the guard a test reaches
/// (tests/mutation, eta-nan).
template <class S, int KK>
S normwise_eta(int n, const S* Nq, const WorstBound<S, KK>& bounds) {
  using std::abs;
  constexpr S huge = std::numeric_limits<S>::max();
  S eta = 0;
  for (int k = 0; k <= KK; ++k) {
    S scale = 0;
    for (int j = 0; j < n; ++j) {
      const S v = abs(Nq[j * (KK + 1) + k]);
      if (!(v <= huge)) return std::numeric_limits<S>::infinity();
      scale = std::max(scale, v);
    }
    if (!(scale > 0)) continue;
    const S worst = bounds.value[k];
    eta = std::max(eta, S(worst / scale));
  }
  if (!bounds.finite) return std::numeric_limits<S>::infinity();
  return std::isfinite(eta) ? eta : std::numeric_limits<S>::infinity();
}

/// The first-order running-error bound η (in units of ε) on the normwise
/// error of N, for one solved slot whose N_j^ρ(k) are at Nq. To first order
/// the error of N is a linear function of the residuals r^(s) of the α^(s)
/// solves, |r^(s)| ≤ res^(s) (residual_bounds), propagated through the
/// recursion (Higham §7.2, Skeel):
///   δα^(s) = M⁻¹ (r^(s) − Σ_{u<s} C(s,u) M^(s−u) δα^(u)),
/// so with the adjoint vectors of d^k N_j^ρ/dx^k (M^(k) symmetric)
///   λ_k = M⁻¹ g_k,  λ_s = M⁻¹ (g_s − Σ_{s<u≤k} C(u,s) M^(u−s) λ_u),
///   g_s = C(k,s) ρ^(s−k) G_j^(k−s),
/// δN_j^(k) = Σ_s λ_sᵀ r^(s) + the rounding of (3.24) itself. The adjoints
/// of every k are multiples of K + 1 vectors per neighbour, λ_s = C(k,s)
/// μ_(k−s) with
///   μ_r = M⁻¹ (ρ^(−r) G_j^(r) − Σ_{1≤v≤r} C(r,v) M^(v) μ_(r−v))
/// (induction on k − s, with C(u,s) C(k,u) = C(k,s) C(k−s,u−s)): μ_r is
/// d^r/dx^r of M⁻¹ G_j, as α^(r) is of M⁻¹ T. So
///   |δN_j^(k)| ≤ Σ_s C(k,s) |μ_(k−s)|ᵀ res^(s) + Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |G_j^(k−s)|,
///   η = max_k max_j |δN_j^(k)| / ‖N^(k)‖∞ (normwise_eta),
/// K + 1 solves and K(K+1)/2 products with M^(v) per neighbour for all k
/// (at K = 2, 6 products instead of the 10 of λ per k), with G_j^(r) =
/// d^r[P φ]/dz^r (z_j) = Σ_t C(r,t) φ^(r−t)(z_j) P^(t)(z_j) (Leibniz) and
/// |G_j^(r)| termwise in the last sum; in the general basis G_j is the
/// slot's. The triangle inequality is applied once, at the end, not at every
/// step of the recursion (e^(k) = |M⁻¹| (res^(k) + Σ_s C(k,s) |M^(k−s)| e^(s))
/// would ignore that errors of α along M's small eigenvectors hardly reach
/// N_j^ρ: the particles' P(z_j) hardly see them), so it is never larger than
/// that form and certifies many more points in double (the count is
/// asserted in tests/test_fast_batch.cpp). μ comes from the computed M⁻¹
/// (relative error O(κ ε): second order).
template <bool General, int M1, class S, int KK, int Cap>
S error_bound(const Slot<S, KK, Cap>& sl, const Work<S, Cap>& W, int m, const S* Nq, const S (&res)[KK + 1][Cap]) {
  using std::abs;
  constexpr int L = lanes_of<S>;  // neighbours side by side: they share M⁻¹, M^(k) and res
  const int m1 = M1 > 0 ? M1 : m + 1;  // compile-time where the kernel has it: the products unroll
  const int n = sl.n, nb = (n + L - 1) / L * L;
  WorstBound<S, KK> worst;
  for (int jb = 0; jb < nb; jb += L) {
    // G_j^(r) and its termwise |G_j^(r)|, r ≤ KK, once per neighbour (padding
    // lanes: φ = 0, so G = 0 and their bounds are not kept).
    S G[KK + 1][Cap][L], Gabs[KK + 1][Cap][L];
    if constexpr (General) {
      for (int r = 0; r <= KK; ++r)
        for (int a = 0; a < m1; ++a)
          for (int l = 0; l < L; ++l) {
            G[r][a][l] = jb + l < n ? sl.G[sl.at(jb + l, r, a)] : S(0);
            Gabs[r][a][l] = abs(G[r][a][l]);
          }
    } else {  // Leibniz: Σ_t C(r,t) (a)_t φ^(r−t)(z_j) z_j^(a−t) (hankel_coef = C(r,t) (a)_t)
      S power[Cap][L];  // z_j^a
      for (int l = 0; l < L; ++l) power[0][l] = 1;
      for (int a = 1; a < m1; ++a)
        for (int l = 0; l < L; ++l) power[a][l] = power[a - 1][l] * sl.V.z[static_cast<std::size_t>(jb + l)];
      for (int r = 0; r <= KK; ++r)
        for (int a = 0; a < m1; ++a)
          for (int l = 0; l < L; ++l) {
            S g = 0, ga = 0;
            for (int t = 0; t <= r && t <= a; ++t) {
              const S term = W.hankel_coef[r][t][a] * sl.V.phi_at(jb + l, r - t) * power[a - t][l];
              g += term;
              ga += abs(term);
            }
            G[r][a][l] = g;
            Gabs[r][a][l] = ga;
          }
    }
    // μ_r, r = 0..KK, and the sums |μ_r|ᵀ res^(s) for r + s ≤ KK.
    S mu[KK + 1][Cap][L], dot[KK + 1][KK + 1][L];
    for (int r = 0; r <= KK; ++r) {
      S rhs[Cap][L];
      for (int a = 0; a < m1; ++a)
        for (int l = 0; l < L; ++l) rhs[a][l] = W.coef[r][0] * G[r][a][l];  // C(r,0) ρ^(−r) = ρ^(−r)
      for (int v = 1; v <= r; ++v)
        for (int a = 0; a < m1; ++a) {
          S mv[L] = {};
          for (int b = 0; b < m1; ++b)
            for (int l = 0; l < L; ++l) mv[l] += sl.template M<General>(v, a, b) * mu[r - v][b][l];
          for (int l = 0; l < L; ++l) rhs[a][l] -= W.binomial[r][v] * mv[l];
        }
      for (int a = 0; a < m1; ++a) {
        S x[L] = {};
        for (int b = 0; b < m1; ++b)
          for (int l = 0; l < L; ++l) x[l] += sl.inverse[a][b] * rhs[b][l];
        for (int l = 0; l < L; ++l) mu[r][a][l] = x[l];
      }
      for (int s = 0; r + s <= KK; ++s)
        for (int l = 0; l < L; ++l) {
          dot[r][s][l] = 0;
          for (int a = 0; a < m1; ++a) dot[r][s][l] += abs(mu[r][a][l]) * res[s][a];
        }
    }
    for (int k = 0; k <= KK; ++k) {
      S d[L] = {};
      for (int s = 0; s <= k; ++s) {
        S rounding[L] = {};
        for (int a = 0; a < m1; ++a)
          for (int l = 0; l < L; ++l) rounding[l] += abs(sl.alpha[s][a]) * Gabs[k - s][a][l];
        for (int l = 0; l < L; ++l) d[l] += W.binomial[k][s] * dot[k - s][s][l] + W.coef[k][s] * rounding[l];
      }
      for (int l = 0; l < L && jb + l < n; ++l) worst.add(k, d[l]);
    }
  }
  return normwise_eta<S, KK>(n, Nq, worst);
}

/// A cheaper upper bound of error_bound's, the kernel's first filter: the
/// adjoints μ_r are linear in the neighbour's G_j^(v),
///   μ_r = Σ_{v≤r} B_(r,v) G_j^(v),  B_(r,r) = ρ^(−r) M⁻¹,
///   B_(r,v) = −Σ_{1≤w≤r−v} C(r,w) M⁻¹ M^(w) B_(r−w,v)  (v < r),
/// (error_bound's recursion for μ, read off per G_j^(v)), so with absolute
/// values taken before the sum over the neighbours,
///   |δN_j^(k)| ≤ Σ_{v≤k} |G_j^(v)|ᵀ e_(k,v),
///   e_(k,v) = Σ_{s≤k−v} C(k,s) |B_(k−s,v)|ᵀ res^(s) + C(k,k−v) ρ^(−v) |α^(k−v)|,
/// once per point (the K products M⁻¹ M^(w) and r − v more for each
/// B_(r,v): six matrix products at K = 2, instead of K + 1 solves with M⁻¹
/// per neighbour), and per neighbour, in the scaled basis,
/// |G_j^(v)|_a ≤ Σ_t C(v,t) (a)_t |φ^(v−t)(z_j)| |z_j|^(a−t) (error_bound's
/// termwise |G|): (K + 1)(K + 2)/2 polynomials in |z_j| with the point's
/// coefficients. It is never below error_bound (Σ_a |(B g)_a|
/// r_a ≤ Σ_b |g_b| (|B|ᵀ r)_b), so where it is within the threshold so is
/// error_bound, which the kernel computes only where this one is not (the
/// kernel tries this one first at K = 0 and at compile-time sizes of m). At
/// K = 0, e = |α| + |M⁻¹| res (M⁻¹ symmetric: its rows for its columns, as
/// in every B_(r,r)). The share of points it leaves to error_bound is
/// asserted in tests/test_fast_batch.cpp.
template <bool General, int M1, class S, int KK, int Cap>
S cheap_error_bound(const Slot<S, KK, Cap>& sl, const Work<S, Cap>& W, int m, const S* Nq,
                    const S (&res)[KK + 1][Cap]) {
  using std::abs;
  constexpr int L = lanes_of<S>;
  const int m1 = M1 > 0 ? M1 : m + 1;  // compile-time where the kernel has it, as in error_bound
  const int n = sl.n, nb = (n + L - 1) / L * L;
  // e[k][v][b]; for v < r, B[r][v] and X[w] = M⁻¹ M^(w).
  S e[KK + 1][KK + 1][Cap], X[KK + 1][Cap][Cap], B[KK + 1][KK + 1][Cap][Cap];
  for (int w = 1; w <= KK; ++w)
    for (int a = 0; a < m1; ++a) {
      for (int b = 0; b < m1; ++b) X[w][a][b] = 0;
      for (int c = 0; c < m1; ++c)
        for (int b = 0; b < m1; ++b) X[w][a][b] += sl.inverse[a][c] * sl.template M<General>(w, c, b);
    }
  // B_(r,r) as the recursion reads it (r < K; e below takes ρ^(−r) |M⁻¹| itself).
  for (int r = 0; r < KK; ++r)
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b < m1; ++b) B[r][r][a][b] = W.coef[r][0] * sl.inverse[a][b];
  for (int r = 1; r <= KK; ++r)
    for (int v = r - 1; v >= 0; --v)
      for (int a = 0; a < m1; ++a) {
        S t[Cap] = {};  // row a of −B[r][v], a row of B[r − w][v] at a time
        for (int w = 1; w <= r - v; ++w)
          for (int c = 0; c < m1; ++c) {
            const S f = W.binomial[r][w] * X[w][a][c];
            for (int b = 0; b < m1; ++b) t[b] += f * B[r - w][v][c][b];
          }
        for (int b = 0; b < m1; ++b) B[r][v][a][b] = -t[b];
      }
  for (int k = 0; k <= KK; ++k)
    for (int v = 0; v <= k; ++v)
      for (int b = 0; b < m1; ++b) {
        S t = W.coef[k][k - v] * abs(sl.alpha[k - v][b]);
        for (int s = 0; s <= k - v; ++s) {
          const int r = k - s;
          S u = 0;
          if (r == v) {
            for (int a = 0; a < m1; ++a) u += abs(sl.inverse[b][a]) * res[s][a];
            u *= W.coef[r][0];
          } else {
            for (int a = 0; a < m1; ++a) u += abs(B[r][v][a][b]) * res[s][a];
          }
          t += W.binomial[k][s] * u;
        }
        e[k][v][b] = t;
      }
  // Scaled basis: d_k(z_j) = Σ_i |φ^(i)(z_j)| F_(k,i)(|z_j|), with
  // F_(k,i)[a] = Σ_t C(i+t,t) (a+t)_t e_(k,i+t)[a+t].
  S F[KK + 1][KK + 1][Cap];
  if constexpr (!General)
    for (int k = 0; k <= KK; ++k)
      for (int i = 0; i <= k; ++i)
        for (int a = 0; a < m1; ++a) {
          S t = 0;
          for (int tt = 0; i + tt <= k && a + tt < m1; ++tt) t += W.hankel_coef[i + tt][tt][a + tt] * e[k][i + tt][a + tt];
          F[k][i][a] = t;
        }
  WorstBound<S, KK> worst;
  for (int jb = 0; jb < nb; jb += L) {
    S d[KK + 1][L] = {};
    if constexpr (General) {
      for (int l = 0; l < L && jb + l < n; ++l)
        for (int k = 0; k <= KK; ++k)
          for (int v = 0; v <= k; ++v)
            for (int a = 0; a < m1; ++a) d[k][l] += e[k][v][a] * abs(sl.G[sl.at(jb + l, v, a)]);
    } else {
      S z[L];
      for (int l = 0; l < L; ++l) z[l] = abs(sl.V.z[static_cast<std::size_t>(jb + l)]);
      for (int k = 0; k <= KK; ++k)
        for (int i = 0; i <= k; ++i) {
          S h[L] = {};
          for (int a = m1 - 1; a >= 0; --a)
            for (int l = 0; l < L; ++l) h[l] = h[l] * z[l] + F[k][i][a];  // Horner in |z_j|, the lanes side by side
          for (int l = 0; l < L; ++l) d[k][l] += h[l] * abs(sl.V.phi_at(jb + l, i));
        }
    }
    for (int k = 0; k <= KK; ++k)
      for (int l = 0; l < L && jb + l < n; ++l) worst.add(k, d[k][l]);
  }
  return normwise_eta<S, KK>(n, Nq, worst);
}

}  // namespace enrich::core::detail
