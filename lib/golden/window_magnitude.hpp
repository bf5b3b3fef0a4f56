// The running-error companion of the window derivatives: the same Horner
// sums as Window::derivatives (window.hpp) with every coefficient replaced by
// its absolute value,
//   |φ|^(k)(z) = Σ_{n ≥ k} |c_n| n!/(n−k)! t^(n−k),  t = r = |z| or t = 1 − r
// (the piece's variable, window.hpp), 0 outside the support, on the piece
// that holds r. Horner's rule in floating point satisfies
// |fl(φ^(k)) − φ^(k)| ≤ γ_{2d} |φ|^(k) (Higham §5.1), so near the edge of the
// support, where φ itself vanishes like a power of 1 − r, the error is set by
// this magnitude, not by |φ|. The Gaussian's magnitude is |φ^(k)| itself, and
// for the shifted one's value (e + g(1))/(1 − g(1)).
#pragma once

#include "model/window.hpp"

namespace enrich::golden {

template <class S>
void window_magnitudes(const Window& window, const S& z, int K, S* out) {
  using std::abs;
  for (int k = 0; k <= K; ++k) out[k] = S(0);
  const S r = abs(z);
  if (!window.inside(r)) return;
  if (window.kind() == WindowKind::gaussian) {
    window.derivatives(z, K, out);
    for (int k = 0; k <= K; ++k) out[k] = abs(out[k]);
    // Shifted, φ = (e − g(1))/(1 − g(1)) cancels towards the edge: its
    // rounding is relative to (e + g(1))/(1 − g(1)).
    if constexpr (!is_exact_v<S>)  // (the exact engine refuses the Gaussian)
      if (window.gaussian_shifted()) {
        using std::exp;
        const S tail = exp(-ScalarTraits<S>::from_rational(window.gaussian_decay()));
        out[0] += 2 * tail / (1 - tail);
      }
    return;
  }
  const WindowPiece& piece = window.pieces()[static_cast<std::size_t>(window.piece_of(r))];
  const S t = piece.in_s ? S(S(1) - r) : r;
  for (int k = 0; k <= K; ++k) {
    S value(0);
    for (int n = static_cast<int>(piece.c.size()) - 1; n >= k; --n)
      value = value * t + ScalarTraits<S>::from_rational(Rational(abs(piece.c[static_cast<std::size_t>(n)]) * falling(n, k)));
    out[k] = value;
  }
}

}  // namespace enrich::golden
