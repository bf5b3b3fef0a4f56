#include "arith/scalar.hpp"

#include <mpfr.h>

#include <algorithm>
#include <cctype>
#include <cmath>

namespace enrich {

namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

// Base 10 always: GMP's default base 0 would read "045" as octal.
Integer decimal_integer(std::string_view digits) {
  Integer r;
  mpz_set_str(r.backend().data(), std::string(digits).c_str(), 10);
  return r;
}

Integer pow10(unsigned e) {
  Integer r;
  mpz_ui_pow_ui(r.backend().data(), 10, e);
  return r;
}

// Rounds q into an MPFR number of `bits` bits with the exponent range of a
// binary format with minimum exponent emin and maximum emax (MPFR's
// convention: values in [2^(e-1), 2^e)), subnormals included. One rounding:
// mpfr_set_q rounds correctly and mpfr_subnormalize re-rounds with the
// ternary value, which is MPFR's documented way to emulate IEEE formats.
//
// A numerator and a denominator of at most `bits` bits (scene inputs, window
// coefficients) are both exact in the format, and IEEE division rounds their
// quotient correctly (to nearest, ties to even, as MPFR's path does; no
// overflow or underflow for such operands): one division, no MPFR.
template <class F, class Get>
F round_ieee(const Rational& q, mpfr_prec_t bits, mpfr_exp_t emin, mpfr_exp_t emax, Get get) {
  mpz_srcptr num = mpq_numref(q.backend().data()), den = mpq_denref(q.backend().data());
  const std::size_t fits = static_cast<std::size_t>(std::min<mpfr_prec_t>(bits, 63));  // and mpz_get_si's range
  if (mpz_sizeinbase(num, 2) <= fits && mpz_sizeinbase(den, 2) <= fits)
    return static_cast<F>(mpz_get_si(num)) / static_cast<F>(mpz_get_si(den));
  const mpfr_exp_t old_emin = mpfr_get_emin(), old_emax = mpfr_get_emax();
  mpfr_set_emin(emin);
  mpfr_set_emax(emax);
  mpfr_t t;
  mpfr_init2(t, bits);
  int inex = mpfr_set_q(t, q.backend().data(), MPFR_RNDN);
  inex = mpfr_check_range(t, inex, MPFR_RNDN);
  mpfr_subnormalize(t, inex, MPFR_RNDN);
  const F v = get(t);
  mpfr_clear(t);
  mpfr_set_emin(old_emin);
  mpfr_set_emax(old_emax);
  return v;
}

}  // namespace

std::optional<Rational> parse_rational(std::string_view text) {
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  Rational value;
  if (auto slash = s.find('/'); slash != std::string_view::npos) {
    const auto num = s.substr(0, slash), den = s.substr(slash + 1);
    if (!all_digits(num) || !all_digits(den)) return std::nullopt;
    const Integer n = decimal_integer(num), d = decimal_integer(den);
    if (d == 0) return std::nullopt;
    value = Rational(n, d);
  } else {
    std::string_view mantissa = s, exponent;
    if (auto e = s.find_first_of("eE"); e != std::string_view::npos) {
      mantissa = s.substr(0, e);
      exponent = s.substr(e + 1);
      if (exponent.empty()) return std::nullopt;
    }
    std::string_view int_part = mantissa, frac_part;
    if (auto dot = mantissa.find('.'); dot != std::string_view::npos) {
      int_part = mantissa.substr(0, dot);
      frac_part = mantissa.substr(dot + 1);
      if (!frac_part.empty() && !all_digits(frac_part)) return std::nullopt;
    }
    if (int_part.empty() && frac_part.empty()) return std::nullopt;
    if (!int_part.empty() && !all_digits(int_part)) return std::nullopt;
    long exp10 = 0;
    if (!exponent.empty()) {
      bool exp_negative = false;
      if (exponent.front() == '+' || exponent.front() == '-') {
        exp_negative = exponent.front() == '-';
        exponent.remove_prefix(1);
      }
      if (!all_digits(exponent) || exponent.size() > 6) return std::nullopt;
      exp10 = std::stol(std::string(exponent));
      if (exp_negative) exp10 = -exp10;
    }
    exp10 -= static_cast<long>(frac_part.size());
    if (exp10 > max_decimal_exponent || exp10 < -max_decimal_exponent) return std::nullopt;
    std::string digits = std::string(int_part) + std::string(frac_part);
    const Integer n = decimal_integer(digits.empty() ? std::string("0") : digits);
    value = exp10 >= 0 ? Rational(n * pow10(static_cast<unsigned>(exp10)))
                       : Rational(n, pow10(static_cast<unsigned>(-exp10)));
  }
  return negative ? Rational(-value) : value;
}

std::string rational_string(const Rational& q) { return q.str(); }

double round_to_double(const Rational& q) {
  // IEEE binary64: 53 bits, exponents (MPFR convention) in [-1073, 1024].
  return round_ieee<double>(q, 53, -1073, 1024, [](mpfr_t t) { return mpfr_get_d(t, MPFR_RNDN); });
}

long double round_to_long_double(const Rational& q) {
  // x87 extended: 64 bits, exponents in [-16444, 16384].
  return round_ieee<long double>(q, 64, -16444, 16384, [](mpfr_t t) { return mpfr_get_ld(t, MPFR_RNDN); });
}

Mpfr round_to_mpfr(const Rational& q) {
  Mpfr v;
  mpfr_set_q(v.backend().data(), q.backend().data(), MPFR_RNDN);
  return v;
}

Rational exact_rational(double v) {
  Rational q;
  mpq_set_d(q.backend().data(), v);
  return q;
}

Rational exact_rational(long double v) {
  mpfr_t t;
  mpfr_init2(t, 64);
  mpfr_set_ld(t, v, MPFR_RNDN);  // exact: 64 bits hold a long double
  Rational q;
  mpfr_get_q(q.backend().data(), t);
  mpfr_clear(t);
  return q;
}

Rational exact_rational(const Mpfr& v) {
  Rational q;
  mpfr_get_q(q.backend().data(), v.backend().data());
  return q;
}

namespace {
unsigned boost_bits(unsigned digits10) {
  return static_cast<unsigned>(boost::multiprecision::detail::digits10_2_2(digits10));
}
}  // namespace

unsigned set_mpfr_bits(unsigned bits) {
  unsigned d10 = 1;
  while (boost_bits(d10) < bits) ++d10;
  Mpfr::default_precision(d10);
  return boost_bits(d10);
}

unsigned mpfr_bits() { return boost_bits(Mpfr::default_precision()); }

MpfrPrecisionScope::MpfrPrecisionScope(unsigned bits)
    : saved_digits10_(Mpfr::default_precision()), bits_(set_mpfr_bits(bits)) {}

MpfrPrecisionScope::~MpfrPrecisionScope() { Mpfr::default_precision(saved_digits10_); }

nlohmann::json ScalarTraits<long double>::to_json(long double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*Le", std::numeric_limits<long double>::max_digits10 - 1, v);
  return std::string(buf);
}

Mpfr ScalarTraits<Mpfr>::epsilon() { return Eigen::NumTraits<Mpfr>::epsilon(); }

bool ScalarTraits<Mpfr>::is_finite(const Mpfr& v) { return mpfr_number_p(v.backend().data()); }

nlohmann::json ScalarTraits<Mpfr>::to_json(const Mpfr& v) {
  const auto digits = static_cast<std::streamsize>(std::ceil(mpfr_bits() * std::log10(2.0))) + 1;
  return v.str(digits, std::ios_base::scientific);
}

}  // namespace enrich
