// Lagrange shape functions (2.2): Kronecker property, closed forms of the
// derivatives, reproduction of polynomials of degree ≤ p, the element rule.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "model/lagrange.hpp"

using namespace enrich;
using enrich::test::close;

namespace {
template <class S>
FeMesh<S> mesh(int p) {
  // Non-uniform vertices: 0, 1/3, 1/2, 5/4.
  std::vector<S> v{S(0), S(1) / S(3), S(1) / S(2), S(5) / S(4)};
  return FeMesh<S>(v, p);
}
}  // namespace

TEST_CASE_TEMPLATE("N_i^h(x_k) = δ_ik at the element's nodes", S, double, Rational, Mpfr) {
  for (int p = 1; p <= 4; ++p) {
    const auto m = mesh<S>(p);
    for (int e = 0; e < m.elements(); ++e)
      for (int l = 0; l <= p; ++l) {
        const auto L = lagrange(m, e, m.node(m.first_node(e) + l), 0);
        for (int i = 0; i <= p; ++i) CHECK(L.d(i, 0) == S(i == l ? 1 : 0));
      }
  }
}

TEST_CASE_TEMPLATE("Lagrange derivatives match closed forms for p = 1 and p = 2", S, double, Rational, Mpfr) {
  const auto m1 = mesh<S>(1);
  const S x = S(2) / S(5);  // in element 1 = [1/3, 1/2], h = 1/6
  const auto L1 = lagrange(m1, 1, x, 1);
  const S h = S(1) / S(6), x0 = S(1) / S(3);
  CHECK(close(L1.d(0, 0), S((x0 + h - x) / h), S(1), 8));
  CHECK(close(L1.d(0, 1), S(-S(1) / h), S(6), 8));
  CHECK(close(L1.d(1, 1), S(S(1) / h), S(6), 8));
  // p = 2, nodes x0, x0 + h/2, x0 + h: N_0 = 2(x − x1)(x − x2)/h², N_0' = 2(2x − x1 − x2)/h², N_0'' = 4/h².
  const auto m2 = mesh<S>(2);
  const auto L2 = lagrange(m2, 1, x, 2);
  const S x1 = x0 + h / S(2), x2 = x0 + h;
  const S scale = S(4) / (h * h);
  CHECK(close(L2.d(0, 0), S(S(2) * (x - x1) * (x - x2) / (h * h)), S(1), 16));
  CHECK(close(L2.d(0, 1), S(S(2) * (S(2) * x - x1 - x2) / (h * h)), scale * h, 16));
  CHECK(close(L2.d(0, 2), S(S(4) / (h * h)), scale, 16));
  CHECK(close(L2.d(1, 2), S(-S(8) / (h * h)), scale, 16));
}

TEST_CASE_TEMPLATE("Σ x_i^ℓ d^kN_i/dx^k = d^k x^ℓ/dx^k for ℓ ≤ p (reproduction)", S, double, Rational, Mpfr) {
  std::mt19937 gen(7);
  for (int p = 1; p <= 4; ++p) {
    const auto m = mesh<S>(p);
    for (int trial = 0; trial < 10; ++trial) {
      const S x = ScalarTraits<S>::from_rational(test::random_rational(gen, Rational(0), Rational(5, 4)));
      const int e = m.element_of(x);
      const auto L = lagrange(m, e, x, p);
      for (int l = 0; l <= p; ++l)
        for (int k = 0; k <= p; ++k) {
          S sum(0), scale(0);
          for (int i = 0; i <= p; ++i) {
            S xp(1);
            for (int t = 0; t < l; ++t) xp *= m.node(m.first_node(e) + i);
            sum += xp * L.d(i, k);
            scale += abs(xp) * L.bound(i, k);
          }
          S expected(0);  // l!/(l−k)! x^(l−k)
          if (k <= l) {
            expected = S(1);
            for (int t = 0; t < k; ++t) expected *= S(l - t);
            for (int t = 0; t < l - k; ++t) expected *= x;
          }
          // 4p + 2 roundings per N_i^(k) (roundoff::lagrange) + l products + sum of p + 1: ≤ 8p + 8.
          CHECK(close(sum, expected, scale, 8 * p + 8));
        }
    }
  }
}

TEST_CASE("element_of: interfaces belong to the element on their right, b to the last") {
  const auto m = mesh<Rational>(2);
  CHECK(m.element_of(Rational(0)) == 0);
  CHECK(m.element_of(Rational(1, 3)) == 1);
  CHECK(m.element_of(Rational(1, 2)) == 2);
  CHECK(m.element_of(Rational(5, 4)) == 2);
  CHECK(m.element_of(Rational(1, 4)) == 0);
  CHECK(m.node_count() == 7);
  CHECK(m.node(1) == Rational(1, 6));
  CHECK(m.node(2) == Rational(1, 3));
}

TEST_CASE("interface nodes are shared bit for bit in double") {
  std::vector<double> v{0.0, 0.1, 0.3, 0.7};
  const FeMesh<double> m(v, 3);
  for (int e = 0; e + 1 < m.elements(); ++e) CHECK(m.node(m.first_node(e + 1)) == v[e + 1]);
}
