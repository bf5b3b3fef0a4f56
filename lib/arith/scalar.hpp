// Scalar traits: the only place that names concrete number types.
//
// Every templated routine in enrich takes its arithmetic, its tolerances and
// its conversions from ScalarTraits<S>, in the spirit of Eigen's NumTraits.
// Four scalars are instantiated: double, long double, exact GMP rationals
// (Rational) and MPFR at a run-time precision (Mpfr).
//
// Scene numbers are read as exact rationals first ("1/3", "0.1", "2.5e-3") and
// then rounded once, correctly, into the engine's scalar (from_rational).
#pragma once

#include "arith/numeric_types.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

namespace enrich {

/// Parses an exact rational from "n", "n/d" or a decimal "d.ddd[e±x]".
/// Returns nullopt for anything else (including a zero denominator and
/// exponents beyond ±max_decimal_exponent, which would make huge integers).
std::optional<Rational> parse_rational(std::string_view text);
inline constexpr int max_decimal_exponent = 4000;

/// "n/d" in lowest terms, sign on n, integers without "/1".
std::string rational_string(const Rational& q);

/// Correctly rounded (round to nearest, ties to even) conversions, subnormals
/// included: the rational is rounded once, never twice.
double round_to_double(const Rational& q);
long double round_to_long_double(const Rational& q);
Mpfr round_to_mpfr(const Rational& q);

/// Exact conversions to a rational (every finite binary float is one).
Rational exact_rational(double v);
Rational exact_rational(long double v);
Rational exact_rational(const Mpfr& v);

/// Sets the working precision of Mpfr (process-wide, Boost keeps it per
/// thread-unsafe static) to at least `bits` and returns the precision in bits
/// that Boost 1.74 can actually give: it counts precision in decimal digits,
/// so some bit counts are rounded up (256 -> 257, 512 -> 513).
unsigned set_mpfr_bits(unsigned bits);
unsigned mpfr_bits();

/// Restores the previous Mpfr precision when it goes out of scope.
class MpfrPrecisionScope {
 public:
  explicit MpfrPrecisionScope(unsigned bits);
  ~MpfrPrecisionScope();
  MpfrPrecisionScope(const MpfrPrecisionScope&) = delete;
  MpfrPrecisionScope& operator=(const MpfrPrecisionScope&) = delete;
  unsigned bits() const { return bits_; }

 private:
  unsigned saved_digits10_;
  unsigned bits_;
};

template <class S>
struct ScalarTraits;

template <>
struct ScalarTraits<double> {
  static constexpr bool is_exact = false;
  static std::string name() { return "double"; }
  static unsigned bits() { return std::numeric_limits<double>::digits; }
  /// Machine epsilon 2^(1-t): the spacing of floats at 1.
  static double epsilon() { return std::numeric_limits<double>::epsilon(); }
  static double from_rational(const Rational& q) { return round_to_double(q); }
  static Rational to_rational(double v) { return exact_rational(v); }
  static bool is_finite(double v) { return std::isfinite(v); }
  /// JSON numbers that round-trip (nlohmann prints the shortest such form).
  static nlohmann::json to_json(double v) { return v; }
};

template <>
struct ScalarTraits<long double> {
  static constexpr bool is_exact = false;
  static std::string name() { return "long-double"; }
  static unsigned bits() { return std::numeric_limits<long double>::digits; }
  static long double epsilon() { return std::numeric_limits<long double>::epsilon(); }
  static long double from_rational(const Rational& q) { return round_to_long_double(q); }
  static Rational to_rational(long double v) { return exact_rational(v); }
  static bool is_finite(long double v) { return std::isfinite(v); }
  /// Decimal string with max_digits10 (21) significant digits: round-trips.
  static nlohmann::json to_json(long double v);
};

template <>
struct ScalarTraits<Rational> {
  static constexpr bool is_exact = true;
  static std::string name() { return "exact"; }
  static unsigned bits() { return 0; }
  /// No rounding: every tolerance built from epsilon() is exactly zero.
  static Rational epsilon() { return Rational(0); }
  static Rational from_rational(const Rational& q) { return q; }
  static Rational to_rational(const Rational& v) { return v; }
  static bool is_finite(const Rational&) { return true; }
  static nlohmann::json to_json(const Rational& v) { return rational_string(v); }
};

template <>
struct ScalarTraits<Mpfr> {
  static constexpr bool is_exact = false;
  static std::string name() { return "mpfr:" + std::to_string(mpfr_bits()); }
  static unsigned bits() { return mpfr_bits(); }
  static Mpfr epsilon();
  static Mpfr from_rational(const Rational& q) { return round_to_mpfr(q); }
  static Rational to_rational(const Mpfr& v) { return exact_rational(v); }
  static bool is_finite(const Mpfr& v);
  /// Decimal string with ceil(bits·log10 2) + 1 significant digits: enough
  /// to recover the binary value.
  static nlohmann::json to_json(const Mpfr& v);
};

template <class S>
inline constexpr bool is_exact_v = ScalarTraits<S>::is_exact;

/// The scalar's value of an integer (exact in every scalar for |n| < 2^53).
template <class S>
S from_int(long long n) {
  return S(n);
}

/// Nearest double, for figures in reports (ratios, sharpness): never used
/// inside an identity test.
template <class S>
double to_double(const S& v) {
  if constexpr (std::is_floating_point_v<S>) {
    return static_cast<double>(v);
  } else {
    return round_to_double(ScalarTraits<S>::to_rational(v));
  }
}

}  // namespace enrich
