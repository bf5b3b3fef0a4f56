#include "golden/ulps.hpp"

#include <mpfr.h>

#include <cmath>

namespace enrich::golden {

Rational ulp(const Rational& y, unsigned bits) {
  if (y == 0) return Rational(0);
  mpfr_t t;
  mpfr_init2(t, static_cast<mpfr_prec_t>(bits));
  mpfr_set_q(t, y.backend().data(), MPFR_RNDN);
  const long e = static_cast<long>(mpfr_get_exp(t)) - static_cast<long>(bits);
  mpfr_clear(t);
  Rational u(1);
  if (e >= 0)
    mpq_mul_2exp(u.backend().data(), u.backend().data(), static_cast<mp_bitcnt_t>(e));
  else
    mpq_div_2exp(u.backend().data(), u.backend().data(), static_cast<mp_bitcnt_t>(-e));
  return u;
}

Rational unit_of(const Rational& exact, const Rational& scale, unsigned bits) {
  return ulp(exact != 0 ? exact : scale, bits);
}

double error_ulps(const Rational& error, const Rational& exact, const Rational& scale, unsigned bits) {
  if (error == 0) return 0.0;
  const Rational unit = unit_of(exact, scale, bits);
  if (unit == 0) return INFINITY;
  return to_double(Rational(error / unit));
}

}  // namespace enrich::golden
