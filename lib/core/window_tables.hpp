// The window's piecewise Horner tables in the batch's scalar (batch_kernel.hpp).
#pragma once

#include "arith/inplace.hpp"
#include "core/kernel_common.hpp"
#include "model/window.hpp"

namespace enrich::core::detail {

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

  /// φ^(k)(z) for k ≤ KK into out[k · step]; `r`, `t` are scratch.
  template <int KK>
  void operator()(const S& z, S* out, S& r, S& t, int step) const {
    using std::abs;
    r = abs(z);
    if (r > 1) {
      for (int k = 0; k <= KK; ++k) out[k * step] = 0;
      return;
    }
    if (window.kind() == WindowKind::gaussian) {
      S values[KK + 1];
      window.derivatives(z, KK, values);
      for (int k = 0; k <= KK; ++k) out[k * step] = values[k];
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
      S& v = out[k * step];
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

}  // namespace enrich::core::detail
