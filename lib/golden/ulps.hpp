// Errors in ulps of the correctly rounded value, at a given binary precision.
#pragma once

#include "arith/scalar.hpp"

namespace enrich::golden {

/// The ulp of the correctly rounded (to nearest) `bits`-bit binary value of
/// y: 2^(e − bits) with 2^(e−1) ≤ |fl(y)| < 2^e (so a y just below a power of
/// two that rounds up to it gets the larger ulp). 0 for y = 0. No exponent
/// limits: the catalogue's values are far from the double range's ends.
Rational ulp(const Rational& y, unsigned bits);

/// |computed − exact| in ulps of fl(exact); when exact is 0, in ulps of
/// fl(scale), the magnitude the value's allowance scales (allowance.hpp). A
/// zero error is 0 ulps; a nonzero error with no unit is +inf.
double error_ulps(const Rational& error, const Rational& exact, const Rational& scale, unsigned bits);
Rational unit_of(const Rational& exact, const Rational& scale, unsigned bits);

}  // namespace enrich::golden
