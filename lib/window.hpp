// Window functions φ(z) of (2.4): compact support, φ(z) = 0 for |z| > 1.
//
// The two splines are piecewise polynomials in r = |z| with rational
// coefficients, so the exact engine evaluates them without rounding; the
// Gaussian is not rational and is refused by the exact engine.
#pragma once

#include "scalar.hpp"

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
// Coefficients of φ as a polynomial in r on one piece, lowest degree first.
// cubic spline: 2/3 − 4r² + 4r³ (r ≤ 1/2), 4/3 − 4r + 4r² − (4/3)r³ (1/2 < r ≤ 1);
// quartic spline: 1 − 6r² + 8r³ − 3r⁴ (r ≤ 1). Pairs are numerator/denominator.
using Piece = std::array<std::array<int, 2>, 5>;
inline constexpr Piece cubic_inner{{{2, 3}, {0, 1}, {-4, 1}, {4, 1}, {0, 1}}};
inline constexpr Piece cubic_outer{{{4, 3}, {-4, 1}, {4, 1}, {-4, 3}, {0, 1}}};
inline constexpr Piece quartic{{{1, 1}, {0, 1}, {-6, 1}, {8, 1}, {-3, 1}}};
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
  // d^k/dz^k φ = sign(z)^k d^k/dr^k φ(r); at z = 0 the odd r-derivatives that
  // are used (k = 1) vanish because neither spline has a linear term there.
  const bool negative = z < S(0);
  for (int k = 0; k <= K; ++k) {
    S value(0);
    for (int n = static_cast<int>(piece.size()) - 1; n >= k; --n) {
      long long falling = 1;  // n (n−1) ··· (n−k+1)
      for (int t = 0; t < k; ++t) falling *= n - t;
      value = value * r + S(piece[n][0] * falling) / S(piece[n][1]);
    }
    out[k] = (negative && k % 2 == 1) ? S(-value) : value;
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
