// Window functions φ(z) of (2.4): compact support, φ(z) = 0 for |z| > 1.
//
// The two splines are piecewise polynomials in r = |z| with rational
// coefficients, so the exact engine evaluates them without rounding; the
// Gaussian is not rational and is refused by the exact engine.
#pragma once

#include "arith/scalar.hpp"

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

enum class WindowKind { cubic_spline, quartic_spline, gaussian };

class Window {
 public:
  explicit Window(WindowKind kind) : kind_(kind) {}

  /// "cubic-spline", "quartic-spline" or "gaussian"; nullopt otherwise.
  static std::optional<Window> parse(const std::string& name);
  static std::vector<std::string> names() { return {"cubic-spline", "quartic-spline", "gaussian"}; }

  WindowKind kind() const { return kind_; }
  std::string name() const;
  /// φ ∈ C^s(R): 2 for both splines, 0 for the Gaussian (its derivative
  /// jumps at |z| = 1).
  int smoothness() const { return kind_ == WindowKind::gaussian ? 0 : 2; }
  /// True when φ is rational on rational points (the exact engine needs it).
  bool is_rational() const { return kind_ != WindowKind::gaussian; }
  /// Breakpoints of φ in r = |z| inside (0, 1]: where a piece ends.
  std::vector<std::string> breakpoints() const {
    return kind_ == WindowKind::cubic_spline ? std::vector<std::string>{"1/2", "1"}
                                             : std::vector<std::string>{"1"};
  }

  /// d^k φ / dz^k (z) for k = 0..K into out[0..K]; K ≤ smoothness().
  template <class S>
  void derivatives(const S& z, int K, S* out) const;

 private:
  WindowKind kind_;
};

namespace detail {
// φ on one piece as a polynomial, lowest degree first, in r = |z| or in
// s = 1 − r. The outer pieces are written in s, where they factor as
// multiples of s³: they are then exactly 0 at r = 1 in every scalar and free
// of cancellation near the edge of the support.
//   cubic spline   2/3 − 4r² + 4r³                      (r ≤ 1/2)
//                  4/3 − 4r + 4r² − (4/3)r³ = (4/3)s³   (1/2 < r ≤ 1)
//   quartic spline 1 − 6r² + 8r³ − 3r⁴ = 4s³ − 3s⁴       (r ≤ 1)
// Coefficients are numerator/denominator pairs.
struct Piece {
  bool in_s;
  std::array<std::array<int, 2>, 5> c;
};
inline constexpr Piece cubic_inner{false, {{{2, 3}, {0, 1}, {-4, 1}, {4, 1}, {0, 1}}}};
inline constexpr Piece cubic_outer{true, {{{0, 1}, {0, 1}, {0, 1}, {4, 3}, {0, 1}}}};
inline constexpr Piece quartic{true, {{{0, 1}, {0, 1}, {0, 1}, {4, 1}, {-3, 1}}}};
}  // namespace detail

template <class S>
void Window::derivatives(const S& z, int K, S* out) const {
  using std::abs;
  using std::exp;
  if (K > smoothness())
    throw std::logic_error("window " + name() + " is only C^" + std::to_string(smoothness()));
  for (int k = 0; k <= K; ++k) out[k] = S(0);
  const S r = abs(z);
  if (r > S(1)) return;
  if (kind_ == WindowKind::gaussian) {
    if constexpr (is_exact_v<S>) {
      throw std::logic_error("the Gaussian window is not rational");
    } else {
      // (exp(−(z/c)²) − exp(−1/c²)) / (1 − exp(−1/c²)), c = 2/5 (value only: C⁰).
      const S c = S(2) / S(5);
      const S tail = exp(-S(1) / (c * c));
      out[0] = (exp(-(z / c) * (z / c)) - tail) / (S(1) - tail);
    }
    return;
  }
  const detail::Piece& piece = kind_ == WindowKind::quartic_spline ? detail::quartic
                               : (r * S(2) <= S(1))                ? detail::cubic_inner
                                                                   : detail::cubic_outer;
  const S t = piece.in_s ? S(S(1) - r) : r;
  // d^k/dz^k φ = sign(z)^k d^k/dr^k φ, and d/dr = −d/ds. At z = 0 the odd
  // r-derivatives that are used (k = 1) vanish: no spline has a linear term there.
  const bool negative = z < S(0);
  for (int k = 0; k <= K; ++k) {
    S value(0);
    for (int n = static_cast<int>(piece.c.size()) - 1; n >= k; --n) {
      long long falling = 1;  // n (n−1) ··· (n−k+1)
      for (int f = 0; f < k; ++f) falling *= n - f;
      value = value * t + S(piece.c[n][0] * falling) / S(piece.c[n][1]);
    }
    const bool flip = (negative && k % 2 == 1) != (piece.in_s && k % 2 == 1);
    out[k] = flip ? S(-value) : value;
  }
}

inline std::optional<Window> Window::parse(const std::string& name) {
  if (name == "cubic-spline") return Window(WindowKind::cubic_spline);
  if (name == "quartic-spline") return Window(WindowKind::quartic_spline);
  if (name == "gaussian") return Window(WindowKind::gaussian);
  return std::nullopt;
}

inline std::string Window::name() const {
  switch (kind_) {
    case WindowKind::cubic_spline: return "cubic-spline";
    case WindowKind::quartic_spline: return "quartic-spline";
    case WindowKind::gaussian: return "gaussian";
  }
  return "?";
}

}  // namespace enrich
