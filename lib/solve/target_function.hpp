// Manufactured solutions u of −(κu′)′ + cu = f: the exact u, u′ and u″ in
// any scalar, so that f = −κu″ + cu and the Neumann data κu′ follow exactly
// from u and every reported error is measured against the true solution.
//
//   polynomial  u = Σ_n c_n x^n             (rational: the exact engine can run it)
//   sin         u = sin(kπx)
//   exp         u = exp(λx)
//   atan-layer  u = atan(s(x − x₀))          (steep interior layer of width 1/s)
#pragma once

#include "arith/scalar.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace enrich::solve {

enum class TargetKind { polynomial, sin, exp, atan_layer };

struct TargetSpec {
  TargetKind kind = TargetKind::polynomial;
  std::vector<Rational> coefficients;  ///< polynomial: c_0, c_1, ...
  Rational k = 1;                      ///< sin: wave number (u = sin(kπx))
  Rational lambda = 1;                 ///< exp: rate
  Rational steepness = 50, centre = Rational(1, 2);  ///< atan-layer
  /// Only polynomials take rational values at rational points.
  bool is_rational() const { return kind == TargetKind::polynomial; }
  std::string name() const;
  static std::vector<std::string> names() { return {"polynomial", "sin", "exp", "atan-layer"}; }
};

/// u, u′, u″ at x in scalar S.
template <class S>
class Target {
 public:
  explicit Target(const TargetSpec& spec) : kind_(spec.kind) {
    using std::acos;
    for (const auto& c : spec.coefficients) coeff_.push_back(ScalarTraits<S>::from_rational(c));
    if (kind_ == TargetKind::sin) {
      if constexpr (is_exact_v<S>) throw std::logic_error("sin is not rational");
      else a_ = ScalarTraits<S>::from_rational(spec.k) * acos(S(-1));
    } else if (kind_ == TargetKind::exp) {
      a_ = ScalarTraits<S>::from_rational(spec.lambda);
    } else if (kind_ == TargetKind::atan_layer) {
      a_ = ScalarTraits<S>::from_rational(spec.steepness);
      x0_ = ScalarTraits<S>::from_rational(spec.centre);
    }
  }

  /// out = {u(x), u′(x), u″(x)}.
  std::array<S, 3> operator()(const S& x) const {
    using std::atan;
    using std::cos;
    using std::exp;
    using std::sin;
    std::array<S, 3> out{S(0), S(0), S(0)};
    switch (kind_) {
      case TargetKind::polynomial:
        // Horner on (u, u′, u″) together.
        for (auto it = coeff_.rbegin(); it != coeff_.rend(); ++it) {
          out[2] = out[2] * x + S(2) * out[1];
          out[1] = out[1] * x + out[0];
          out[0] = out[0] * x + *it;
        }
        break;
      case TargetKind::sin:
        if constexpr (!is_exact_v<S>) {
          const S s = sin(a_ * x), c = cos(a_ * x);
          out = {s, a_ * c, -(a_ * a_) * s};
        }
        break;
      case TargetKind::exp:
        if constexpr (!is_exact_v<S>) {
          const S e = exp(a_ * x);
          out = {e, a_ * e, a_ * a_ * e};
        }
        break;
      case TargetKind::atan_layer:
        if constexpr (!is_exact_v<S>) {
          const S t = a_ * (x - x0_), d = S(1) + t * t;
          out = {atan(t), a_ / d, -(S(2) * a_ * a_ * t) / (d * d)};
        }
        break;
    }
    return out;
  }

 private:
  TargetKind kind_;
  std::vector<S> coeff_;
  S a_ = S(0), x0_ = S(0);
};

inline std::string TargetSpec::name() const {
  switch (kind) {
    case TargetKind::polynomial: return "polynomial";
    case TargetKind::sin: return "sin";
    case TargetKind::exp: return "exp";
    case TargetKind::atan_layer: return "atan-layer";
  }
  return "?";
}

}  // namespace enrich::solve
