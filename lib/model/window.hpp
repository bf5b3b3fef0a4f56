// Window functions φ(z) of (2.4): compact support, φ(z) = 0 for |z| > 1
// (and at |z| = 1 too when the support is open).
//
// Every window but the Gaussian is a piecewise polynomial in r = |z| with
// rational coefficients, so the exact engine evaluates it without rounding:
// the two splines, Wendland's ψ_{3,1}, ψ_{3,2}, ψ_{3,3}, the power family
// (1 − r^a)^b and a user's piecewise polynomial. Its smoothness on R and its
// positivity on |z| < 1 (which Remark 2.3's regularity count relies on) are
// decided exactly when it is built. The Gaussian exp(−(z/c)²), cut at |z| = 1
// or shifted to vanish there, is evaluated in the floating engines only.
#pragma once

#include "arith/integer_factors.hpp"
#include "arith/scalar.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich {

enum class WindowKind {
  cubic_spline,
  quartic_spline,
  wendland_c2,
  wendland_c4,
  wendland_c6,
  power,
  piecewise,
  gaussian
};

/// One polynomial piece of a window, on previous end < r ≤ end.
struct WindowPiece {
  Rational end;
  /// The variable t of `c`: s = 1 − r for the last piece (where windows vanish
  /// like a power of s: exactly 0 at r = 1 in every scalar and free of
  /// cancellation near the edge), r for the others. A last piece that starts
  /// below r = 1/2 is held as two, in r up to 1/2 and in s beyond (the same
  /// polynomial), but for the quartic spline.
  bool in_s = false;
  std::vector<Rational> c;    ///< coefficients in t, lowest degree first
  std::vector<Rational> in_r;  ///< the same polynomial in r
};

class Window {
 public:
  /// The windows without parameters (power, piecewise and gaussian take
  /// theirs from the factories below; gaussian here is shifted, c = 2/5).
  explicit Window(WindowKind kind);

  /// (1 − r^a)^b, a, b ≥ 1 (ab ≤ max_degree).
  static Window power(int a, int b);
  /// Pieces on (end_(i−1), end_i], the last end 1, each given by its
  /// coefficients in r, lowest degree first. Throws std::invalid_argument
  /// naming what is wrong (ends not increasing to 1, degree above
  /// max_degree, φ not > 0 on |z| < 1).
  static Window piecewise(const std::vector<Rational>& ends, const std::vector<std::vector<Rational>>& in_r);
  /// g(z) = exp(−a z²) for |z| ≤ 1, given by its shape c (a = 1/c², g
  /// computed as exp(−(z/c)²)) or by its decay a: `shifted` subtracts g(1)
  /// and divides by 1 − g(1), (g(z) − e^(−a)) / (1 − e^(−a)), the EFG
  /// convention (C⁰); otherwise g is cut at |z| = 1 (discontinuous).
  static Window gaussian_shape(const Rational& c, bool shifted);
  static Window gaussian_decay(const Rational& a, bool shifted);

  /// The names of the windows without parameters, and "power",
  /// "piecewise" (which need their parameters: nullopt from parse).
  static std::optional<Window> parse(const std::string& name);
  static std::vector<std::string> names();
  static std::vector<std::string> families();

  static constexpr int max_degree = 24;

  WindowKind kind() const { return kind_; }
  /// The scene's name; with the parameters for power and gaussian.
  std::string name() const;
  /// φ ∈ C^s(R), decided exactly for the polynomial windows (at r = 0, at
  /// every join, at r = 1 against the zero outside); −1 when φ jumps.
  int smoothness() const { return smoothness_; }
  /// True when φ is rational on rational points (the exact engine needs it).
  bool is_rational() const { return kind_ != WindowKind::gaussian; }
  const std::vector<WindowPiece>& pieces() const { return pieces_; }
  /// The highest degree of a piece (the Gaussian has none: logic_error).
  int degree() const;
  /// Breakpoints of φ in r = |z| inside (0, 1]: where a piece ends and
  /// another polynomial begins, and 1.
  std::vector<std::string> breakpoints() const;

  /// The support's edge: closed (|z| ≤ 1, the default) or open (|z| < 1).
  bool open() const { return open_; }
  /// φ(1) > 0 on a closed support: a particle on the support's edge carries
  /// weight (a Gaussian that is not shifted, a boxcar), exactly decided.
  bool weighs_edge() const;
  void set_open(bool open) { open_ = open; }
  /// Derivatives of the pieces (one-sided at the joins and the edge) instead
  /// of derivatives on R: lets K exceed smoothness().
  bool one_sided() const { return one_sided_; }
  void set_one_sided(bool one_sided) { one_sided_ = one_sided; }
  /// The highest derivative that may be asked of φ: smoothness() (the value
  /// of a window that jumps too), or unbounded with one_sided().
  int derivative_limit() const { return one_sided_ ? 1 << 20 : std::max(smoothness_, 0); }

  /// a of exp(−a z²), and whether the Gaussian is shifted to vanish at |z| = 1.
  const Rational& gaussian_decay() const { return decay_; }
  bool gaussian_shifted() const { return shifted_; }

  /// The piece that holds r ∈ [0, 1]: the first with r ≤ end, compared as
  /// r·den ≤ num in S (exact for dyadic ends in the floating engines).
  template <class S>
  int piece_of(const S& r) const;
  /// True when r = |z| lies in the support.
  template <class S>
  bool inside(const S& r) const {
    return open_ ? r < S(1) : r <= S(1);
  }

  /// d^k φ / dz^k (z) for k = 0..K into out[0..K]; K ≤ derivative_limit().
  template <class S>
  void derivatives(const S& z, int K, S* out) const;


 private:
  Window() = default;
  void set_pieces(const std::vector<Rational>& ends, const std::vector<std::vector<Rational>>& in_r);

  WindowKind kind_ = WindowKind::piecewise;
  std::vector<WindowPiece> pieces_;
  int smoothness_ = 0;
  int power_a_ = 0, power_b_ = 0;
  std::optional<Rational> shape_ = Rational(2, 5);  ///< c when given by its shape
  Rational decay_{25, 4};
  bool shifted_ = true;
  bool open_ = false, one_sided_ = false;
};

template <class S>
int Window::piece_of(const S& r) const {
  const int last = static_cast<int>(pieces_.size()) - 1;
  for (int p = 0; p < last; ++p) {
    const Rational& e = pieces_[static_cast<std::size_t>(p)].end;
    if (r * ScalarTraits<S>::from_rational(Rational(denominator(e))) <= ScalarTraits<S>::from_rational(Rational(numerator(e))))
      return p;
  }
  return last;
}

template <class S>
void Window::derivatives(const S& z, int K, S* out) const {
  using std::abs;
  using std::exp;
  if (K > derivative_limit())
    throw std::logic_error("window " + name() + " is only C^" + std::to_string(smoothness()));
  for (int k = 0; k <= K; ++k) out[k] = S(0);
  const S r = abs(z);
  if (!inside(r)) return;
  const bool negative = z < S(0);
  if (kind_ == WindowKind::gaussian) {
    if constexpr (is_exact_v<S>) {
      throw std::logic_error("the Gaussian window is not rational");
    } else {
      // d^k/dz^k e^(−a z²) = q_k(z) e^(−a z²) with q_0 = 1, q_1 = −2az,
      // q_(k+1) = −2a (z q_k + k q_(k−1))  ((−√a)^k H_k(√a z), H the
      // physicists' Hermite polynomials).
      const S a = ScalarTraits<S>::from_rational(decay_);
      S e, tail;
      if (shape_) {
        // The tail by the same operations as e at z = 1, so that φ(±1) = 0
        // exactly in every engine (the particles on the edge weigh nothing).
        const S c = ScalarTraits<S>::from_rational(*shape_);
        const S u = z / c, edge = S(1) / c;
        e = exp(-u * u);
        tail = shifted_ ? S(exp(-edge * edge)) : S(0);
      } else {
        e = exp(-a * z * z);
        tail = shifted_ ? S(exp(-a)) : S(0);
      }
      const S scale = S(1) - tail;
      out[0] = shifted_ ? S((e - tail) / scale) : e;
      S q_prev(1), q(-S(2) * a * z);
      for (int k = 1; k <= K; ++k) {
        out[k] = q * e / scale;
        const S next = -S(2) * a * (z * q + S(k) * q_prev);
        q_prev = q;
        q = next;
      }
    }
    return;
  }
  const WindowPiece& piece = pieces_[static_cast<std::size_t>(piece_of(r))];
  const S t = piece.in_s ? S(S(1) - r) : r;
  // d^k/dz^k φ = sign(z)^k d^k/dr^k φ, and d/dr = −d/ds.
  const int top = static_cast<int>(piece.c.size()) - 1;
  for (int k = 0; k <= K; ++k) {
    S value(0);
    for (int n = top; n >= k; --n)
      value = value * t + ScalarTraits<S>::from_rational(Rational(piece.c[static_cast<std::size_t>(n)] * falling(n, k)));
    const bool flip = (negative && k % 2 == 1) != (piece.in_s && k % 2 == 1);
    out[k] = flip ? S(-value) : value;
  }
}

}  // namespace enrich
