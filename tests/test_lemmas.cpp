// Constants of Section 3 and the identity (3.9).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "core/lemmas.hpp"
#include "reference_data.hpp"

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

// μ, λ, Q and the Corollary 3.2 limit against tests/reference/lemma_constants.txt,
// computed from their definitions outside the engine (λ from the sum in the
// proof of Lemma 3.4, checked there against (3.16); Q and the limit to 100
// digits from exact λ and C(r, p+1)). Every (p, r, k) with p ≤ 5, r ≤ p + 7.
TEST_CASE("μ_{r,k} and λ_{k,r} equal their independently computed values exactly") {
  int n = 0;
  for (const auto& rec : test::reference_records("lemma_constants.txt", "mu")) {
    INFO("mu p r k = " << rec[1] << " " << rec[2] << " " << rec[3]);
    CHECK(Rational(mu(std::stoi(rec[1]), std::stoi(rec[2]), std::stoi(rec[3]))) == test::reference_rational(rec[4]));
    ++n;
  }
  for (const auto& rec : test::reference_records("lemma_constants.txt", "lambda")) {
    INFO("lambda p k r = " << rec[1] << " " << rec[2] << " " << rec[3]);
    CHECK(Rational(lambda(std::stoi(rec[1]), std::stoi(rec[2]), std::stoi(rec[3]))) == test::reference_rational(rec[4]));
    ++n;
  }
  CHECK(n == 2 * (2 + 3 + 4 + 5 + 6) * 7);
}

// Q_k and the Corollary 3.2 limit are one pow() and a few divisions from
// exact integers: correctly rounded to within 2 ε (pow is faithful in glibc,
// the quotient and its conversion add one rounding each); asserted at 2 ε
// relative against the 100-digit reference.
TEST_CASE("Q_k and the Corollary 3.2 limit match their 100-digit references within 2 ε") {
  auto within = [](double value, const std::string& reference) {
    const Rational ref = test::reference_rational(reference);
    return abs(exact_rational(value) - ref) <= Rational(2) * exact_rational(DBL_EPSILON) * ref;
  };
  for (const auto& rec : test::reference_records("lemma_constants.txt", "Q")) {
    INFO("Q p m k = " << rec[1] << " " << rec[2] << " " << rec[3] << " reference " << rec[4]);
    CHECK(within(Q(std::stoi(rec[1]), std::stoi(rec[2]), std::stoi(rec[3])), rec[4]));
  }
  for (const auto& rec : test::reference_records("lemma_constants.txt", "corollary32")) {
    INFO("corollary32 p m = " << rec[1] << " " << rec[2]);
    CHECK(within(corollary32_limit(std::stoi(rec[1]), std::stoi(rec[2])), rec[3]));
  }
}

// meets_Q_hypothesis decides h ≤ Q_k ρ exactly; probe it at rationals just
// below and above the reference Q_k (relative 10⁻³⁰: far inside the 100
// digits, far outside any tie), not at points derived from Q() itself.
TEST_CASE("the exact hypothesis test h ≤ Q_k ρ switches at the reference Q_k") {
  const Rational step(1, Integer("1000000000000000000000000000000"));
  int probes = 0;
  for (const auto& rec : test::reference_records("lemma_constants.txt", "Q")) {
    const int p = std::stoi(rec[1]), m = std::stoi(rec[2]), k = std::stoi(rec[3]);
    const Rational q = test::reference_rational(rec[4]);
    INFO("p = " << p << ", m = " << m << ", k = " << k);
    CHECK(meets_Q_hypothesis(p, m, k, q * (1 - step)));
    CHECK_FALSE(meets_Q_hypothesis(p, m, k, q * (1 + step)));
    ++probes;
  }
  CHECK(probes == (2 + 3 + 4 + 5 + 6) * 5);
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
