// The wider scalar the double engine falls back to on stiff points
// (core/evaluator.hpp, core::Factorisation::ldlt): IEEE binary128 through
// Boost.Multiprecision's float128 (libquadmath, 113-bit significand).
// Only the evaluation of a single point is ever carried out in it, so it
// needs just the traits Eigen's LU and the window use.
#pragma once

#include "arith/scalar.hpp"

#include <boost/multiprecision/float128.hpp>

#include <Eigen/Core>

#include <stdexcept>

namespace enrich {

using Quad = boost::multiprecision::float128;

template <>
struct ScalarTraits<Quad> {
  static constexpr bool is_exact = false;
  static std::string name() { return "float128"; }
  static unsigned bits() { return 113; }
  static Quad epsilon() { return std::numeric_limits<Quad>::epsilon(); }
  static bool is_finite(const Quad& v) { return boost::multiprecision::isfinite(v); }
  /// q rounded once, correctly: the window's rationals have numerators and
  /// denominators of a few digits, exact in binary128, and one IEEE division
  /// of exact operands is correctly rounded. Larger ones are refused.
  static Quad from_rational(const Rational& q) {
    const Integer& n = numerator(q);
    const Integer& d = denominator(q);
    if (abs(n) >= (Integer(1) << 62) || d >= (Integer(1) << 62))
      throw std::logic_error("float128 takes rationals with numerator and denominator below 2^62, not " + rational_string(q));
    return Quad(n.convert_to<long long>()) / Quad(d.convert_to<long long>());
  }
};

/// Wider<S>::type: the scalar a stiff point of engine S is redone in, or
/// void when S has no wider fallback (float128 itself, MPFR, rationals):
/// double → long double (x87, 64 bits, about twice double's cost) →
/// float128 (113 bits, software, about 20 times).
template <class S>
struct Wider {
  using type = void;
};
template <>
struct Wider<double> {
  using type = long double;
};
template <>
struct Wider<long double> {
  using type = Quad;
};

}  // namespace enrich

namespace Eigen {

template <>
struct NumTraits<enrich::Quad> : enrich::detail::BoostFloatNumTraits<enrich::Quad, 4, 8> {
  static Real epsilon() { return std::numeric_limits<Real>::epsilon(); }
  static int digits10() { return std::numeric_limits<Real>::digits10; }
  static int digits() { return std::numeric_limits<Real>::digits; }
};

}  // namespace Eigen
