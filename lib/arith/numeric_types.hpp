// The multiprecision number types and their Eigen traits.
//
// Boost 1.74's boost/multiprecision/eigen.hpp does not compile against Eigen
// 3.4 (its NumTraits lack infinity(), digits(), ...; fixed in Boost 1.80), so
// the traits are defined here on GenericNumTraits, as Eigen's own
// test/boostmultiprec.cpp does. Expression templates are off: an `auto` bound
// to an expression template dangles, and Eigen copies scalars freely.
#pragma once

#include <boost/multiprecision/gmp.hpp>
#include <boost/multiprecision/mpfr.hpp>

#include <Eigen/Core>

#include <limits>

namespace enrich {

/// Exact rationals over GMP (mpq_t), always in lowest terms.
using Rational = boost::multiprecision::number<boost::multiprecision::gmp_rational,
                                               boost::multiprecision::et_off>;
/// Arbitrary integers over GMP (mpz_t).
using Integer = boost::multiprecision::number<boost::multiprecision::gmp_int,
                                              boost::multiprecision::et_off>;
/// MPFR binary floats at the precision set by set_mpfr_bits().
using Mpfr = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<0>,
                                           boost::multiprecision::et_off>;

}  // namespace enrich

namespace enrich::detail {

/// The Eigen::NumTraits every real Boost number type of enrich shares:
/// real, signed, needs construction; R the cost of a read, C of an operation.
template <class T, int R, int C>
struct BoostNumTraits : Eigen::GenericNumTraits<T> {
  using Real = T;
  using NonInteger = T;
  using Literal = T;
  using Nested = T;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = R,
    AddCost = C,
    MulCost = C
  };
};

/// For a binary floating type: its limits from std::numeric_limits, and
/// Eigen's isApprox() default of a thousand ulps.
template <class T, int R, int C>
struct BoostFloatNumTraits : BoostNumTraits<T, R, C> {
  static T dummy_precision() { return T(1000) * Eigen::NumTraits<T>::epsilon(); }
  static T highest() { return (std::numeric_limits<T>::max)(); }
  static T lowest() { return -(std::numeric_limits<T>::max)(); }
  static T infinity() { return std::numeric_limits<T>::infinity(); }
  static T quiet_NaN() { return std::numeric_limits<T>::quiet_NaN(); }
  static int min_exponent() { return std::numeric_limits<T>::min_exponent; }
  static int max_exponent() { return std::numeric_limits<T>::max_exponent; }
};

}  // namespace enrich::detail

namespace Eigen {

template <>
struct NumTraits<enrich::Rational> : enrich::detail::BoostNumTraits<enrich::Rational, HugeCost, HugeCost> {
  // Exact arithmetic: no rounding, so every threshold is zero (FullPivLU's
  // rank is then exactly the rank).
  static Real epsilon() { return Real(0); }
  static Real dummy_precision() { return Real(0); }
  static int digits10() { return 0; }
  static int digits() { return 0; }
};

template <>
struct NumTraits<enrich::Mpfr> : enrich::detail::BoostFloatNumTraits<enrich::Mpfr, HugeCost, HugeCost> {
  // Variable precision: numeric_limits<Real>::digits is INT_MAX, so the
  // current precision is read from Boost's default (in decimal digits).
  static int digits() {
    return static_cast<int>(boost::multiprecision::detail::digits10_2_2(Real::default_precision()));
  }
  static Real epsilon() { return ldexp(Real(1), 1 - digits()); }
  static int digits10() { return static_cast<int>(Real::default_precision()); }
};

}  // namespace Eigen
