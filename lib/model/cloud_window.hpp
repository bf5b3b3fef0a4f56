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
// and the Hessian's upper triangle, in the slots of derivative_slots.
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

  /// w and its z-derivatives up to order K ≤ 2 at z (d entries) into
  /// out[0..derivative_slots(d, K)); false (and zeros) outside the support.
  template <class S>
  bool values(const S* z, int d, int K, S* out) const;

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
  /// Whether the radial window is evaluated in s = r², and its piece at s.
  bool in_squares() const { return in_squares_; }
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
  template <class S>
  void radial_in_squares(const S& s, const S* z, int d, int K, S* out) const;
  template <class S>
  void radial_by_root(const S& s, const S* z, int d, int K, S* out) const;
  template <class S>
  void tensor(const S* z, int d, int K, S* out) const;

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

template <class S>
bool CloudWindow::values(const S* z, int d, int K, S* out) const {
  const int slots = derivative_slots(d, K);
  for (int q = 0; q < slots; ++q) out[q] = S(0);
  if (!contains(z, d)) return false;
  if (form_ == WindowForm::tensor) {
    tensor(z, d, K, out);
    return true;
  }
  S s(0);
  for (int i = 0; i < d; ++i) s += z[i] * z[i];
  if (in_squares_)
    radial_in_squares(s, z, d, K, out);
  else
    radial_by_root(s, z, d, K, out);
  return true;
}

// ψ(s) and ψ′, ψ″ by Horner; ∂_i w = 2ψ′ z_i, ∂_ik w = 4ψ″ z_i z_k + 2ψ′ δ_ik.
template <class S>
void CloudWindow::radial_in_squares(const S& s, const S* z, int d, int K, S* out) const {
  const SquarePiece& piece = square_piece(s);
  const S t = piece.in_t ? S(S(1) - s) : s;
  S psi[3] = {S(0), S(0), S(0)};
  const int top = static_cast<int>(piece.c.size()) - 1;
  for (int k = 0; k <= K; ++k) {
    S v(0);
    for (int n = top; n >= k; --n) v = v * t + ScalarTraits<S>::from_rational(Rational(piece.c[static_cast<std::size_t>(n)] * falling(n, k)));
    psi[k] = (piece.in_t && k % 2 == 1) ? S(-v) : v;  // d/ds = −d/dt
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

// φ(r) at r = √s; ∂_i w = φ′ z_i/r, ∂_ik w = φ″ z_i z_k/r² + (φ′/r)(δ_ik − z_i z_k/r²),
// and at r = 0 (φ′(0) = 0 for a window that is C¹ on R) the limits 0 and φ″(0) δ_ik.
template <class S>
void CloudWindow::radial_by_root(const S& s, const S* z, int d, int K, S* out) const {
  using std::sqrt;
  if constexpr (is_exact_v<S>) {
    throw std::logic_error("the radial " + window_.name() + " window is not rational");
  } else {
    const S r = sqrt(s);
    S phi[3];
    window_.derivatives(r, K, phi);
    out[0] = phi[0];
    if (K < 1) return;
    const bool origin = r == S(0);
    for (int i = 0; i < d; ++i) out[gradient_slot(i)] = origin ? S(0) : S(phi[1] * z[i] / r);
    if (K < 2) return;
    for (int i = 0; i < d; ++i)
      for (int k = i; k < d; ++k) {
        S v;
        if (origin) {
          v = i == k ? phi[2] : S(0);
        } else {
          const S u = z[i] * z[k] / s;
          v = phi[2] * u + phi[1] / r * (S(i == k ? 1 : 0) - u);
        }
        out[hessian_slot(d, i, k)] = v;
      }
  }
}

template <class S>
void CloudWindow::tensor(const S* z, int d, int K, S* out) const {
  S f[max_dimension][3];
  for (int i = 0; i < d; ++i) window_.derivatives(z[i], K, f[i]);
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

}  // namespace enrich
