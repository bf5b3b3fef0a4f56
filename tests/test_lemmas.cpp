// Constants of Section 3 and the identity (3.9).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "lemmas.hpp"

using namespace enrich;

TEST_CASE("μ and λ: closed values, and λ_{0,r} = C(r, p+1)") {
  // μ_{r,k} = r!/((r−p−1)!(p+1−k)!): p = 1, r = 2, k = 0: 2!/(0! 2!) = 1; r = 3, k = 1: 6/(1·1) = 6.
  CHECK(mu(1, 2, 0) == 1);
  CHECK(mu(1, 3, 1) == 6);
  CHECK(mu(2, 5, 1) == 120 / (2 * 2));
  for (int p = 1; p <= 4; ++p)
    for (int r = p + 1; r <= p + 6; ++r) {
      Integer c(1);
      for (int i = 0; i < p + 1; ++i) c = c * (r - i) / (i + 1);
      CHECK(lambda(p, 0, r) == c);
    }
  // λ_{1,2} for p = 1: 2!/1! Σ_{ℓ=0}^{1} C(1,ℓ) C(1, 2−ℓ) = 2 (0 + 1) = 2.
  CHECK(lambda(1, 1, 2) == 2);
}

TEST_CASE("Q_0 equals the h/ρ limit of Corollary 3.2, and the exact hypothesis test agrees with Q_k") {
  for (int p = 1; p <= 4; ++p)
    for (int m = p + 1; m <= p + 5; ++m) {
      CHECK(std::abs(Q(p, m, 0) - corollary32_limit(p, m)) <= 4 * DBL_EPSILON);
      for (int k = 0; k <= p; ++k) {
        const double q = Q(p, m, k);
        // Probe just below and just above Q_k with rationals.
        const Rational below = exact_rational(q * (1 - 1e-9)), above = exact_rational(q * (1 + 1e-9));
        CHECK(meets_Q_hypothesis(p, m, k, below));
        CHECK_FALSE(meets_Q_hypothesis(p, m, k, above));
      }
    }
}

TEST_CASE("identity (3.9) holds exactly for 0 ≤ k ≤ r ≤ 120") {
  Integer fact(1);
  for (int r = 0; r <= 120; ++r) {
    if (r > 0) fact *= r;
    for (int k = 0; k <= r; ++k) {
      const auto id = identity39_exact(r, k);
      if (k < r) CHECK(id.value == 0);
      else CHECK(id.value == (r % 2 == 0 ? fact : Integer(-fact)));
    }
  }
}

TEST_CASE_TEMPLATE("identity (3.9) in floating point stays within 3r + 4 ε of the largest term", S, double, Mpfr) {
  for (int r = 1; r <= 60; ++r)
    for (int k = 0; k < r; ++k) {
      const auto [sum, sum_abs] = identity39_float<S>(r, k);
      using std::abs;
      CHECK(abs(sum) <= S(3 * r + 4) * ScalarTraits<S>::epsilon() * sum_abs);
    }
}
