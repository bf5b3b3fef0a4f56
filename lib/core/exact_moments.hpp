// The neighbour phases of the exact batch (batch_kernel.hpp) on one common
// denominator: z_j, φ^(i)(z_j) and the window moments ν_(i,k) of a point
// (operator()), and d^k N_j^ρ/dx^k by (3.24) (shapes()), computed in integers
// with one rational normalisation per output value instead of one per
// operation (a GMP rational add or multiply spends most of its time in gcds).
//
// With E = lcm(den x, den x_j) and ρ = ρ_n/ρ_d, every z_j = (x − x_j)/ρ is
// A_j / C with integers A_j = (x − x_j) E ρ_d and C = E ρ_n > 0. On a spline
// piece in t (t = r or s = 1 − r, r = |z|), t = T_j / C with T_j = |A_j| or
// C − |A_j|, and with L the common denominator of the piece coefficients
// (n)_i c_n of Window::derivatives and d the highest degree of a piece,
//     φ^(i)(z_j) = ± Φ_(i,j) / (L C^(d−i)),  Φ_(i,j) = Σ_n L (n)_i c_n T_j^(n−i) C^(d−n),
// so ν_(i,k) = Σ_j φ^(i)(z_j) z_j^k = V_(i,k) / (L C^(d−i+k)) with the integer
// sums V_(i,k) = Σ_j ±Φ_(i,j) A_j^k. The values are the generic loop's, exactly
// (tests/test_fast_batch.cpp compares the exact batch with evaluate()).
#pragma once

#include "arith/numeric_types.hpp"
#include "core/kernel_common.hpp"
#include "model/window.hpp"

#include <gmp.h>

#include <stdexcept>
#include <vector>

namespace enrich::core::detail {

/// An mpz_t that lives as long as the work space (no allocation after warm-up).
class Mpz {
 public:
  Mpz() { mpz_init(v_); }
  ~Mpz() { mpz_clear(v_); }
  Mpz(const Mpz&) = delete;
  Mpz& operator=(const Mpz&) = delete;
  Mpz(Mpz&& o) noexcept {
    mpz_init(v_);
    mpz_swap(v_, o.v_);
  }
  mpz_ptr get() { return v_; }
  mpz_srcptr get() const { return v_; }

 private:
  mpz_t v_;
};

template <int KK, int Cap>
class ExactMoments {
 public:
  ExactMoments(const Window& window, int stride) : A_(static_cast<std::size_t>(stride)) {
    if (!window.is_rational()) throw std::logic_error("the exact batch needs a rational window");
    for (auto& Phi : Phi_) Phi.resize(static_cast<std::size_t>(stride));
    open_ = window.open();
    degree = window.degree();
    mpz_set_ui(L_.get(), 1);
    for (const auto& piece : window.pieces())
      for (const auto& c : piece.c) mpz_lcm(L_.get(), L_.get(), mpq_denref(c.backend().data()));
    pieces_.resize(window.pieces().size());
    for (std::size_t p = 0; p < pieces_.size(); ++p) {
      const WindowPiece& wp = window.pieces()[p];
      Piece& pc = pieces_[p];
      pc.in_s = wp.in_s;
      pc.end_num = numerator(wp.end);
      pc.end_den = denominator(wp.end);
      pc.c.resize(static_cast<std::size_t>((KK + 1) * (degree + 1)));
      for (int i = 0; i <= KK; ++i)
        for (int n = 0; n <= degree; ++n) {
          // L (n)_i c_n, an integer: c_n = num/den with den | L.
          mpz_ptr v = pc.at(i, n, degree);
          if (n < i || n >= static_cast<int>(wp.c.size())) {
            mpz_set_ui(v, 0);
            continue;
          }
          mpq_srcptr cn = wp.c[static_cast<std::size_t>(n)].backend().data();
          mpz_divexact(v, L_.get(), mpq_denref(cn));
          mpz_mul(v, v, mpq_numref(cn));
          mpz_mul_si(v, v, falling(n, i));
        }
    }
  }

  /// Fills z[0..n), phi[i·padded + j] and nu[i][0..nm) for the neighbours
  /// xp[0..n) of x; returns how many have φ > 0.
  int operator()(const Rational& x, const Rational* xp, const Rational& rho, int n, int nm, Rational* z,
                 Rational* phi, int padded, Rational (&nu)[max_derivative + 1][2 * Cap - 1]) {
    mpz_ptr E = E_.get(), C = C_.get(), t = t_.get(), u = u_.get(), w = scratch_.get();
    mpq_srcptr xq = x.backend().data();
    // E = lcm(den x, den x_j); A_j = (x − x_j) E ρ_d; C = E ρ_n.
    mpz_set(E, mpq_denref(xq));
    for (int j = 0; j < n; ++j) mpz_lcm(E, E, mpq_denref(xp[j].backend().data()));
    mpq_srcptr rq = rho.backend().data();
    mpz_mul(C, E, mpq_numref(rq));
    mpz_divexact(t, E, mpq_denref(xq));
    mpz_mul(t, t, mpq_numref(xq));  // x E
    for (int j = 0; j < n; ++j) {
      mpq_srcptr xj = xp[j].backend().data();
      mpz_ptr a = A_[static_cast<std::size_t>(j)].get();
      mpz_divexact(u, E, mpq_denref(xj));
      mpz_mul(u, u, mpq_numref(xj));  // x_j E
      mpz_sub(a, t, u);
      mpz_mul(a, a, mpq_denref(rq));
    }
    // C^e for e ≤ degree + nm − 1, the denominators below.
    const int powers = degree + nm;
    if (static_cast<int>(Cpow_.size()) < powers) Cpow_.resize(static_cast<std::size_t>(powers));
    mpz_set_ui(Cpow_[0].get(), 1);
    for (int e = 1; e < powers; ++e) mpz_mul(Cpow_[static_cast<std::size_t>(e)].get(), Cpow_[static_cast<std::size_t>(e - 1)].get(), C);

    // Φ_(i,j) by a homogeneous Horner scheme in (T_j, C).
    int positive = 0;
    for (int j = 0; j < n; ++j) {
      mpz_srcptr a = A_[static_cast<std::size_t>(j)].get();
      mpz_abs(t, a);  // |A_j|
      const int edge = mpz_cmp(t, C);
      const bool inside = open_ ? edge < 0 : edge <= 0;
      std::size_t piece = 0;  // the first with |A_j| end_den ≤ end_num C
      for (; piece + 1 < pieces_.size(); ++piece) {
        mpz_mul(u, t, pieces_[piece].end_den.backend().data());
        mpz_mul(w, C, pieces_[piece].end_num.backend().data());
        if (mpz_cmp(u, w) <= 0) break;
      }
      Piece& pc = pieces_[piece];
      if (pc.in_s) mpz_sub(t, C, t);  // T_j
      const bool negative = mpz_sgn(a) < 0;
      for (int i = 0; i <= KK; ++i) {
        mpz_ptr v = Phi_[i][static_cast<std::size_t>(j)].get();
        if (!inside) {
          mpz_set_ui(v, 0);
          continue;
        }
        mpz_set(v, pc.at(i, degree, degree));
        for (int nn = degree - 1; nn >= i; --nn) {
          mpz_mul(v, v, t);
          mpz_addmul(v, pc.at(i, nn, degree), Cpow_[static_cast<std::size_t>(degree - nn)].get());
        }
        if (i % 2 == 1 && negative != pc.in_s) mpz_neg(v, v);
      }
      if (mpz_sgn(Phi_[0][static_cast<std::size_t>(j)].get()) > 0) ++positive;
    }

    // V_(i,k) = Σ_j Φ_(i,j) A_j^k, then ν = V / (L C^(d−i+k)), z and φ.
    for (int i = 0; i <= KK; ++i) {
      for (int k = 0; k < nm; ++k) mpz_set_ui(V_[i][k].get(), 0);
      for (int j = 0; j < n; ++j) {
        mpz_set(u, Phi_[i][static_cast<std::size_t>(j)].get());
        for (int k = 0; k < nm; ++k) {
          mpz_add(V_[i][k].get(), V_[i][k].get(), u);
          if (k + 1 < nm) mpz_mul(u, u, A_[static_cast<std::size_t>(j)].get());
        }
      }
      for (int k = 0; k < nm; ++k)
        set_ratio(nu[i][k], V_[i][k].get(), Cpow_[static_cast<std::size_t>(degree - i + k)].get(), true);
    }
    for (int j = 0; j < n; ++j) {
      set_ratio(z[j], A_[static_cast<std::size_t>(j)].get(), C, false);
      for (int i = 0; i <= KK; ++i)
        set_ratio(phi[i * padded + j], Phi_[i][static_cast<std::size_t>(j)].get(),
                  Cpow_[static_cast<std::size_t>(degree - i)].get(), true);
    }
    return positive;
  }

  /// (3.24) for the same point on the same common denominator: with
  /// q_s^(t)(z) = Σ_a c_a z^a (c = α^(s), or β_(s,t) for t ≥ 1, rationals put
  /// over D_(s,t)), q_s^(t)(A_j/C) = Q_(s,t,j) / (D_(s,t) C^(m−t)) for the
  /// integer Q = Σ_a D c_a A_j^a C^(m−t−a); every term φ^(k−s−t) q_s^(t) of
  /// d^k N_j^ρ/dx^k then has the denominator L D_(s,t) C^(d−k+s+m), and with
  /// ρ = ρ_n/ρ_d the whole sum is one integer over L C^(d−k+m) H_k,
  /// H_k = lcm_s(ρ_n^(k−s) G_s C^s), G_s = lcm_t D_(s,t). One gcd per value.
  /// `coef(s, t)` gives c for (s, t); Nq[j (KK+1) + k] receives the values.
  template <class Coefficients>
  void shapes(Coefficients coef, int m, const Rational& rho, int n, Rational* Nq) {
    mpq_srcptr rq = rho.backend().data();
    mpz_ptr u = u_.get(), t = t_.get();
    // P_(s,t),a = D_(s,t) c_a and g_(s,t) = G_s / D_(s,t).
    for (int s = 0; s <= KK; ++s) {
      mpz_set_ui(G_[s].get(), 1);
      for (int tt = 0; tt <= KK - s; ++tt) {
        const Rational* c = coef(s, tt);
        mpz_ptr D = D_[s][tt].get();
        mpz_set_ui(D, 1);
        for (int a = 0; a <= m - tt; ++a) mpz_lcm(D, D, mpq_denref(c[a].backend().data()));
        for (int a = 0; a <= m - tt; ++a) {
          mpq_srcptr ca = c[a].backend().data();
          mpz_divexact(P_[s][tt][a].get(), D, mpq_denref(ca));
          mpz_mul(P_[s][tt][a].get(), P_[s][tt][a].get(), mpq_numref(ca));
        }
        mpz_lcm(G_[s].get(), G_[s].get(), D);
      }
      for (int tt = 0; tt <= KK - s; ++tt) mpz_divexact(g_[s][tt].get(), G_[s].get(), D_[s][tt].get());
    }
    // H_k and f_(k,s) = C(k,s) ρ_d^(k−s) H_k / (ρ_n^(k−s) G_s C^s); den_k = L C^(d−k+m) H_k.
    for (int k = 0; k <= KK; ++k) {
      mpz_ptr H = H_[k].get();
      mpz_set_ui(H, 1);
      for (int s = 0; s <= k; ++s) {
        mpz_pow_ui(u, mpq_numref(rq), static_cast<unsigned long>(k - s));
        mpz_mul(u, u, G_[s].get());
        mpz_mul(u, u, Cpow_[static_cast<std::size_t>(s)].get());
        mpz_set(w_[k][s].get(), u);  // ρ_n^(k−s) G_s C^s
        mpz_lcm(H, H, u);
      }
      for (int s = 0; s <= k; ++s) {
        mpz_ptr f = f_[k][s].get();
        mpz_divexact(f, H, w_[k][s].get());
        mpz_pow_ui(u, mpq_denref(rq), static_cast<unsigned long>(k - s));
        mpz_mul(f, f, u);
        long binomial = 1;
        for (int i = 1; i <= s; ++i) binomial = binomial * (k - s + i) / i;
        mpz_mul_si(f, f, binomial);
      }
      mpz_mul(den_[k].get(), L_.get(), Cpow_[static_cast<std::size_t>(degree - k + m)].get());
      mpz_mul(den_[k].get(), den_[k].get(), H);
    }
    for (int j = 0; j < n; ++j) {
      mpz_srcptr a = A_[static_cast<std::size_t>(j)].get();
      for (int s = 0; s <= KK; ++s)
        for (int tt = 0; tt <= KK - s; ++tt) {  // homogeneous Horner for Q_(s,t,j)
          const int d = m - tt;
          mpz_ptr v = Q_[s][tt].get();
          if (d < 0) {  // q_s^(t) = 0 for t > m (MLS mode: m < K)
            mpz_set_ui(v, 0);
            continue;
          }
          mpz_set(v, P_[s][tt][d].get());
          for (int i = d - 1; i >= 0; --i) {
            mpz_mul(v, v, a);
            mpz_addmul(v, P_[s][tt][i].get(), Cpow_[static_cast<std::size_t>(d - i)].get());
          }
        }
      for (int k = 0; k <= KK; ++k) {
        mpz_ptr num = num_.get();
        mpz_set_ui(num, 0);
        for (int s = 0; s <= k; ++s) {
          mpz_set_ui(t, 0);  // I_(k,s) = Σ_t C(k−s,t) g_(s,t) Φ_(k−s−t) Q_(s,t)
          for (int tt = 0; tt <= k - s; ++tt) {
            mpz_mul(u, Phi_[k - s - tt][static_cast<std::size_t>(j)].get(), Q_[s][tt].get());
            mpz_mul(u, u, g_[s][tt].get());
            long binomial = 1;
            for (int i = 1; i <= tt; ++i) binomial = binomial * (k - s - tt + i) / i;
            if (binomial != 1) mpz_mul_si(u, u, binomial);
            mpz_add(t, t, u);
          }
          mpz_addmul(num, f_[k][s].get(), t);
        }
        mpq_ptr r = Nq[j * (KK + 1) + k].backend().data();
        mpz_set(mpq_numref(r), num);
        mpz_set(mpq_denref(r), den_[k].get());
        mpq_canonicalize(r);
      }
    }
  }

 private:
  /// q ← num / (den · L if `times_L`), in lowest terms.
  void set_ratio(Rational& q, mpz_srcptr num, mpz_srcptr den, bool times_L) {
    mpq_ptr r = q.backend().data();
    mpz_set(mpq_numref(r), num);
    if (times_L) {
      mpz_mul(mpq_denref(r), den, L_.get());
    } else {
      mpz_set(mpq_denref(r), den);
    }
    mpq_canonicalize(r);
  }

  std::vector<Mpz> A_, Phi_[KK + 1], Cpow_;
  Mpz V_[KK + 1][2 * Cap - 1];
  /// A window piece: its end end_num/end_den and L (n)_i c_n at i (degree + 1) + n.
  struct Piece {
    bool in_s = false;
    Integer end_num, end_den;
    std::vector<Mpz> c;
    mpz_ptr at(int i, int n, int degree) { return c[static_cast<std::size_t>(i * (degree + 1) + n)].get(); }
  };
  std::vector<Piece> pieces_;
  int degree = 0;  // the highest degree of a piece
  bool open_ = false;
  // shapes(): P_(s,t),a, D_(s,t), g_(s,t), G_s, H_k, f_(k,s), ρ_n^(k−s) G_s C^s, den_k, Q_(s,t).
  Mpz P_[KK + 1][KK + 1][Cap], D_[KK + 1][KK + 1], g_[KK + 1][KK + 1], G_[KK + 1], H_[KK + 1];
  Mpz f_[KK + 1][KK + 1], w_[KK + 1][KK + 1], den_[KK + 1], Q_[KK + 1][KK + 1], num_;
  Mpz L_, E_, C_, t_, u_, scratch_;
};

}  // namespace enrich::core::detail
