// The certified polynomial questions of `enrich prove` (lib/prove/exact_poly.hpp)
// on polynomials whose answers are known in closed form: exact roots at the
// ends and inside, irrational roots enclosed, double roots, root-free
// intervals, and suprema at rational and irrational critical points.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "prove/exact_poly.hpp"
#include "prove/inverse_norm.hpp"

#include <cmath>

using enrich::Rational;
using enrich::prove::Poly;
using enrich::prove::root_in;
using enrich::prove::sup_abs;

namespace {

/// The polynomial through f(1), …, f(n) (degree < n).
template <class F>
Poly sampled(int n, F f) {
  std::vector<Rational> v;
  for (int i = 1; i <= n; ++i) v.push_back(f(Rational(i)));
  return Poly::interpolate(v);
}

}  // namespace

TEST_CASE("interpolation reproduces a polynomial exactly and finds its degree") {
  // 3u⁴ − u/7 + 2/3 from 9 values: degree 4, and exact at points off the nodes.
  auto f = [](const Rational& u) { return 3 * u * u * u * u - u / 7 + Rational(2, 3); };
  const Poly p = sampled(9, f);
  CHECK(p.degree() == 4);
  for (const Rational& u : {Rational(0), Rational(1, 3), Rational(-5, 2), Rational(100)}) CHECK(p(u) == f(u));
  CHECK(sampled(5, [](const Rational&) { return Rational(0); }).is_zero());
}

TEST_CASE("root_in: exact roots at the ends and inside, none where there is none") {
  // (u − 1/3)(u² + 1) on [0, 2]: the only real root, exactly.
  auto r = root_in(sampled(6, [](const Rational& u) { return (u - Rational(1, 3)) * (u * u + 1); }), Rational(2));
  REQUIRE(r);
  CHECK(r->exact());
  CHECK(r->lo == Rational(1, 3));
  // A root at either end is found exactly.
  r = root_in(sampled(4, [](const Rational& u) { return u * (u + 5); }), Rational(2));
  REQUIRE(r);
  CHECK(r->lo == 0);
  r = root_in(sampled(4, [](const Rational& u) { return (u - 2) * (u + 5); }), Rational(2));
  REQUIRE(r);
  CHECK(r->lo == 2);
  // A double root (the Sturm count works on the squarefree part).
  r = root_in(sampled(5, [](const Rational& u) { return (u - Rational(1, 2)) * (u - Rational(1, 2)) * (u + 3); }),
              Rational(1));
  REQUIRE(r);
  CHECK(r->lo == Rational(1, 2));
  // No real root at all; roots just outside [0, U].
  CHECK_FALSE(root_in(sampled(4, [](const Rational& u) { return u * u + 1; }), Rational(10)));
  CHECK_FALSE(root_in(sampled(4, [](const Rational& u) { return (u + Rational(1, 1000)) * (u - Rational(1001, 1000)); }),
                      Rational(1)));
  // Two close roots inside, both simple: still counted.
  CHECK(root_in(sampled(4, [](const Rational& u) { return (u - Rational(1, 2)) * (u - Rational(1, 2) - Rational(1, 1 << 30)); }),
                Rational(1)));
}

TEST_CASE("root_in: an irrational root is enclosed, tightly") {
  const auto r = root_in(sampled(4, [](const Rational& u) { return u * u - 2; }), Rational(2));
  REQUIRE(r);
  CHECK_FALSE(r->exact());
  CHECK(r->lo * r->lo < 2);
  CHECK(r->hi * r->hi > 2);
  CHECK(r->hi - r->lo < Rational(1, 1 << 30) / (1 << 30));
}

TEST_CASE("sup_abs: at a rational critical point, at an end, at an irrational critical point") {
  // u(1 − u) on [0, 1]: 1/4 at u = 1/2, exactly.
  auto s = sup_abs(sampled(4, [](const Rational& u) { return u * (1 - u); }), Rational(1));
  CHECK(s.lo == Rational(1, 4));
  CHECK(s.hi == Rational(1, 4));
  CHECK(s.argmax.lo == Rational(1, 2));
  // u − 3 on [0, 2]: |−3| at u = 0.
  s = sup_abs(sampled(3, [](const Rational& u) { return u - 3; }), Rational(2));
  CHECK(s.lo == 3);
  CHECK(s.argmax.lo == 0);
  // u³ − 2u on [0, 1]: critical point √(2/3), value (4/3)√(2/3) = 1.0886621079036347…
  s = sup_abs(sampled(5, [](const Rational& u) { return u * u * u - 2 * u; }), Rational(1));
  const double expected = 4.0 / 3.0 * std::sqrt(2.0 / 3.0);
  CHECK(s.lo < s.hi);
  CHECK(double(s.lo) == doctest::Approx(expected).epsilon(1e-15));
  CHECK((s.hi - s.lo) / s.hi < Rational(1, 1 << 30) / (1 << 30));  // relative width ≤ 2^−60
  CHECK(s.argmax.lo * s.argmax.lo * 3 < 2);
  CHECK(s.argmax.hi * s.argmax.hi * 3 > 2);
}

TEST_CASE("determinant and decimal: exact, and printed enclosures still enclose") {
  enrich::Matrix<Rational> A(2, 2);
  A << Rational(1, 3), 2, Rational(-1, 5), Rational(7, 2);
  CHECK(enrich::prove::determinant(A) == Rational(1, 3) * Rational(7, 2) + Rational(2, 5));
  CHECK(enrich::prove::decimal(Rational(1, 3), 5, false) == "3.3333e-01");
  CHECK(enrich::prove::decimal(Rational(1, 3), 5, true) == "3.3334e-01");
  CHECK(enrich::prove::decimal(Rational(-2, 3), 3, false) == "-6.67e-01");
}

TEST_CASE("sup_inverse_norm: an interior maximum at an irrational point, enclosed to 1e-6") {
  // One piece, m + 1 = 1: ‖M⁻¹‖ = |2u − u³| / 1 on [0, 1], largest at
  // u = √(2/3) with (4/3)√(2/3); a second row-free piece [1, 3] where
  // |u/4| / 1 stays below it.
  auto poly = [](auto f, int n) {
    std::vector<Rational> v;
    for (int i = 1; i <= n; ++i) v.push_back(f(Rational(i)));
    return Poly::interpolate(v);
  };
  const Poly one = poly([](const Rational&) { return Rational(1); }, 1);
  enrich::prove::InversePiece a{Rational(0), Rational(1), Rational(1),
                                {poly([](const Rational& u) { return 2 * u - u * u * u; }, 4)}, one};
  enrich::prove::InversePiece b{Rational(1), Rational(1), Rational(2), {poly([](const Rational& u) { return u / 4; }, 2)}, one};
  const auto s = enrich::prove::sup_inverse_norm({a, b}, 1);
  const double expected = 4.0 / 3.0 * std::sqrt(2.0 / 3.0);
  CHECK(s.converged);
  CHECK(double(s.lo) <= expected);
  CHECK(double(s.hi) >= expected);
  CHECK(double((s.hi - s.lo) / s.hi) <= 1e-6);
  CHECK(double(s.argmax) == doctest::Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-3));
  // Two rows: the norm is the larger row sum, |u| + |1 − u| = 1 on row 0 and
  // (2u − u³) + 1/10 on row 1.
  enrich::prove::InversePiece c{Rational(0), Rational(1), Rational(1),
                                {poly([](const Rational& u) { return u; }, 2), poly([](const Rational& u) { return 1 - u; }, 2),
                                 poly([](const Rational& u) { return 2 * u - u * u * u; }, 4),
                                 poly([](const Rational&) { return Rational(1, 10); }, 1)},
                                one};
  const auto t = enrich::prove::sup_inverse_norm({c}, 2);
  CHECK(double(t.lo) <= expected + 0.1);
  CHECK(double(t.hi) >= expected + 0.1);
  CHECK(double((t.hi - t.lo) / t.hi) <= 1e-6);
}
