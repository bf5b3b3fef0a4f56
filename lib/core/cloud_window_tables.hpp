// The window of a point cloud (model/cloud_window.hpp) evaluated in a scalar
// S from coefficient tables built once in S: w and its z-derivatives up to
// order 2 in the slots of derivative_slots. The tables hold the same
// roundings of the same rationals as a conversion at every use would (each
// coefficient (n)_k c_n rounded once into S, the piece ends as integers), so
// the values do not depend on whether a table is reused; they only spare
// every neighbour of every point the conversions from GMP.
//   tensor  w = Π_i φ(z_i): the 1D window's tables (core/window_tables.hpp);
//   radial in squares  w = ψ(s), s = ‖z‖²: ∂_i w = 2ψ′ z_i,
//           ∂_ik w = 4ψ″ z_i z_k + 2ψ′ δ_ik, ψ by Horner in s or t = 1 − s;
//   radial by the root  w = φ(r), r = √s: ∂_i w = φ′ z_i/r,
//           ∂_ik w = φ″ z_i z_k/r² + (φ′/r)(δ_ik − z_i z_k/r²), and at r = 0
//           (φ′(0) = 0 for a window that is C¹ on R) the limits 0 and φ″(0) δ_ik.
#pragma once

#include "core/window_tables.hpp"
#include "model/cloud_window.hpp"

#include <stdexcept>
#include <vector>

namespace enrich {

template <class S>
class CloudWindowTables {
 public:
  explicit CloudWindowTables(const CloudWindow& w) : window_(w), phi_(w.window()) {
    if (!w.in_squares()) return;
    for (const auto& piece : w.square_pieces()) {
      Square& sq = squares_.emplace_back();
      sq.in_t = piece.in_t;
      sq.top = static_cast<int>(piece.c.size()) - 1;
      sq.end_num = Tables::integer(mpq_numref(piece.end.backend().data()));
      sq.end_den = Tables::integer(mpq_denref(piece.end.backend().data()));
      sq.c.assign(static_cast<std::size_t>(3 * (sq.top + 1)), S(0));
      for (int k = 0; k <= 2; ++k)
        for (int n = k; n <= sq.top; ++n) sq.c[static_cast<std::size_t>(k * (sq.top + 1) + n)] = Tables::coefficient(piece.c[static_cast<std::size_t>(n)], falling(n, k));
    }
  }

  const CloudWindow& window() const { return window_; }

  /// w and its z-derivatives up to order K ≤ 2 at z (d entries) into
  /// out[0..derivative_slots(d, K)); false (and zeros) outside the support.
  bool values(const S* z, int d, int K, S* out) const {
    const int slots = derivative_slots(d, K);
    for (int q = 0; q < slots; ++q) out[q] = S(0);
    if (!window_.contains(z, d)) return false;
    if (window_.form() == WindowForm::tensor) {
      tensor(z, d, K, out);
      return true;
    }
    S s(0);
    for (int i = 0; i < d; ++i) s += z[i] * z[i];
    if (window_.in_squares())
      radial_in_squares(s, z, d, K, out);
    else
      radial_by_root(s, z, d, K, out);
    return true;
  }

 private:
  using Tables = core::detail::WindowTables<S>;
  struct Square {
    bool in_t = false;
    int top = 0;
    S end_num, end_den;  ///< the piece holds s · end_den ≤ end_num
    std::vector<S> c;    ///< c[k (top + 1) + n] = (n)_k c_n
  };

  /// φ^(k)(z), k = 0..K, from the 1D tables.
  void phi(const S& z, int K, S* out) const {
    S r, t;
    if (K == 0) phi_.template operator()<0>(z, out, r, t, 1);
    else if (K == 1) phi_.template operator()<1>(z, out, r, t, 1);
    else phi_.template operator()<2>(z, out, r, t, 1);
  }

  void radial_in_squares(const S& s, const S* z, int d, int K, S* out) const {
    std::size_t p = 0;
    while (p + 1 < squares_.size() && !(s * squares_[p].end_den <= squares_[p].end_num)) ++p;
    const Square& sq = squares_[p];
    const S t = sq.in_t ? S(S(1) - s) : s;
    S psi[3] = {S(0), S(0), S(0)};
    for (int k = 0; k <= K; ++k) {
      S v(0);
      for (int n = sq.top; n >= k; --n) v = v * t + sq.c[static_cast<std::size_t>(k * (sq.top + 1) + n)];
      psi[k] = (sq.in_t && k % 2 == 1) ? S(-v) : v;  // d/ds = −d/dt
    }
    out[0] = psi[0];
    if (K < 1) return;
    for (int i = 0; i < d; ++i) out[gradient_slot(i)] = S(2) * psi[1] * z[i];
    if (K < 2) return;
    for (int i = 0; i < d; ++i)
      for (int k = i; k < d; ++k) {
        S v = S(4) * psi[2] * z[i] * z[k];
        if (i == k) v += S(2) * psi[1];
        out[hessian_slot(d, i, k)] = v;
      }
  }

  void radial_by_root(const S& s, const S* z, int d, int K, S* out) const {
    using std::sqrt;
    if constexpr (is_exact_v<S>) {
      throw std::logic_error("the radial " + window_.window().name() + " window is not rational");
    } else {
      const S r = sqrt(s);
      S f[3];
      phi(r, K, f);
      out[0] = f[0];
      if (K < 1) return;
      const bool origin = r == S(0);
      for (int i = 0; i < d; ++i) out[gradient_slot(i)] = origin ? S(0) : S(f[1] * z[i] / r);
      if (K < 2) return;
      for (int i = 0; i < d; ++i)
        for (int k = i; k < d; ++k) {
          S v;
          if (origin) {
            v = i == k ? f[2] : S(0);
          } else {
            const S u = z[i] * z[k] / s;
            v = f[2] * u + f[1] / r * (S(i == k ? 1 : 0) - u);
          }
          out[hessian_slot(d, i, k)] = v;
        }
    }
  }

  void tensor(const S* z, int d, int K, S* out) const {
    S f[max_dimension][3];
    for (int i = 0; i < d; ++i) phi(z[i], K, f[i]);
    // The product of the factors with derivative orders a_i.
    auto product = [&](int i1, int o1, int i2, int o2) {
      S v(1);
      for (int i = 0; i < d; ++i) {
        int o = 0;
        if (i == i1) o += o1;
        if (i == i2) o += o2;
        v *= f[i][o];
      }
      return v;
    };
    out[0] = product(-1, 0, -1, 0);
    if (K < 1) return;
    for (int i = 0; i < d; ++i) out[gradient_slot(i)] = product(i, 1, -1, 0);
    if (K < 2) return;
    for (int i = 0; i < d; ++i)
      for (int k = i; k < d; ++k) out[hessian_slot(d, i, k)] = product(i, 1, k, 1);
  }

  const CloudWindow& window_;
  Tables phi_;
  std::vector<Square> squares_;
};

}  // namespace enrich
