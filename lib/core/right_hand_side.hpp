// The right-hand side T(x) of (2.7) and its derivatives T^(k), k = 0..K, in
// product form, in every basis: the one implementation that evaluate()
// (evaluator.hpp) and the batch kernel (core/point_work.hpp) call.
//
// Why a product form. T = b(x; x) − Σ_i b_i N_i^h(x) is an interpolation
// error: of size (h/ρ)^(p+1), and 0 at the FE nodes. Its direct sum is formed
// from terms of size 1 (the constant parts of b(x; x) and b_i in the Legendre
// basis, x^n and x_i^n in the global one) and cancels to that size: ‖T_bound‖
// of the sum is 10²–10⁶ ‖T‖ where the product form's is ‖T‖
// (tests/test_right_hand_side.cpp); plain-LU errors reached 10¹⁶–10¹⁷ ε in
// the global and Legendre bases on p3_m4_cubic_shifted_domain before this
// form served those bases.
//
// Scaled basis, b_i = P((x − x_i)/ρ), b(x; x) = P(0). T_r = 0 for r ≤ p
// (Lemma 3.4, (3.14): the FE basis reproduces degree p). For r > p,
// T_r = −ρ^(−r) S_{r,0} with S_{r,0}(x) = Σ_i (x − x_i)^r N_i^h(x). For fixed
// x, g(y) = (x − y)^r has g(x) = 0, so S_{r,0}(x) = (I_h g)(x) =
// −ω(x) g[x_0, …, x_p, x], ω(x) = Π_i (x − x_i) (the interpolation error in
// Newton form; compare (3.2), (3.12)); the divided difference of
// (x − y)^r = (−1)^r (y − x)^r over p + 2 points is (−1)^r h_d(y_0, …, y_p)
// with y_i = x_i − x, d = r − p − 1 and h_d the complete homogeneous
// symmetric polynomial of degree d. Hence
//     S_{r,0}(x) = (−1)^(r+1) ω(x) h_d(y).
// Its x-derivatives: ω^(s) by the product rule over the factors, and, since
// h_d has every coefficient 1, Σ_i ∂h_d/∂y_i = (p + d) h_{d−1} (p + 1
// variables), so d^t/dx^t h_d(y) = (−1)^t (p + d)_t h_{d−t}(y) with the
// falling factorial (a)_t. By Leibniz,
//     T_r^(k) = (−1)^r ρ^(−r) Σ_{t ≤ min(k, d)} C(k,t) (−1)^t (p + d)_t ω^(k−t) h_{d−t}(y).
//
// Global basis, b_i = P(x_i), b(x; x) = P(x): T_n = x^n − (I_h y^n)(x), the
// interpolation error of y^n, = ω(x) H_d(x) with H_d(x) = h_d(x_0, …, x_p, x)
// (the divided difference of y^n over p + 2 points), d = n − p − 1. The
// x-derivatives of a divided difference repeat its last point:
// H_d^(t)(x) = t! h_{d−t}(x_0, …, x_p, x, …, x) with x taken t + 1 times, so
//     T_n^(k) = Σ_{t ≤ min(k, d)} C(k,t) t! ω^(k−t) h_{d−t}(x_0, …, x_p, x^(t+1)).
//
// Legendre basis, b_i = L((x − x_i)/ρ) = A P((x − x_i)/ρ) with the constant
// lower-triangular A, A_nr = L_n^(r)(0)/r!: T = A T_scaled, every k.
//
// Plain MLS (Mode::mls) has no FE part: T = b(x; x), the basis at the
// evaluation point itself. Scaled basis: P(0) = e_0, every T^(k), k ≥ 1, is
// 0. Global basis: P(x), T_n^(k) = (n)_k x^(n−k). Legendre basis: A e_0, the
// values L_n(0) = (−1)^(n/2) C(n, n/2)/2^n (0 for odd n), constant in x. The
// scaled and Legendre values are exact in every scalar (dyadic, formed by
// correctly rounded operations), so their companion is 0; x^(n−k) takes
// n − k roundings, so the global one is (n − k) |T_n^(k)|.
//
// Diffuse (GMLS) operator coefficients of order k (EvalOptions::diffuse, MLS
// mode, K = 0): the local fit at x is the polynomial q(y) = b(y; x)ᵀ a with a =
// α for the data, so its k-th derivative at y = x is Σ_j c_j^(k) u_j with
// c_j^(k) = φ_j b_jᵀ M⁻¹ d^k b(y; x)/dy^k |_(y=x): the same N_j with T =
// D^k b(x; x). Scaled basis, b(y; x) = P((x − y)/ρ): T = (−1)^k k!/ρ^k e_k.
// Global, b(y) = P(y): T_n = (n)_k x^(n−k) (the rows the true derivative of
// P(x) has). Legendre, b = L((x − y)/ρ): T_n = (−1)^k L_n^(k)(0)/ρ^k. ρ^k
// takes k − 1 roundings and the division one, k! (exact in double up to
// k = 22) at most k − 1 more: the companion is |T| (global: (n − k + k) |T|)
// and roundoff::rhs's count (≥ 3m + 9) covers the 3k.
//
// Every piece is a sum of products of nonnegative-coefficient recursions, so
// the running-error companion T_bound (Σ|terms|, roundoff.hpp) is the same
// recursion on |u_i|, |y_i|, |x_i|, |x| and |A|; it vanishes with ω at a node.
// In rationals every formula is exact (tests/test_right_hand_side.cpp checks
// them against the direct sum, every basis, every k).
#pragma once

#include "arith/inplace.hpp"
#include "arith/integer_factors.hpp"
#include "model/basis_kind.hpp"
#include "model/legendre_basis.hpp"
#include "model/problem.hpp"  // Mode

#include <algorithm>
#include <vector>

namespace enrich {

/// T^(k) for one (p, m, K, basis), with its scratch made once and reused
/// across points (no allocation per point, none per operation for MPFR or
/// GMP; see inplace.hpp). KK ≥ 0 fixes K at compile time (the batch
/// kernel's loops then unroll); KK = −1 takes it at run time.
template <class S, int KK = -1>
class RightHandSide {
 public:
  /// `diffuse` ≥ 0 (MLS mode, K = 0): T for the diffuse operator coefficients of that order (above).
  RightHandSide(int p, int m, int K, Basis basis, Mode mode = Mode::enriched, int diffuse = -1)
      : p_(p), m_(m), K_(K), d_max_(m - p - 1), diffuse_(diffuse), basis_(basis), mode_(mode), omega_(2 * (K + 1)),
        h_(static_cast<std::size_t>(2 * (K + 2) * std::max(d_max_ + 1, 1))),
        scaled_(static_cast<std::size_t>(2 * (K + 1) * (m + 1))),
        factor_(static_cast<std::size_t>((K + 1) * (K + 1) * std::max(d_max_ + 1, 1))) {
    // The integer factors of the sums over t below, signs included: scaled
    // C(k,t) (−1)^t (p + d)_t, global C(k,t) t!.
    for (int k = 0; k <= K; ++k)
      for (int t = 0; t <= k; ++t)
        for (int d = 0; d <= d_max_; ++d) {
          const long c = basis == Basis::global ? binom(k, t) * falling(t, t) : binom(k, t) * falling(p_ + d, t);
          factor(k, t, d) = t % 2 == 0 || basis == Basis::global ? S(c) : S(-c);
        }
    if (diffuse >= 0) {  // (−1)^k times the column k of D^k b(y; x)·ρ^k (scaled, Legendre bases)
      diffuse_column_.assign(static_cast<std::size_t>(m + 1), S(0));
      if (basis == Basis::legendre) {
        const Matrix<S> D = legendre_derivatives(S(0), m, diffuse);
        for (int n = diffuse; n <= m; ++n) diffuse_column_[static_cast<std::size_t>(n)] = D(n, diffuse);
      } else {
        S& c = diffuse_column_[static_cast<std::size_t>(diffuse)];
        c = 1;
        for (int t = 2; t <= diffuse; ++t) c *= S(t);  // k! in S: 30! exceeds a long
      }
      if (diffuse % 2 == 1)
        for (auto& c : diffuse_column_)
          if (c != 0) c = -c;  // no −0 in the output
    }
    if (basis == Basis::legendre) {
      const Matrix<S> D = legendre_derivatives(S(0), m, m);
      legendre_.assign(static_cast<std::size_t>((m + 1) * (m + 1)), S(0));
      S factorial(1);
      for (int r = 0; r <= m; ++r) {
        if (r > 0) factorial *= S(r);
        for (int n = r; n <= m; ++n) legendre_[static_cast<std::size_t>(n * (m + 1) + r)] = D(n, r) / factorial;
      }
    }
  }

  /// T^(k)_r into T[k·stride + r] for k = 0..K, r = 0..m at x on the element
  /// with nodes x_0..x_p = nodes[0..p]; with Bound also the companion into
  /// T_bound (same layout). ρ is the dilation (scaled and Legendre bases).
  template <bool Bound>
  [[gnu::always_inline]] void operator()(const S* nodes, const S& x, const S& rho, S* T, S* T_bound, int stride) {
    using std::abs;
    for (int k = 0; k <= K(); ++k)
      for (int r = 0; r <= m_; ++r) {
        T[k * stride + r] = 0;
        if constexpr (Bound) T_bound[k * stride + r] = 0;
      }
    if (diffuse_ >= 0) return diffuse_basis<Bound>(x, rho, T, T_bound);
    if (mode_ == Mode::mls) return point_basis<Bound>(x, T, T_bound, stride);
    if (d_max_ < 0) return;  // m ≤ p: T = 0 (Lemma 3.4)
    omega_derivatives<Bound>(nodes, x);
    switch (basis_) {
      case Basis::scaled: return scaled<Bound>(nodes, x, rho, T, T_bound, stride);
      case Basis::global: return global<Bound>(nodes, x, T, T_bound, stride);
      case Basis::legendre: break;
    }
    // T = A T_scaled (A lower triangular; rows r ≤ p of T_scaled are 0).
    const int m1 = m_ + 1;
    S* Ts = scaled_.data();
    S* Ts_bound = Ts + (K_ + 1) * m1;
    scaled<Bound>(nodes, x, rho, Ts, Ts_bound, m1);
    for (int k = 0; k <= K(); ++k)
      for (int n = p_ + 1; n <= m_; ++n)
        for (int r = p_ + 1; r <= n; ++r) {
          const S& a = legendre_[static_cast<std::size_t>(n * m1 + r)];
          ops_.mul_add(T[k * stride + n], a, Ts[k * m1 + r]);
          if constexpr (Bound) T_bound[k * stride + n] += abs(a) * Ts_bound[k * m1 + r];
        }
  }

 private:
  int K() const { return KK >= 0 ? KK : K_; }
  S& factor(int k, int t, int d) { return factor_[static_cast<std::size_t>((k * (K_ + 1) + t) * (d_max_ + 1) + d)]; }
  S& om(int s) { return omega_[static_cast<std::size_t>(s)]; }
  S& om_abs(int s) { return omega_[static_cast<std::size_t>(K_ + 1 + s)]; }
  /// h[t][d], and its companion, in the scratch of (K + 2) rows.
  S& h(int t, int d) { return h_[static_cast<std::size_t>(t * (d_max_ + 1) + d)]; }
  S& h_abs(int t, int d) { return h_[static_cast<std::size_t>((K_ + 2 + t) * (d_max_ + 1) + d)]; }

  /// ω^(s)(x), s = 0..K: (f·(x − x_i))^(s) = f^(s)·(x − x_i) + s·f^(s−1).
  template <bool Bound>
  [[gnu::always_inline]] void omega_derivatives(const S* nodes, const S& x) {
    using std::abs;
    for (int s = 0; s <= K(); ++s) {
      om(s) = s == 0 ? 1 : 0;
      if constexpr (Bound) om_abs(s) = s == 0 ? 1 : 0;
    }
    for (int i = 0; i <= p_; ++i) {
      InPlace<S>::sub(u_, x, nodes[i]);
      if constexpr (Bound) ua_ = abs(u_);
      for (int s = std::min(K(), i + 1); s >= 1; --s) {
        v_ = om(s - 1);
        if (s != 1) v_ *= s;  // s·f^(s−1)
        ops_.mul_add_to(om(s), om(s), u_, v_);
        if constexpr (Bound) {
          v_ = om_abs(s - 1);
          if (s != 1) v_ *= s;
          om_abs(s) = om_abs(s) * ua_ + v_;
        }
      }
      InPlace<S>::mul(om(0), om(0), u_);
      if constexpr (Bound) om_abs(0) *= ua_;
    }
  }

  /// Row t of h: h_d over the values `y` seen so far, d = 0..d_max, advanced
  /// by one more value: h_d(Y ∪ {y}) = h_d(Y) + y h_{d−1}(Y ∪ {y}).
  template <bool Bound>
  [[gnu::always_inline]] void absorb(int t, const S& y) {
    using std::abs;
    for (int d = 1; d <= d_max_; ++d) ops_.mul_add(h(t, d), y, h(t, d - 1));
    if constexpr (Bound) {
      ya_ = abs(y);
      for (int d = 1; d <= d_max_; ++d) h_abs(t, d) += ya_ * h_abs(t, d - 1);
    }
  }
  template <bool Bound>
  void start_row(int t) {
    for (int d = 0; d <= d_max_; ++d) {
      h(t, d) = d == 0 ? 1 : 0;
      if constexpr (Bound) h_abs(t, d) = d == 0 ? 1 : 0;
    }
  }
  template <bool Bound>
  void copy_row(int to, int from) {
    for (int d = 0; d <= d_max_; ++d) {
      h(to, d) = h(from, d);
      if constexpr (Bound) h_abs(to, d) = h_abs(from, d);
    }
  }

  /// MLS: T = b(x; x) (see the top of the file).
  template <bool Bound>
  void point_basis(const S& x, S* T, S* T_bound, int stride) {
    using std::abs;
    switch (basis_) {
      case Basis::scaled: T[0] = 1; return;
      case Basis::legendre:
        for (int n = 0; n <= m_; ++n) T[n] = legendre_[static_cast<std::size_t>(n * (m_ + 1))];
        return;
      case Basis::global: break;
    }
    for (int k = 0; k <= K(); ++k)
      for (int n = k; n <= m_; ++n) {
        S& out = T[k * stride + n];
        out = S(falling(n, k));
        for (int t = 0; t < n - k; ++t) out *= x;
        if constexpr (Bound) T_bound[k * stride + n] = S(n - k) * abs(out);
      }
  }

  /// Diffuse operator of order k = diffuse_: T = D^k b(x; x) (see the top of the file).
  template <bool Bound>
  void diffuse_basis(const S& x, const S& rho, S* T, S* T_bound) {
    using std::abs;
    const int k = diffuse_;
    if (basis_ == Basis::global) {
      for (int n = k; n <= m_; ++n) {
        T[n] = 1;
        for (int t = n - k + 1; t <= n; ++t) T[n] *= S(t);  // (n)_k in S
        for (int t = 0; t < n - k; ++t) T[n] *= x;
        if constexpr (Bound) T_bound[n] = S(n) * abs(T[n]);
      }
      return;
    }
    rho_r_ = 1;
    for (int t = 0; t < k; ++t) InPlace<S>::mul(rho_r_, rho_r_, rho);
    for (int n = k; n <= m_; ++n) {
      InPlace<S>::div(T[n], diffuse_column_[static_cast<std::size_t>(n)], rho_r_);
      if constexpr (Bound) T_bound[n] = abs(T[n]);
    }
  }

  template <bool Bound>
  [[gnu::always_inline]] void scaled(const S* nodes, const S& x, const S& rho, S* T, S* T_bound, int stride) {
    using std::abs;
    start_row<Bound>(0);
    for (int i = 0; i <= p_; ++i) {
      InPlace<S>::sub(y_, nodes[i], x);  // y_i = x_i − x
      absorb<Bound>(0, y_);
    }
    rho_r_ = 1;
    for (int r = 1; r <= m_; ++r) {
      InPlace<S>::mul(rho_r_, rho_r_, rho);
      if (r <= p_) continue;
      const int d = r - p_ - 1;
      for (int k = 0; k <= K(); ++k) {
        S& out = T[k * stride + r];
        out = 0;
        if constexpr (Bound) T_bound[k * stride + r] = 0;
        for (int t = 0; t <= std::min(k, d); ++t) {
          InPlace<S>::mul(w_, om(k - t), h(0, d - t));
          ops_.mul_add(out, factor(k, t, d), w_);
          if constexpr (Bound) T_bound[k * stride + r] += abs(factor(k, t, d)) * om_abs(k - t) * h_abs(0, d - t);
        }
        InPlace<S>::div(out, out, rho_r_);
        if (r % 2 == 1) InPlace<S>::neg(out);
        if constexpr (Bound) T_bound[k * stride + r] /= rho_r_;
      }
    }
  }

  template <bool Bound>
  void global(const S* nodes, const S& x, S* T, S* T_bound, int stride) {
    // Row K + 1 holds h_d(x_0..x_p); row t, h_d(x_0..x_p, x^(t+1)).
    start_row<Bound>(K_ + 1);
    for (int i = 0; i <= p_; ++i) absorb<Bound>(K_ + 1, nodes[i]);
    for (int t = 0; t <= K(); ++t) {
      copy_row<Bound>(t, t == 0 ? K_ + 1 : t - 1);
      absorb<Bound>(t, x);
    }
    for (int n = p_ + 1; n <= m_; ++n) {
      const int d = n - p_ - 1;
      for (int k = 0; k <= K(); ++k)
        for (int t = 0; t <= std::min(k, d); ++t) {
          InPlace<S>::mul(w_, om(k - t), h(t, d - t));
          ops_.mul_add(T[k * stride + n], factor(k, t, d), w_);
          if constexpr (Bound) T_bound[k * stride + n] += factor(k, t, d) * om_abs(k - t) * h_abs(t, d - t);
        }
    }
  }

  int p_, m_, K_, d_max_, diffuse_;
  Basis basis_;
  Mode mode_;
  std::vector<S> omega_, h_, scaled_, factor_, legendre_, diffuse_column_;
  S u_, ua_, v_, w_, y_, ya_, rho_r_;
  InPlace<S> ops_;
};

}  // namespace enrich
