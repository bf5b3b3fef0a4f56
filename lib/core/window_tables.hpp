// The window's piecewise Horner tables in the batch's scalar (batch_kernel.hpp).
#pragma once

#include "arith/inplace.hpp"
#include "core/kernel_common.hpp"
#include "model/window.hpp"

#include <limits>
#include <type_traits>
#include <vector>

namespace enrich::core::detail {

/// φ^(k)(z), k = 0..KK, by the piecewise Horner scheme of Window::derivatives
/// with its coefficient tables (n)_k c_n built once in S (the same roundings
/// of the same rationals, so the same φ^(k) in every scalar).
template <class S>
struct WindowTables {
  struct None {};
  struct Piece {
    bool in_s = false;
    int top = 0;                ///< highest n with c_n ≠ 0
    S end_num, end_den;         ///< the piece holds r·end_den ≤ end_num
    std::vector<S> c;           ///< c[k (top + 1) + n] = (n)_k c_n
    const S& at(int k, int n) const { return c[static_cast<std::size_t>(k * (top + 1) + n)]; }
    /// The same table for the branch-free float path (top ≤ 4).
    std::conditional_t<std::is_floating_point_v<S>, S[max_derivative + 1][5], None> small;
  };

  /// (n)_k c_n rounded once into S. In hardware floats, where the integer
  /// product f · num(c) and den(c) are exact in S, by one IEEE division (the
  /// same correctly rounded value, without GMP: an evaluator sets these up
  /// for every point it is made for).
  static S coefficient(const Rational& c, long long f) {
    if constexpr (std::is_floating_point_v<S>) {
      constexpr std::size_t bits = std::numeric_limits<S>::digits < 63 ? std::numeric_limits<S>::digits : 63;
      mpz_srcptr num = mpq_numref(c.backend().data()), den = mpq_denref(c.backend().data());
      if (f > 0 && f < 1024 && mpz_sizeinbase(num, 2) + 10 <= bits && mpz_sizeinbase(den, 2) <= bits)
        return static_cast<S>(mpz_get_si(num) * f) / static_cast<S>(mpz_get_si(den));
    }
    return ScalarTraits<S>::from_rational(Rational(c * f));
  }

  /// An integer in S: exactly where it fits, else rounded once.
  static S integer(mpz_srcptr z) {
    if constexpr (std::is_floating_point_v<S>)
      if (mpz_sizeinbase(z, 2) < 63) return static_cast<S>(mpz_get_si(z));
    Rational q;
    mpq_set_z(q.backend().data(), z);
    return ScalarTraits<S>::from_rational(q);
  }

  explicit WindowTables(const Window& w) : window(w) {
    pieces.reserve(w.pieces().size());
    if (w.kind() == WindowKind::gaussian) return;
    for (const auto& wp : w.pieces()) {
      Piece& t = pieces.emplace_back();
      t.in_s = wp.in_s;
      t.top = static_cast<int>(wp.c.size()) - 1;
      t.end_num = integer(mpq_numref(wp.end.backend().data()));
      t.end_den = integer(mpq_denref(wp.end.backend().data()));
      t.c.assign(static_cast<std::size_t>((max_derivative + 1) * (t.top + 1)), S(0));
      for (int k = 0; k <= max_derivative; ++k)
        for (int n = k; n <= t.top; ++n)
          t.c[static_cast<std::size_t>(k * (t.top + 1) + n)] = coefficient(wp.c[static_cast<std::size_t>(n)], falling(n, k));
      if constexpr (std::is_floating_point_v<S>)
        for (int k = 0; k <= max_derivative; ++k)
          for (int n = 0; n < 5; ++n) t.small[k][n] = n <= t.top ? t.at(k, n) : S(0);
    }
    // The float path evaluates both pieces of a two-piece window split at
    // 1/2 (or the one piece of a one-piece window) and selects, branch-free.
    branch_free = std::is_floating_point_v<S> && !w.open() && pieces.size() <= 2 &&
                  (pieces.size() == 1 || w.pieces()[0].end == Rational(1, 2));
    for (const auto& p : pieces) branch_free = branch_free && p.top <= 4;
  }

  /// φ^(k)(z) for k ≤ KK into out[k · step]; `r`, `t` are scratch.
  template <int KK>
  void operator()(const S& z, S* out, S& r, S& t, int step) const {
    using std::abs;
    r = abs(z);
    if (!window.inside(r)) {
      for (int k = 0; k <= KK; ++k) out[k * step] = 0;
      return;
    }
    if (window.kind() == WindowKind::gaussian) {
      S values[KK + 1];
      window.derivatives(z, KK, values);
      for (int k = 0; k <= KK; ++k) out[k * step] = values[k];
      return;
    }
    std::size_t p = 0;
    for (; p + 1 < pieces.size(); ++p) {
      InPlace<S>::mul(t, r, pieces[p].end_den);
      if (t <= pieces[p].end_num) break;
    }
    const Piece& pc = pieces[p];
    if (pc.in_s) {
      t = 1;
      t -= r;
    } else {
      t = r;
    }
    const bool negative = z < 0;
    for (int k = 0; k <= KK; ++k) {
      S& v = out[k * step];
      if (k > pc.top) {
        v = 0;
        continue;
      }
      v = pc.at(k, pc.top);
      for (int n = pc.top - 1; n >= k; --n) {
        InPlace<S>::mul(v, v, t);
        v += pc.at(k, n);
      }
      if ((negative && k % 2 == 1) != (pc.in_s && k % 2 == 1)) InPlace<S>::neg(v);
    }
  }

  const Window& window;
  std::vector<Piece> pieces;
  bool branch_free = false;
};

}  // namespace enrich::core::detail
