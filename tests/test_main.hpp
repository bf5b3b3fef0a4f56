// Shared helpers for the doctest suites. Each test file defines
// DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN before including doctest itself.
#pragma once

#include "arith/scalar.hpp"
#include "core/evaluator.hpp"

#include <doctest/doctest.h>

#include <random>

namespace enrich::test {

/// The scalars every property test runs on: the same bodies in double, in
/// exact rationals and in MPFR at 256 bits (as Eigen reruns its tests on a
/// 100-digit type). MPFR's precision is set once per process by
/// `MpfrAt256` below, before any Mpfr value exists.
struct MpfrAt256 {
  MpfrAt256() { set_mpfr_bits(256); }
};
inline const MpfrAt256 mpfr_at_256{};

/// Tolerance for a value that should be `expected`: exactly equal in the exact
/// engine, else within `c` ε times `scale` (c from the operation count of the
/// test's own computation, stated at each call).
template <class S>
bool close(const S& value, const S& expected, const S& scale, int c) {
  using std::abs;
  return abs(value - expected) <= S(c) * ScalarTraits<S>::epsilon() * scale;
}

/// A random rational in [lo, hi] with a denominator up to `den`.
inline Rational random_rational(std::mt19937& gen, const Rational& lo, const Rational& hi, int den = 97) {
  std::uniform_int_distribution<int> d(1, den);
  const int q = d(gen);
  std::uniform_int_distribution<int> n(0, q);
  return lo + (hi - lo) * Rational(n(gen), q);
}

}  // namespace enrich::test
