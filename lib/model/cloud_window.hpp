// The window of a d-dimensional point cloud, made from a 1D window φ of
// (2.4) (window.hpp) in one of two forms:
//   radial  w(z) = φ(‖z‖), support ‖z‖ ≤ 1 (a ball);
//   tensor  w(z) = φ(z_1) ⋯ φ(z_d), support max |z_i| ≤ 1 (a box).
// A tensor product of rational windows is rational at rational points. A
// radial window is rational when φ is a polynomial in r² on every piece (the
// power windows (1 − r^a)^b with a even, a user's pieces with even powers
// only): it is then evaluated as ψ(s), s = ‖z‖², without a square root, and
// the exact engine takes it. The others (splines, Wendland, Gaussian) go
// through r = √s, in the floating engines only.
//
// Derivatives are in z (the evaluator divides by ρ): the value, the gradient
// and the Hessian's upper triangle, in the slots of derivative_slots; they are
// evaluated in a scalar by core/cloud_window_tables.hpp.
#pragma once

#include "model/multi_index.hpp"
#include "model/window.hpp"

#include <string>
#include <vector>

namespace enrich {

enum class WindowForm { radial, tensor };

inline const char* window_form_name(WindowForm f) { return f == WindowForm::tensor ? "tensor" : "radial"; }

/// How many derivative slots K ≤ 2 fills in d dimensions: 1 (the value),
/// 1 + d (and the gradient), 1 + d + d(d + 1)/2 (and the Hessian).
inline int derivative_slots(int d, int K) { return K == 0 ? 1 : K == 1 ? 1 + d : 1 + d + d * (d + 1) / 2; }
/// The slot of ∂/∂z_i and of ∂²/∂z_i∂z_k (i ≤ k), row by row.
inline int gradient_slot(int i) { return 1 + i; }
inline int hessian_slot(int d, int i, int k) {
  if (i > k) std::swap(i, k);
  return 1 + d + i * d - i * (i - 1) / 2 + (k - i);
}
/// The derivative order of a slot (0, 1 or 2).
inline int slot_order(int d, int s) { return s == 0 ? 0 : s <= d ? 1 : 2; }
/// The derivative a slot holds, as exponents: (0, …), e_i, e_i + e_k.
inline Exponent slot_exponent(int d, int s) {
  Exponent e{};
  if (s == 0) return e;
  if (s <= d) {
    ++e[static_cast<std::size_t>(s - 1)];
    return e;
  }
  for (int i = 0; i < d; ++i)
    for (int k = i; k < d; ++k)
      if (hessian_slot(d, i, k) == s) {
        ++e[static_cast<std::size_t>(i)];
        ++e[static_cast<std::size_t>(k)];
        return e;
      }
  return e;
}

class CloudWindow {
 public:
  CloudWindow(Window window, WindowForm form);

  const Window& window() const { return window_; }
  WindowForm form() const { return form_; }
  /// "radial cubic-spline", "tensor wendland-c2", …
  std::string name() const { return std::string(window_form_name(form_)) + " " + window_.name(); }
  /// True when w is rational at rational points (the exact engine needs it).
  bool is_rational() const { return form_ == WindowForm::tensor ? window_.is_rational() : in_squares_; }
  /// The highest derivative order that may be asked (that of φ on R).
  int derivative_limit() const { return window_.derivative_limit(); }

  /// True when z (d entries) is in the support, decided in S's arithmetic.
  template <class S>
  bool contains(const S* z, int d) const;

  /// A radial piece in s = r², on previous end < s ≤ end: coefficients in s,
  /// or for the last piece in t = 1 − s (exactly 0 at the edge when φ is).
  struct SquarePiece {
    Rational end;
    bool in_t = false;
    std::vector<Rational> c;
  };
  /// Whether the radial window is evaluated in s = r², its pieces, and its piece at s.
  bool in_squares() const { return in_squares_; }
  const std::vector<SquarePiece>& square_pieces() const { return squares_; }
  template <class S>
  const SquarePiece& square_piece(const S& s) const {
    std::size_t p = 0;
    while (p + 1 < squares_.size()) {
      const Rational& e = squares_[p].end;
      if (s * ScalarTraits<S>::from_rational(Rational(denominator(e))) <= ScalarTraits<S>::from_rational(Rational(numerator(e))))
        break;
      ++p;
    }
    return squares_[p];
  }

 private:
  Window window_;
  WindowForm form_;
  bool in_squares_ = false;
  std::vector<SquarePiece> squares_;
};

template <class S>
bool CloudWindow::contains(const S* z, int d) const {
  if (form_ == WindowForm::tensor) {
    for (int i = 0; i < d; ++i) {
      using std::abs;
      if (!window_.inside(S(abs(z[i])))) return false;
    }
    return true;
  }
  S s(0);
  for (int i = 0; i < d; ++i) s += z[i] * z[i];
  return window_.inside(s);  // s ≤ 1 ⇔ r ≤ 1
}

}  // namespace enrich
