// I_x^ρ by binary search equals the set a full scan selects.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "model/particles.hpp"

using namespace enrich;

TEST_CASE_TEMPLATE("neighbours() equals the brute-force set |x − x_j| ≤ ρ", S, double, Rational) {
  std::mt19937 gen(3);
  std::vector<S> xs;
  for (int j = 0; j <= 40; ++j) xs.push_back(S(j) / S(40) + (j % 3 == 0 ? S(1) / S(1000) : S(0)));
  const S rho = S(1) / S(10);
  const Particles<S> particles(xs, rho);
  for (int trial = 0; trial < 300; ++trial) {
    // Include points at distance exactly ρ from a particle.
    const S x = trial % 3 == 0 ? S(xs[trial % xs.size()] + rho)
                               : ScalarTraits<S>::from_rational(test::random_rational(gen, Rational(0), Rational(1), 400));
    const auto [first, last] = particles.neighbours(x);
    for (int j = 0; j < particles.count(); ++j) {
      using std::abs;
      const bool inside = (x - xs[j] <= rho) && (xs[j] - x <= rho);
      CHECK(inside == (j >= first && j < last));
    }
  }
}
