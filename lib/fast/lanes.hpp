// The batch kernel's phases for hardware floats (batch_kernel.hpp): blocks of
// four neighbours for the window, the moments and (3.24), and four points
// side by side for the solves.
#pragma once

#include "fast/point_work.hpp"
#include "fast/window_tables.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <vector>

namespace enrich::fast::detail {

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
template <class S, int KK, int NM, int NU>
void moments_lanes(int n, int nm_run, LaneWork<S, KK>& L, S (&nu)[max_derivative + 1][NU]) {
  const int nm = NM > 0 ? NM : nm_run;
  const int nb = (n + lanes - 1) / lanes * lanes;
  S acc[KK + 1][NM > 0 ? NM : NU][lanes] = {};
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
template <class S, int KK, int M1, int Cap>
void shapes_lanes(int n, int m_run, const Work<S, Cap>& W, const LaneWork<S, KK>& L, S* Nq) {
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
template <class S, int KK, int Cap = capacity>
struct Slot {
  explicit Slot(int stride) : L(stride) {}
  int lo = 0, n = 0, positive = 0;  ///< I_x^ρ = [lo, lo + n); windows with φ > 0
  bool singular = false;  ///< fewer than m + 1 windows positive: M(x) singular (Remark 2.3)
  LaneWork<S, KK> L;
  S nu0[2 * Cap - 1], hankel[KK + 1][2 * Cap - 1], T[KK + 1][Cap], alpha[KK + 1][Cap];
  S T_bound[KK + 1][Cap];  ///< Σ of |terms| of T^(k) (with BatchOptions::error_bound or details)
  S inverse[Cap][Cap];     ///< M^(0)⁻¹ (with BatchOptions::error_bound)
};

/// Entry a of the right-hand side T^(k) − Σ_{s<k} C(k,s) M^(k−s) α^(s) of
/// the recursion (proof of Lemma 3.6) for one slot.
template <class S, int KK, int Cap>
S recursion_rhs(const Slot<S, KK, Cap>& sl, const Work<S, Cap>& W, int k, int a, int m1) {
  S v = sl.T[k][a];
  for (int s = 0; s < k; ++s) {
    S mv = 0;
    for (int c = 0; c < m1; ++c) mv += sl.hankel[k - s][a + c] * sl.alpha[s][c];
    v -= W.binomial[k][s] * mv;
  }
  return v;
}

/// α^(k) of the recursion for slots[0..count), side by side (LDLᵀ without
/// pivoting per lane; a lane with a pivot that is not positive is redone
/// with Eigen's partial-pivoting LU and flagged in `pivoted`). With
/// `inverse`, M^(0)⁻¹ as well, column by column from the same factor.
template <class S, int M1, int KK, int Cap>
void solve_slots(bool (&pivoted)[lanes], std::vector<Slot<S, KK, Cap>>& slots, int count, int m1_run, const Work<S, Cap>& W,
                 bool inverse) {
  const int m1 = M1 > 0 ? M1 : m1_run;
  S F[Cap][Cap][lanes], inv_d[Cap][lanes], w[Cap][lanes];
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
  // L D Lᵀ y = b in place, every lane.
  auto solve_in_place = [&](S (&b)[Cap][lanes]) {
    for (int i = 1; i < m1; ++i)
      for (int c = 0; c < i; ++c)
        for (int l = 0; l < lanes; ++l) b[i][l] -= F[i][c][l] * b[c][l];
    for (int i = 0; i < m1; ++i)
      for (int l = 0; l < lanes; ++l) b[i][l] *= inv_d[i][l];
    for (int i = m1 - 2; i >= 0; --i)
      for (int c = i + 1; c < m1; ++c)
        for (int l = 0; l < lanes; ++l) b[i][l] -= F[c][i][l] * b[c][l];
  };
  for (int k = 0; k <= KK; ++k) {
    S b[Cap][lanes];
    for (int a = 0; a < m1; ++a)
      for (int l = 0; l < lanes; ++l)
        b[a][l] = recursion_rhs(slots[static_cast<std::size_t>(l < count ? l : 0)], W, k, a, m1);
    solve_in_place(b);
    for (int l = 0; l < count; ++l)
      for (int a = 0; a < m1; ++a) slots[static_cast<std::size_t>(l)].alpha[k][a] = b[a][l];
  }
  for (int c = 0; inverse && c < m1; ++c) {
    S b[Cap][lanes];
    for (int a = 0; a < m1; ++a)
      for (int l = 0; l < lanes; ++l) b[a][l] = S(a == c);
    solve_in_place(b);
    for (int l = 0; l < count; ++l)
      for (int a = 0; a < m1; ++a) slots[static_cast<std::size_t>(l)].inverse[a][c] = b[a][l];
  }
  for (int l = 0; l < count; ++l) {
    pivoted[l] = !spd[l];
    if (spd[l]) continue;
    Slot<S, KK, Cap>& sl = slots[static_cast<std::size_t>(l)];
    Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> M0(m1, m1);
    for (int a = 0; a < m1; ++a)
      for (int c = 0; c < m1; ++c) M0(a, c) = sl.nu0[a + c];
    const Eigen::PartialPivLU<Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>> lu(M0);
    for (int k = 0; k <= KK; ++k) {
      Eigen::Matrix<S, Eigen::Dynamic, 1> rhs(m1);
      for (int a = 0; a < m1; ++a) rhs(a) = recursion_rhs(sl, W, k, a, m1);
      const Eigen::Matrix<S, Eigen::Dynamic, 1> y = lu.solve(rhs);
      for (int a = 0; a < m1; ++a) sl.alpha[k][a] = y(a);
    }
    if (inverse) {
      const Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> inv = lu.inverse();
      for (int a = 0; a < m1; ++a)
        for (int c = 0; c < m1; ++c) sl.inverse[a][c] = inv(a, c);
    }
  }
}

/// The running-error bound η of evaluate_direct (enrichment.hpp), in units
/// of ε, for one solved slot whose N_j^ρ(k) are at Nq:
///   e^(k) = |M⁻¹| (T_bound^(k) + |M| |α^(k)| + Σ_{s<k} C(k,s) |M^(k−s)| (|α^(s)| + e^(s))),
///   δN_j^(k) ≤ Σ_s C(k,s) ρ^(s−k) (|α^(s)| + e^(s))ᵀ |G_j^(k−s)|,
///   η = max_k max_j δN_j^(k) / ‖N^(k)‖∞ (k with N^(k) = 0 skipped: nothing to lose),
/// with |G_j^(r)| = |d^r[P φ]/dz^r (z_j)| ≤ Σ_t C(r,t) |φ^(r−t)(z_j)| |P^(t)(z_j)|
/// termwise, so that (|α| + e)ᵀ|G_j^(r)| is a Horner sum in |z_j| (as in (3.24)).
/// A non-finite bound is returned as infinity.
template <class S, int KK, int Cap>
S error_bound(const Slot<S, KK, Cap>& sl, const Work<S, Cap>& W, int m, const S* Nq) {
  using std::abs;
  const int m1 = m + 1;
  S c[KK + 1][Cap];  // |α^(s)| + e^(s)
  for (int k = 0; k <= KK; ++k) {
    S v[Cap];
    for (int a = 0; a < m1; ++a) {
      S t = sl.T_bound[k][a];
      for (int b = 0; b < m1; ++b) t += abs(sl.nu0[a + b]) * abs(sl.alpha[k][b]);
      for (int s = 0; s < k; ++s) {
        S u = 0;
        for (int b = 0; b < m1; ++b) u += abs(sl.hankel[k - s][a + b]) * c[s][b];
        t += W.binomial[k][s] * u;
      }
      v[a] = t;
    }
    for (int a = 0; a < m1; ++a) {
      S t = 0;
      for (int b = 0; b < m1; ++b) t += abs(sl.inverse[a][b]) * v[b];
      c[k][a] = abs(sl.alpha[k][a]) + t;  // t = e^(k)_a
    }
  }
  S eta = 0;
  for (int k = 0; k <= KK; ++k) {
    // A NaN or ±inf value (M singular in S: a zero pivot) fails `v <= max`
    // and makes the bound infinite; std::max alone would skip a NaN. No test
    // reaches this: where evaluate_direct's M rounds to a singular matrix
    // (stiff/singular_in_double), the batch's Hankel M does not, and its LU
    // fallback gives finite values with η ≈ 4e32 (test_stiff_catalog).
    constexpr S huge = std::numeric_limits<S>::max();
    S scale = 0, worst = 0;
    for (int j = 0; j < sl.n; ++j) {
      const S v = abs(Nq[j * (KK + 1) + k]);
      if (!(v <= huge)) return std::numeric_limits<S>::infinity();
      scale = std::max(scale, v);
    }
    if (!(scale > 0)) continue;
    for (int j = 0; j < sl.n; ++j) {
      const S z = abs(sl.L.z[static_cast<std::size_t>(j)]);
      S d = 0;
      for (int s = 0; s <= k; ++s) {
        S g = 0;  // (|α^(s)| + e^(s))ᵀ |G_j^(k−s)|
        for (int t = 0; t <= k - s; ++t) {
          S h = 0;  // Σ_a c_a (a)_t |z|^(a−t)
          for (int a = m; a >= t; --a) h = h * z + falling(a, t) * c[s][a];
          g += W.binomial[k - s][t] * abs(sl.L.phi[static_cast<std::size_t>((k - s - t) * sl.L.padded + j)]) * h;
        }
        d += W.coef[k][s] * g;
      }
      if (!(d <= huge)) return std::numeric_limits<S>::infinity();
      worst = std::max(worst, d);
    }
    eta = std::max(eta, S(worst / scale));
  }
  return std::isfinite(eta) ? eta : std::numeric_limits<S>::infinity();
}

}  // namespace enrich::fast::detail
