// The batch kernel of batch_evaluator.hpp and the evaluator's members, one template over the scalar S
// (double, Mpfr, Rational), m + 1 = M1 (a compile-time size, or 0 for "set at
// run time") and the highest derivative KK ≤ 2.
//
// The mathematics is evaluate()'s (enrichment.hpp); what changes is how much
// of it is computed. In 1D with the scaled basis P(z) = (1, z, …, z^m),
// z_j = (x − x_j)/ρ, the Gram matrix of (2.8) is a Hankel matrix,
//     M^(0)_ab = Σ_j φ_j z_j^(a+b),
// and by Lemma 3.2 and Leibniz's rule so are its derivatives,
//     M^(k)_ab = ρ^(−k) Σ_j d^k/dz^k [φ z^(a+b)](z_j)
//              = ρ^(−k) Σ_t C(k,t) (n)_t ν_(k−t, n−t),   n = a + b,
// with the window moments ν_(i,n) = Σ_j φ^(i)(z_j) z_j^n and (n)_t the falling
// factorial. So a point costs (K+1)(2m+1) multiply-adds per neighbour for all
// of M, M', M'' instead of (K+1)(K+2)/2 outer products of size (m+1)².
// Likewise (3.24) needs α^(s)ᵀ P^(t)(z_j) = q_s^(t)(z_j) for the polynomial
// q_s(z) = Σ_a α^(s)_a z^a, one Horner sweep of degree m − t, so
//     d^k N_j^ρ/dx^k = Σ_s C(k,s) ρ^(s−k) Σ_t C(k−s,t) φ^(k−s−t)(z_j) q_s^(t)(z_j).
// T^(k) is evaluate()'s: zero for r ≤ p (Lemma 3.4), the product form of
// S_(r,0) for k = 0 (remainder_product.hpp), the direct sum of (2.7) for k ≥ 1.
// α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)] (proof of Lemma 3.6) with
// an unpivoted LDLᵀ of the symmetric positive definite M^(0) (Remark 2.3),
// Eigen's partial-pivoting LU if a pivot is not positive (round-off only: in
// exact arithmetic every pivot of a regular M^(0) is positive).
//
// All work space lives in one Work object per chunk of points and every
// operation in the loops writes into it (inplace.hpp): no heap allocation per
// point or, for MPFR and GMP, per operation.
#pragma once

#include "enrichment.hpp"  // SingularGram
#include "fast/batch_evaluator.hpp"
#include "fast/exact_moments.hpp"
#include "fast/inplace.hpp"
#include "problem.hpp"
#include "scalar.hpp"
#include "window.hpp"

#include "errors.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <exception>
#include <thread>
#include <type_traits>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich::fast {

namespace detail {

inline constexpr int capacity = max_consistency + 1;  // m + 1 ≤ 13
inline constexpr int moments = 2 * max_consistency + 1;  // z^0 … z^(2m)

inline long binom(int n, int k) {
  long c = 1;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}
inline long falling(int n, int t) {
  long f = 1;
  for (int i = 0; i < t; ++i) f *= n - i;
  return f;
}
/// v ← c·v for a small integer c, skipped when c = 1.
template <class S>
void scale(S& v, long c) {
  if (c != 1) v *= c;
}

/// φ^(k)(z), k = 0..KK, by the piecewise Horner scheme of Window::derivatives
/// with its coefficient tables n!/(n−k)! c_n built once in S (the same
/// roundings of the same rationals, so the same φ^(k) in every scalar).
template <class S>
struct WindowTables {
  struct Piece {
    bool in_s = false;
    int top = 4;  // highest n with c_n ≠ 0
    S c[max_derivative + 1][5];
  };
  explicit WindowTables(const Window& w) : window(w) {
    fill(inner, enrich::detail::cubic_inner);
    fill(outer, enrich::detail::cubic_outer);
    fill(quartic, enrich::detail::quartic);
  }
  static void fill(Piece& t, const enrich::detail::Piece& piece) {
    t.in_s = piece.in_s;
    while (t.top > 0 && piece.c[t.top][0] == 0) --t.top;
    for (int k = 0; k <= max_derivative; ++k)
      for (int n = 0; n < 5; ++n)
        t.c[k][n] = n < k ? S(0) : S(piece.c[n][0] * falling(n, k)) / S(piece.c[n][1]);
  }

  /// φ^(k)(z) for k ≤ KK into out[0..KK]; `r`, `t` are scratch.
  template <int KK>
  void operator()(const S& z, S* out, S& r, S& t) const {
    using std::abs;
    r = abs(z);
    if (r > 1) {
      for (int k = 0; k <= KK; ++k) out[k] = 0;
      return;
    }
    if (window.kind() == WindowKind::gaussian) {
      window.derivatives(z, KK, out);
      return;
    }
    InPlace<S>::add(t, r, r);
    const Piece& pc = window.kind() == WindowKind::quartic_spline ? quartic : (t <= 1) ? inner : outer;
    if (pc.in_s) {
      t = 1;
      t -= r;
    } else {
      t = r;
    }
    const bool negative = z < 0;
    for (int k = 0; k <= KK; ++k) {
      S& v = out[k];
      if (k > pc.top) {
        v = 0;
        continue;
      }
      v = pc.c[k][pc.top];
      for (int n = pc.top - 1; n >= k; --n) {
        InPlace<S>::mul(v, v, t);
        v += pc.c[k][n];
      }
      if ((negative && k % 2 == 1) != (pc.in_s && k % 2 == 1)) InPlace<S>::neg(v);
    }
  }

  const Window& window;
  Piece inner, outer, quartic;
};

/// One chunk's work space: every S the kernel writes, created once.
template <class S>
struct Work {
  Work(int stride, int K)
      : z(static_cast<std::size_t>(stride)), phi(static_cast<std::size_t>(stride) * (K + 1)) {}
  std::vector<S> z, phi;                            // z_j, φ^(i)(z_j) per neighbour
  S power[moments], nu[max_derivative + 1][moments];  // powers (scratch); ν_(i,n)
  S hankel[max_derivative + 1][moments];            // M^(k)_ab = hankel[k][a + b], k ≥ 1
  S F[capacity][capacity];                          // LDLᵀ of M^(0), lower triangle
  S ldl_w[capacity], inv_d[capacity];
  S T[max_derivative + 1][capacity], alpha[max_derivative + 1][capacity];
  S q[max_derivative + 1][max_derivative + 1];      // q_s^(t)(z_j)
  S lagrange[max_fe_order + 1][max_derivative + 1];  // d^k N_l^h/dx^k (T, k ≥ 1)
  S h[capacity], rho_pow[max_derivative + 1], coef[max_derivative + 1][max_derivative + 1];
  // Integer factors as scalars, built once: C(k,t) (n)_t of the Hankel
  // sequences, C(k,t), and the derivative coefficients β_(s,t) of q_s^(t).
  S hankel_coef[max_derivative + 1][max_derivative + 1][moments], binomial[max_derivative + 1][max_derivative + 1];
  S beta[max_derivative + 1][max_derivative + 1][capacity];
  S r, t, u, v, w;
  InPlace<S> ops;
};

/// In-place LDLᵀ of F (lower triangle; unit L below the diagonal, D on it),
/// without pivoting, keeping 1/D in W.inv_d. False on a pivot that is not
/// positive. Sizes are compile-time for M1 > 0.
template <class S, int M1>
[[gnu::always_inline]] inline bool ldlt_in_place(Work<S>& W, int m1_run) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  auto& F = W.F;
  for (int j = 0; j < m1; ++j) {
    S& d = F[j][j];
    for (int k = 0; k < j; ++k) {
      InPlace<S>::mul(W.ldl_w[k], F[j][k], F[k][k]);  // L(j,k) D(k)
      W.ops.mul_sub(d, F[j][k], W.ldl_w[k]);
    }
    if (!(d > 0)) return false;
    W.inv_d[j] = 1;
    InPlace<S>::div(W.inv_d[j], W.inv_d[j], d);
    for (int i = j + 1; i < m1; ++i) {
      S& v = F[i][j];
      for (int k = 0; k < j; ++k) W.ops.mul_sub(v, F[i][k], W.ldl_w[k]);
      InPlace<S>::mul(v, v, W.inv_d[j]);
    }
  }
  return true;
}

/// Solves L D Lᵀ y = b in place for the factor of ldlt_in_place.
template <class S, int M1>
[[gnu::always_inline]] inline void ldlt_solve(Work<S>& W, int m1_run, S* b) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  const auto& F = W.F;
  for (int i = 1; i < m1; ++i)
    for (int k = 0; k < i; ++k) W.ops.mul_sub(b[i], F[i][k], b[k]);
  for (int i = 0; i < m1; ++i) InPlace<S>::mul(b[i], b[i], W.inv_d[i]);
  for (int i = m1 - 2; i >= 0; --i)
    for (int k = i + 1; k < m1; ++k) W.ops.mul_sub(b[i], F[k][i], b[k]);
}

/// T^(k)(x), k = 0..KK, on element e (see the file comment).
template <class S, int KK>
[[gnu::always_inline]] inline void remainder_terms(const Problem<S>& pb, const S& x, int e, int m1, Work<S>& W) {
  const int m = m1 - 1, p = pb.p();
  const int first_node = pb.mesh.first_node(e);
  for (int k = 0; k <= KK; ++k)
    for (int r = 0; r < m1; ++r) W.T[k][r] = 0;
  if constexpr (KK >= 1) {
    // d^k N_l^h/dx^k at x by the product rule over (x − ξ_n)/(ξ_l − ξ_n).
    for (int l = 0; l <= p; ++l) {
      S* D = W.lagrange[l];
      D[0] = 1;
      for (int k = 1; k <= KK; ++k) D[k] = 0;
      W.w = 1;
      for (int n = 0; n <= p; ++n) {
        if (n == l) continue;
        InPlace<S>::sub(W.u, x, pb.mesh.node(first_node + n));
        for (int k = KK; k >= 1; --k) {
          InPlace<S>::mul(D[k], D[k], W.u);
          W.v = D[k - 1];
          scale(W.v, k);
          D[k] += W.v;
        }
        InPlace<S>::mul(D[0], D[0], W.u);
        InPlace<S>::sub(W.v, pb.mesh.node(first_node + l), pb.mesh.node(first_node + n));
        InPlace<S>::mul(W.w, W.w, W.v);
      }
      for (int k = 0; k <= KK; ++k) InPlace<S>::div(D[k], D[k], W.w);
    }
    // T^(k) = −Σ_i Σ_t C(k,t) ρ^(−t) d^(k−t)N_i^h · P^(t)(z_i), z_i = (x − ξ_i)/ρ.
    for (int i = 0; i <= p; ++i) {
      InPlace<S>::sub(W.u, x, pb.mesh.node(first_node + i));
      InPlace<S>::div(W.u, W.u, pb.particles.rho());
      W.power[0] = 1;
      for (int n = 1; n < m1; ++n) InPlace<S>::mul(W.power[n], W.power[n - 1], W.u);
      for (int k = 1; k <= KK; ++k)
        for (int t = 0; t <= k; ++t) {
          InPlace<S>::div(W.v, W.lagrange[i][k - t], W.rho_pow[t]);
          scale(W.v, binom(k, t));
          for (int n = std::max(t, std::min(p, m) + 1); n < m1; ++n) {
            InPlace<S>::mul(W.w, W.v, W.power[n - t]);
            scale(W.w, falling(n, t));
            W.T[k][n] -= W.w;
          }
        }
    }
  }
  // T_r^(0) = −ρ^(−r) S_(r,0) for r > p, S_(r,0) = (−1)^(r+1) ω h_(r−p−1).
  const int dmax = m - p - 1;
  W.v = 1;  // ω = Π (x − ξ_i)
  for (int d = 0; d <= std::max(dmax, 0); ++d) W.h[d] = d == 0 ? 1 : 0;
  for (int i = 0; i <= p; ++i) {
    InPlace<S>::sub(W.u, pb.mesh.node(first_node + i), x);  // y_i = ξ_i − x
    InPlace<S>::mul(W.v, W.v, W.u);
    InPlace<S>::neg(W.v);
    for (int d = 1; d <= dmax; ++d) W.ops.mul_add(W.h[d], W.u, W.h[d - 1]);
  }
  W.w = 1;  // ρ^r
  for (int r = 1; r <= m; ++r) {
    InPlace<S>::mul(W.w, W.w, pb.particles.rho());
    if (r <= p) continue;
    InPlace<S>::mul(W.u, W.v, W.h[r - p - 1]);
    InPlace<S>::div(W.T[0][r], W.u, W.w);
    if (r % 2 == 1) InPlace<S>::neg(W.T[0][r]);
  }
}

// Hardware floats take the neighbour phases in blocks of `lanes` neighbours
// with per-lane accumulators: the same operations as the per-neighbour loops
// below, ordered so that the compiler vectorises across neighbours (and the
// sums of (2.8) are formed lane by lane, then added pairwise). Padding lanes
// get z = 2, outside the support, so φ = 0 and they add nothing.
inline constexpr int lanes = 4;

template <class S, int KK>
struct LaneWork {
  explicit LaneWork(int stride)
      : padded((stride + lanes - 1) / lanes * lanes), z(static_cast<std::size_t>(padded)),
        phi(static_cast<std::size_t>(padded) * (KK + 1)) {}
  int padded;
  std::vector<S> z, phi;  // z_j; φ^(i)(z_j) at phi[i · padded + j]
};

/// z_j and φ^(i)(z_j) for the n neighbours from `xp` (padded to whole
/// blocks); returns how many have φ > 0. Both spline pieces are evaluated
/// and one selected, branch-free; the Gaussian goes to Window.
template <class S, int KK>
int window_lanes(const WindowTables<S>& w, const S& x, const S* xp, const S& rho, int n, LaneWork<S, KK>& L) {
  using std::abs;
  const int nb = (n + lanes - 1) / lanes * lanes;
  S* z = L.z.data();
  S* phi = L.phi.data();
  for (int j = 0; j < n; ++j) z[j] = (x - xp[j]) / rho;
  for (int j = n; j < nb; ++j) z[j] = 2;
  if (w.window.kind() == WindowKind::gaussian) {
    S out[KK + 1];
    for (int j = 0; j < nb; ++j) {
      w.window.derivatives(z[j], KK, out);
      for (int i = 0; i <= KK; ++i) phi[i * L.padded + j] = out[i];
    }
  } else {
    const auto& A = w.window.kind() == WindowKind::quartic_spline ? w.quartic : w.inner;
    const auto& B = w.window.kind() == WindowKind::quartic_spline ? w.quartic : w.outer;
    const S sa = A.in_s ? S(-1) : S(1), sb = B.in_s ? S(-1) : S(1);  // t = ±r + (0 or 1)
    const S oa = A.in_s ? S(1) : S(0), ob = B.in_s ? S(1) : S(0);
    for (int jb = 0; jb < nb; jb += lanes) {
      S r[lanes], ta[lanes], tb[lanes], sign[lanes];
      bool first[lanes], inside[lanes];
      for (int l = 0; l < lanes; ++l) {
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
        for (int l = 0; l < lanes; ++l) {
          S va = A.c[k][4], vb = B.c[k][4];
          for (int nn = 3; nn >= k; --nn) {  // Σ_n c_(k,n) t^(n−k)
            va = va * ta[l] + A.c[k][nn];
            vb = vb * tb[l] + B.c[k][nn];
          }
          const S v = first[l] ? S(fa * va) : S(fb * vb);
          const S signed_v = k % 2 == 1 ? S(sign[l] * v) : v;
          phi[k * L.padded + jb + l] = inside[l] ? signed_v : S(0);
        }
      }
    }
  }
  int positive = 0;
  for (int j = 0; j < n; ++j) positive += phi[j] > 0;
  return positive;
}

/// ν_(i,k) = Σ_j φ^(i)(z_j) z_j^k, lane by lane; NM = 2m + 1 at compile time
/// when known (0: `nm_run`).
template <class S, int KK, int NM>
void moments_lanes(int n, int nm_run, LaneWork<S, KK>& L, S (&nu)[max_derivative + 1][moments]) {
  const int nm = NM > 0 ? NM : nm_run;
  const int nb = (n + lanes - 1) / lanes * lanes;
  S acc[KK + 1][NM > 0 ? NM : moments][lanes] = {};
  for (int jb = 0; jb < nb; jb += lanes) {
    S z[lanes];
    for (int l = 0; l < lanes; ++l) z[l] = L.z[static_cast<std::size_t>(jb + l)];
    for (int i = 0; i <= KK; ++i) {
      S w[lanes];
      for (int l = 0; l < lanes; ++l) w[l] = L.phi[static_cast<std::size_t>(i * L.padded + jb + l)];
      for (int k = 0; k < nm; ++k)
        for (int l = 0; l < lanes; ++l) {
          acc[i][k][l] += w[l];
          w[l] *= z[l];
        }
    }
  }
  for (int i = 0; i <= KK; ++i)
    for (int k = 0; k < nm; ++k) nu[i][k] = (acc[i][k][0] + acc[i][k][1]) + (acc[i][k][2] + acc[i][k][3]);
}

/// (3.24) for the n neighbours into Nq, lane by lane (see the generic loop).
template <class S, int KK, int M1>
void shapes_lanes(int n, int m_run, const Work<S>& W, const LaneWork<S, KK>& L, S* Nq) {
  const int m = M1 > 0 ? M1 - 1 : m_run;
  const int nb = (n + lanes - 1) / lanes * lanes;
  for (int jb = 0; jb < nb; jb += lanes) {
    S z[lanes], phi[KK + 1][lanes], q[KK + 1][KK + 1][lanes], N[KK + 1][lanes];
    for (int l = 0; l < lanes; ++l) {
      z[l] = L.z[static_cast<std::size_t>(jb + l)];
      for (int i = 0; i <= KK; ++i) phi[i][l] = L.phi[static_cast<std::size_t>(i * L.padded + jb + l)];
    }
    for (int s = 0; s <= KK; ++s)
      for (int t = 0; t <= KK - s; ++t) {
        const S* c = t == 0 ? W.alpha[s] : W.beta[s][t];
        for (int l = 0; l < lanes; ++l) {
          S v = c[m - t];
          for (int a = m - t - 1; a >= 0; --a) v = v * z[l] + c[a];
          q[s][t][l] = v;
        }
      }
    for (int k = 0; k <= KK; ++k)
      for (int l = 0; l < lanes; ++l) {
        S total = 0;
        for (int s = 0; s <= k; ++s) {
          S v = phi[k - s][l] * q[s][0][l];
          for (int t = 1; t <= k - s; ++t) v += W.binomial[k - s][t] * (phi[k - s - t][l] * q[s][t][l]);
          total += W.coef[k][s] * v;
        }
        N[k][l] = total;
      }
    for (int l = 0; l < lanes && jb + l < n; ++l)
      for (int k = 0; k <= KK; ++k) Nq[(jb + l) * (KK + 1) + k] = N[k][l];
  }
}

// Hardware floats also solve for `lanes` consecutive points at once: the
// LDLᵀ of a small M^(0) is one long chain of dependent operations (pivot,
// reciprocal, next pivot), so one point at a time leaves the floating-point
// units idle; four points side by side share the chain's latency.
template <class S, int KK>
struct Slot {
  explicit Slot(int stride) : L(stride) {}
  int lo = 0, n = 0;
  LaneWork<S, KK> L;
  S nu0[moments], hankel[KK + 1][moments], T[KK + 1][capacity], alpha[KK + 1][capacity];
};

/// α^(k) of the recursion for slots[0..count), side by side (LDLᵀ without
/// pivoting per lane; a lane with a pivot that is not positive is redone
/// with Eigen's partial-pivoting LU and flagged in `pivoted`).
template <class S, int M1, int KK>
void solve_slots(bool (&pivoted)[lanes], std::vector<Slot<S, KK>>& slots, int count, int m1_run, const Work<S>& W) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  S F[capacity][capacity][lanes], inv_d[capacity][lanes], w[capacity][lanes];
  bool spd[lanes];
  for (int l = 0; l < lanes; ++l) {
    spd[l] = l < count;
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b <= a; ++b) F[a][b][l] = l < count ? slots[static_cast<std::size_t>(l)].nu0[a + b] : S(a == b);
  }
  for (int j = 0; j < m1; ++j) {
    S d[lanes];
    for (int l = 0; l < lanes; ++l) d[l] = F[j][j][l];
    for (int k = 0; k < j; ++k)
      for (int l = 0; l < lanes; ++l) {
        w[k][l] = F[j][k][l] * F[k][k][l];  // L(j,k) D(k)
        d[l] -= F[j][k][l] * w[k][l];
      }
    for (int l = 0; l < lanes; ++l) {
      spd[l] = spd[l] && d[l] > 0;
      F[j][j][l] = d[l];
      inv_d[j][l] = 1 / (d[l] > 0 ? d[l] : S(1));
    }
    for (int i = j + 1; i < m1; ++i)
      for (int l = 0; l < lanes; ++l) {
        S v = F[i][j][l];
        for (int k = 0; k < j; ++k) v -= F[i][k][l] * w[k][l];
        F[i][j][l] = v * inv_d[j][l];
      }
  }
  for (int k = 0; k <= KK; ++k) {
    S b[capacity][lanes];
    for (int a = 0; a < m1; ++a)
      for (int l = 0; l < lanes; ++l) {
        const Slot<S, KK>& sl = slots[static_cast<std::size_t>(l < count ? l : 0)];
        S v = sl.T[k][a];
        for (int s = 0; s < k; ++s) {
          S mv = 0;
          for (int c = 0; c < m1; ++c) mv += sl.hankel[k - s][a + c] * sl.alpha[s][c];
          v -= W.binomial[k][s] * mv;
        }
        b[a][l] = v;
      }
    for (int i = 1; i < m1; ++i)
      for (int c = 0; c < i; ++c)
        for (int l = 0; l < lanes; ++l) b[i][l] -= F[i][c][l] * b[c][l];
    for (int i = 0; i < m1; ++i)
      for (int l = 0; l < lanes; ++l) b[i][l] *= inv_d[i][l];
    for (int i = m1 - 2; i >= 0; --i)
      for (int c = i + 1; c < m1; ++c)
        for (int l = 0; l < lanes; ++l) b[i][l] -= F[c][i][l] * b[c][l];
    for (int l = 0; l < count; ++l)
      for (int a = 0; a < m1; ++a) slots[static_cast<std::size_t>(l)].alpha[k][a] = b[a][l];
  }
  for (int l = 0; l < count; ++l) {
    pivoted[l] = !spd[l];
    if (spd[l]) continue;
    Slot<S, KK>& sl = slots[static_cast<std::size_t>(l)];
    Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> M0(m1, m1);
    for (int a = 0; a < m1; ++a)
      for (int c = 0; c < m1; ++c) M0(a, c) = sl.nu0[a + c];
    const Eigen::PartialPivLU<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> lu(M0);
    for (int k = 0; k <= KK; ++k) {
      Eigen::Matrix<S, Eigen::Dynamic, 1> rhs(m1);
      for (int a = 0; a < m1; ++a) {
        S v = sl.T[k][a];
        for (int s = 0; s < k; ++s) {
          S mv = 0;
          for (int c = 0; c < m1; ++c) mv += sl.hankel[k - s][a + c] * sl.alpha[s][c];
          v -= W.binomial[k][s] * mv;
        }
        rhs(a) = v;
      }
      const Eigen::Matrix<S, Eigen::Dynamic, 1> y = lu.solve(rhs);
      for (int a = 0; a < m1; ++a) sl.alpha[k][a] = y(a);
    }
  }
}

/// The chain for the points [begin, end) of xs into out (already sized).
template <class S, int M1, int KK>
void kernel(const Problem<S>& pb, int stride, const S* xs, std::size_t begin, std::size_t end,
            BatchOf<S>& out) {
  const int m1 = M1 > 0 ? M1 : pb.m + 1, m = m1 - 1, n_moments = 2 * m + 1;
  const S& rho = pb.particles.rho();
  const std::vector<S>& xp = pb.particles.positions();
  const std::vector<S>& vertices = pb.mesh.vertices();
  const int np = static_cast<int>(xp.size()), nv = static_cast<int>(vertices.size());
  const WindowTables<S> window(pb.window);
  Work<S> W(stride, KK);
  constexpr bool hardware = std::is_floating_point_v<S>;
  struct NoExactMoments {
    NoExactMoments(const Window&, int) {}
  };
  std::conditional_t<is_exact_v<S>, ExactMoments<KK>, NoExactMoments> exact_moments(pb.window, stride);
  W.rho_pow[0] = 1;
  for (int k = 1; k <= KK; ++k) InPlace<S>::mul(W.rho_pow[k], W.rho_pow[k - 1], rho);
  for (int k = 0; k <= KK; ++k)
    for (int s = 0; s <= k; ++s) {  // C(k,s) ρ^(s−k) of (3.24)
      W.binomial[k][s] = binom(k, s);
      InPlace<S>::div(W.coef[k][s], W.binomial[k][s], W.rho_pow[k - s]);
      for (int nn = 0; nn < n_moments; ++nn) W.hankel_coef[k][s][nn] = nn < s ? 0 : binom(k, s) * falling(nn, s);
    }

  Eigen::PartialPivLU<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> lu;  // when LDLᵀ fails

  int lo = 0, hi = 0, below = 0;  // I_x^ρ = [lo, hi); `below` vertices are ≤ x
  bool ascending_from_previous = false;
  const S* previous = nullptr;
  // I_x^ρ and the element of x: returns n = card I_x^ρ and the element.
  auto locate = [&](const S& x) {
    if (ascending_from_previous && x >= *previous) {
      // The predicates of Particles::neighbours and FeMesh::element_of, advanced.
      auto outside_left = [&](int j) {
        InPlace<S>::sub(W.u, x, xp[static_cast<std::size_t>(j)]);
        return W.u > rho;
      };
      auto inside_right = [&](int j) {
        InPlace<S>::sub(W.u, xp[static_cast<std::size_t>(j)], x);
        return W.u <= rho;
      };
      while (lo < np && outside_left(lo)) ++lo;
      hi = std::max(hi, lo);
      while (hi < np && inside_right(hi)) ++hi;
      while (below < nv && vertices[static_cast<std::size_t>(below)] <= x) ++below;
    } else {
      std::tie(lo, hi) = pb.particles.neighbours(x);
      below = static_cast<int>(std::upper_bound(vertices.begin(), vertices.end(), x) - vertices.begin());
    }
    ascending_from_previous = true;
    previous = &x;
    const int n = hi - lo;
    if (n > stride) throw std::logic_error("fast batch: more neighbours than the stride");
    return std::pair<int, int>(n, std::clamp(below - 1, 0, pb.mesh.elements() - 1));
  };

  if constexpr (hardware) {
    std::vector<Slot<S, KK>> slots;
    for (int l = 0; l < lanes; ++l) slots.emplace_back(stride);
    for (std::size_t qb = begin; qb < end; qb += lanes) {
      const int count = static_cast<int>(std::min<std::size_t>(lanes, end - qb));
      for (int l = 0; l < count; ++l) {
        const S& x = xs[qb + static_cast<std::size_t>(l)];
        Slot<S, KK>& sl = slots[static_cast<std::size_t>(l)];
        const auto [n, e] = locate(x);
        sl.lo = lo;
        sl.n = n;
        const int positive = window_lanes<S, KK>(window, x, &xp[static_cast<std::size_t>(lo)], rho, n, sl.L);
        if (positive < m + 1) throw SingularGram(ScalarTraits<S>::to_json(x).dump(), n, positive, m + 1);
        moments_lanes<S, KK, (M1 > 0 ? 2 * M1 - 1 : 0)>(n, n_moments, sl.L, W.nu);
        for (int nn = 0; nn < n_moments; ++nn) sl.nu0[nn] = W.nu[0][nn];
        for (int k = 1; k <= KK; ++k)
          for (int nn = 0; nn < n_moments; ++nn) {
            S hk = W.nu[k][nn];
            for (int t = 1; t <= std::min(k, nn); ++t) hk += W.hankel_coef[k][t][nn] * W.nu[k - t][nn - t];
            sl.hankel[k][nn] = hk / W.rho_pow[k];
          }
        remainder_terms<S, KK>(pb, x, e, m1, W);
        for (int k = 0; k <= KK; ++k)
          for (int a = 0; a < m1; ++a) sl.T[k][a] = W.T[k][a];
      }
      bool pivoted[lanes];
      solve_slots<S, M1, KK>(pivoted, slots, count, m1, W);
      for (int l = 0; l < count; ++l) {
        const std::size_t q = qb + static_cast<std::size_t>(l);
        Slot<S, KK>& sl = slots[static_cast<std::size_t>(l)];
        for (int k = 0; k <= KK; ++k)
          for (int a = 0; a < m1; ++a) W.alpha[k][a] = sl.alpha[k][a];
        for (int s = 0; s <= KK; ++s)
          for (int t = 1; t <= KK - s; ++t)
            for (int a = 0; a + t < m1; ++a) W.beta[s][t][a] = falling(a + t, t) * W.alpha[s][a + t];
        out.first[q] = sl.lo;
        out.count[q] = sl.n;
        out.pivoted[q] = pivoted[l];
        shapes_lanes<S, KK, M1>(sl.n, m, W, sl.L, out.N.data() + q * static_cast<std::size_t>(stride) * (KK + 1));
      }
    }
    return;
  }

  for (std::size_t q = begin; q < end; ++q) {
    const S& x = xs[q];
    const auto [n, e] = locate(x);

    // Window moments ν_(i,n) = Σ_j φ^(i)(z_j) z_j^n.
    int positive = 0;
    if constexpr (is_exact_v<S>) {
      positive = exact_moments(x, &xp[static_cast<std::size_t>(lo)], rho, n, n_moments, W.z.data(), W.phi.data(), W.nu);
    } else {
    for (int i = 0; i <= KK; ++i)
      for (int k = 0; k < n_moments; ++k) W.nu[i][k] = 0;
    for (int j = 0; j < n; ++j) {
      S& z = W.z[static_cast<std::size_t>(j)];
      S* phi = &W.phi[static_cast<std::size_t>(j) * (KK + 1)];
      InPlace<S>::sub(z, x, xp[static_cast<std::size_t>(lo + j)]);
      InPlace<S>::div(z, z, rho);
      window.template operator()<KK>(z, phi, W.r, W.t);
      if (phi[0] > 0) ++positive;
      for (int i = 0; i <= KK; ++i) {  // φ^(i) z^k by repeated multiplication
        S& w = W.power[i];
        w = phi[i];
        for (int k = 0; k < n_moments; ++k) {
          W.nu[i][k] += w;
          if (k + 1 < n_moments) InPlace<S>::mul(w, w, z);
        }
      }
    }
    }
    if (positive < m + 1) throw SingularGram(ScalarTraits<S>::to_json(x).dump(), n, positive, m + 1);

    // M^(k) as Hankel sequences (Lemma 3.2), then the LDLᵀ of M^(0).
    for (int k = 1; k <= KK; ++k)
      for (int nn = 0; nn < n_moments; ++nn) {
        S& hk = W.hankel[k][nn];
        hk = W.nu[k][nn];  // t = 0: C(k,0) (n)_0 = 1
        for (int t = 1; t <= std::min(k, nn); ++t) W.ops.mul_add(hk, W.hankel_coef[k][t][nn], W.nu[k - t][nn - t]);
        InPlace<S>::div(hk, hk, W.rho_pow[k]);
      }
    for (int a = 0; a < m1; ++a)
      for (int b = 0; b <= a; ++b) W.F[a][b] = W.nu[0][a + b];  // M^(0) = ν_0
    const bool spd = ldlt_in_place<S, M1>(W, m1);
    if (!spd) {
      Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> M0(m1, m1);
      for (int a = 0; a < m1; ++a)
        for (int b = 0; b < m1; ++b) M0(a, b) = W.nu[0][a + b];
      lu.compute(M0);
    }

    // α^(k) = M⁻¹ [T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s)].
    remainder_terms<S, KK>(pb, x, e, m1, W);
    for (int k = 0; k <= KK; ++k) {
      S* rhs = W.alpha[k];
      for (int a = 0; a < m1; ++a) rhs[a] = W.T[k][a];
      for (int s = 0; s < k; ++s)
        for (int a = 0; a < m1; ++a) {
          W.v = 0;
          for (int b = 0; b < m1; ++b) W.ops.mul_add(W.v, W.hankel[k - s][a + b], W.alpha[s][b]);  // k − s ≥ 1
          W.ops.mul_sub(rhs[a], W.binomial[k][s], W.v);
        }
      if (spd) {
        ldlt_solve<S, M1>(W, m1, rhs);
      } else {
        Eigen::Matrix<S, Eigen::Dynamic, 1> b(m1);
        for (int a = 0; a < m1; ++a) b(a) = rhs[a];
        const Eigen::Matrix<S, Eigen::Dynamic, 1> y = lu.solve(b);
        for (int a = 0; a < m1; ++a) rhs[a] = y(a);
      }
    }

    // (3.24) with q_s^(t)(z_j) by Horner over β_(s,t),a = (a+t)_t α^(s)_(a+t).
    for (int s = 0; s <= KK; ++s)
      for (int t = 1; t <= KK - s; ++t)
        for (int a = 0; a + t < m1; ++a) {
          W.beta[s][t][a] = falling(a + t, t);
          InPlace<S>::mul(W.beta[s][t][a], W.beta[s][t][a], W.alpha[s][a + t]);
        }
    out.first[q] = lo;
    out.count[q] = n;
    out.pivoted[q] = !spd;
    S* Nq = out.N.data() + q * static_cast<std::size_t>(stride) * (KK + 1);
    for (int j = 0; j < n; ++j) {
      const S& z = W.z[static_cast<std::size_t>(j)];
      const S* phi = &W.phi[static_cast<std::size_t>(j) * (KK + 1)];
      for (int s = 0; s <= KK; ++s)
        for (int t = 0; t <= KK - s; ++t) {
          S& v = W.q[s][t];
          const S* c = t == 0 ? W.alpha[s] : W.beta[s][t];
          v = c[m - t];
          for (int a = m - t - 1; a >= 0; --a) W.ops.mul_add_to(v, v, z, c[a]);
        }
      for (int k = 0; k <= KK; ++k) {
        S& N = Nq[j * (KK + 1) + k];
        N = 0;
        for (int s = 0; s <= k; ++s) {
          InPlace<S>::mul(W.v, phi[k - s], W.q[s][0]);  // t = 0
          for (int t = 1; t <= k - s; ++t) {
            InPlace<S>::mul(W.u, phi[k - s - t], W.q[s][t]);
            W.ops.mul_add(W.v, W.binomial[k - s][t], W.u);
          }
          W.ops.mul_add(N, W.coef[k][s], W.v);
        }
      }
    }
  }
}

template <class S, int M1>
void run_K(int K, const Problem<S>& pb, int stride, const S* xs, std::size_t b, std::size_t e, BatchOf<S>& out) {
  switch (K) {
    case 0: return kernel<S, M1, 0>(pb, stride, xs, b, e, out);
    case 1: return kernel<S, M1, 1>(pb, stride, xs, b, e, out);
    default: return kernel<S, M1, 2>(pb, stride, xs, b, e, out);
  }
}

/// Compile-time sizes where the compiler can use them (floating hardware
/// types, m = 2, 3, 4); one run-time-size kernel otherwise.
template <class S>
void run(int K, const Problem<S>& pb, int stride, const S* xs, std::size_t b, std::size_t e, BatchOf<S>& out) {
  if constexpr (std::is_floating_point_v<S>) {
    switch (pb.m + 1) {
      case 3: return run_K<S, 3>(K, pb, stride, xs, b, e, out);
      case 4: return run_K<S, 4>(K, pb, stride, xs, b, e, out);
      case 5: return run_K<S, 5>(K, pb, stride, xs, b, e, out);
      default: break;
    }
  }
  run_K<S, 0>(K, pb, stride, xs, b, e, out);
}

}  // namespace detail

template <class S>
BatchEvaluatorOf<S>::BatchEvaluatorOf(const Problem<S>& pb, int K) : pb_(pb), K_(K) {
  if (pb.m < 2 || pb.m > max_consistency)
    throw BadInput("consistency", std::to_string(pb.m), "the fast batch path takes 2 ≤ m ≤ 12");
  if (K < 0 || K > std::min(max_derivative, pb.window.smoothness()))
    throw BadInput("derivatives", std::to_string(K), "the fast batch path takes K ≤ min(2, smoothness of the window)");
  if (pb.p() > max_fe_order) throw BadInput("order", std::to_string(pb.p()), "the fast batch path takes p ≤ 12");
  // The widest I_x^ρ: particles in a closed interval of length 2ρ, widened by
  // 8ε relative for the rounding of the membership tests (checked per point;
  // exactly 2ρ in rationals).
  const auto& xp = pb.particles.positions();
  const S width = 2 * pb.particles.rho() * (1 + 8 * ScalarTraits<S>::epsilon());
  int widest = 0;
  for (std::size_t i = 0, j = 0; i < xp.size(); ++i) {
    j = std::max(j, i);
    while (j < xp.size() && xp[j] - xp[i] <= width) ++j;
    widest = std::max(widest, static_cast<int>(j - i));
  }
  stride_ = widest + 1;
}

template <class S>
void BatchEvaluatorOf<S>::evaluate_range(const S* x, std::size_t begin, std::size_t end, BatchOf<S>& out) const {
  detail::run<S>(K_, pb_, stride_, x, begin, end, out);
}

template <class S>
void BatchEvaluatorOf<S>::evaluate(std::span<const S> x, BatchOf<S>& out, int threads) const {
  const std::size_t n = x.size();
  out.K = K_;
  out.stride = stride_;
  if (out.first.size() < n) out.first.resize(n);
  if (out.count.size() < n) out.count.resize(n);
  if (out.pivoted.size() < n) out.pivoted.resize(n);
  const std::size_t values = n * static_cast<std::size_t>(stride_) * static_cast<std::size_t>(K_ + 1);
  if (out.N.size() < values) out.N.resize(values);
  threads = std::max(1, std::min<int>(threads, static_cast<int>(n / 64) + 1));
  if (threads == 1) return evaluate_range(x.data(), 0, n, out);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failure(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    const std::size_t b = n * t / threads, e = n * (t + 1) / threads;
    pool.emplace_back([&, t, b, e] {
      try {
        evaluate_range(x.data(), b, e, out);
      } catch (...) {
        failure[static_cast<std::size_t>(t)] = std::current_exception();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (auto& f : failure)
    if (f) std::rethrow_exception(f);
}

}  // namespace enrich::fast
