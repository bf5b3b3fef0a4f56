// Target functions u with exact parameters, and their derivatives
// d^k u/dx^k in any scalar: the functions the convergence studies of
// Section 3 interpolate (converge) and the manufactured solutions of the
// Galerkin solve (f = −κu″ + cu). One family for both; each command names
// its members in its own way (converge/target.hpp, solve/solve_spec.cpp).
//
//   polynomial   u = Σ_n c_n x^n, c_n rational: rational at rational x, so
//                the exact engine takes it
//   sine         u = sin(kπx)
//   exponential  u = exp(λx)
//   atan layer   u = atan(s(x − x₀)): a steep layer of width ~1/s at x₀
//   expression   a user expression in x, parsed by muparser
//                (libmuparser-dev); double only (muparser computes in
//                double), value and first derivative (muparser's Diff, a
//                fourth-order central difference: d/dx carries an error of
//                about 1e-13·|u|)
#pragma once

#include "arith/scalar.hpp"

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mu {
class Parser;
}

namespace enrich::model {

enum class TargetKind { polynomial, sine, exponential, atan_layer, expression };

class Target {
 public:
  /// Each constructor takes the name the reports print.
  static Target polynomial(std::string name, std::vector<Rational> coefficients);
  static Target sine(std::string name, const Rational& wave_number);
  static Target exponential(std::string name, const Rational& rate);
  static Target atan_layer(std::string name, const Rational& steepness, const Rational& centre);
  /// Throws BadInput(field, name, why) when muparser refuses `text`.
  static Target expression(std::string name, const std::string& text, const std::string& field);

  const std::string& name() const { return name_; }
  TargetKind kind() const { return kind_; }
  /// c_0, c_1, … (polynomials only).
  const std::vector<Rational>& coefficients() const { return coefficients_; }
  /// The highest n with c_n ≠ 0 (0 for the zero polynomial; polynomials only).
  int degree() const;
  /// The parameter a of sin(aπx), exp(ax), atan(a(x − x₀)).
  const Rational& rate() const { return rate_; }
  const Rational& centre() const { return centre_; }
  /// True when the exact engine can evaluate it (rational on rational x).
  bool is_rational() const { return kind_ == TargetKind::polynomial; }
  /// True when only the double engine can evaluate it (muparser expressions).
  bool double_only() const { return kind_ == TargetKind::expression; }
  /// Highest derivative order available.
  int max_derivative() const;

  /// d^k u/dx^k (x), k = 0 or 1 (muparser expressions only).
  double expression_derivative(double x, int k) const;

 private:
  static Target parametrised(std::string name, TargetKind kind, const Rational& rate, const Rational& centre);

  std::string name_;
  TargetKind kind_ = TargetKind::polynomial;
  std::vector<Rational> coefficients_;
  Rational rate_ = 1, centre_ = 0;
  std::shared_ptr<mu::Parser> parser_;
  std::shared_ptr<double> variable_;
};

/// A target's derivatives up to order K in one scalar, its parameters rounded
/// into S once (exactly, from rationals: build it once, outside the loop over
/// points). A polynomial's derivatives are Horner
/// sums on the coefficients (n)_k c_n of d^k/dx^k Σ c_n x^n, each rounded
/// once from its exact value and summed in place (no temporary per
/// operation in MPFR or GMP).
template <class S>
class TargetAt {
 public:
  TargetAt(const Target& u, int K) : u_(&u), K_(K) {
    using std::acos;
    if (K > u.max_derivative())
      throw std::logic_error("target " + u.name() + " has derivatives up to order " +
                             std::to_string(u.max_derivative()) + " only");
    switch (u.kind()) {
      case TargetKind::polynomial:
        for (int k = 0; k <= K; ++k) {
          coefficients_.emplace_back();
          for (std::size_t n = static_cast<std::size_t>(k); n < u.coefficients().size(); ++n) {
            Rational falling = 1;
            for (int t = 0; t < k; ++t) falling *= static_cast<long>(n) - t;
            coefficients_.back().push_back(ScalarTraits<S>::from_rational(falling * u.coefficients()[n]));
          }
        }
        return;
      case TargetKind::sine:
        if constexpr (!is_exact_v<S>) a_ = ScalarTraits<S>::from_rational(u.rate()) * acos(S(-1));
        return;
      case TargetKind::exponential:
      case TargetKind::atan_layer:
        a_ = ScalarTraits<S>::from_rational(u.rate());
        x0_ = ScalarTraits<S>::from_rational(u.centre());
        return;
      case TargetKind::expression: return;
    }
  }

  /// d^k u/dx^k (x) for k = 0..K into out[0..K].
  void operator()(const S& x, S* out) const {
    using std::atan;
    using std::cos;
    using std::exp;
    using std::sin;
    switch (u_->kind()) {
      case TargetKind::polynomial:
        for (int k = 0; k <= K_; ++k) {
          const std::vector<S>& c = coefficients_[static_cast<std::size_t>(k)];
          S& value = out[k];
          value = 0;
          for (std::size_t i = c.size(); i-- > 0;) {  // n = degree … k
            value *= x;
            value += c[i];
          }
        }
        return;
      case TargetKind::sine:
        if constexpr (!is_exact_v<S>) {
          // d^k sin(ωx) = ω^k sin(ωx + kπ/2): the cycle sin, cos, −sin, −cos.
          const S s = sin(a_ * x), c = cos(a_ * x);
          S scale(1);
          for (int k = 0; k <= K_; ++k) {
            const S base = (k % 4 == 0) ? s : (k % 4 == 1) ? c : (k % 4 == 2) ? S(-s) : S(-c);
            out[k] = scale * base;
            scale *= a_;
          }
          return;
        }
        break;
      case TargetKind::exponential:
        if constexpr (!is_exact_v<S>) {
          const S e = exp(a_ * x);
          S scale(1);
          for (int k = 0; k <= K_; ++k) {
            out[k] = scale * e;
            scale *= a_;
          }
          return;
        }
        break;
      case TargetKind::atan_layer:
        if constexpr (!is_exact_v<S>) {
          // t = s(x − x₀): u = atan t, u' = s/(1+t²), u'' = −2s² t/(1+t²)²,
          // u''' = s³ (6t² − 2)/(1+t²)³.
          const S& a = a_;
          const S t = a * (x - x0_), w = S(1) + t * t;
          out[0] = atan(t);
          if (K_ >= 1) out[1] = a / w;
          if (K_ >= 2) out[2] = -S(2) * a * a * t / (w * w);
          if (K_ >= 3) out[3] = a * a * a * (S(6) * t * t - S(2)) / (w * w * w);
          return;
        }
        break;
      case TargetKind::expression:
        if constexpr (std::is_same_v<S, double>) {
          for (int k = 0; k <= K_; ++k) out[k] = u_->expression_derivative(x, k);
          return;
        }
        break;
    }
    throw std::logic_error("target " + u_->name() + " cannot be evaluated in " + ScalarTraits<S>::name());
  }

  /// {u(x), u′(x), u″(x)} (K ≥ 2): what the solve's f = −κu″ + cu and its
  /// boundary data need.
  std::array<S, 3> up_to_second(const S& x) const {
    if (K_ != 2) throw std::logic_error("TargetAt::up_to_second needs K = 2");
    std::array<S, 3> out;
    (*this)(x, out.data());
    return out;
  }

 private:
  const Target* u_;
  int K_;
  std::vector<std::vector<S>> coefficients_;  ///< coefficients_[k][n − k] = (n)_k c_n
  S a_ = S(0), x0_ = S(0);
};

}  // namespace enrich::model
