// Windows φ(z) of (2.4): values, symmetry, support, smoothness at the joins.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "model/window.hpp"
#include "reference_data.hpp"

#include <algorithm>

using namespace enrich;

TEST_CASE("cubic and quartic splines at known points, exactly") {
  const Window cubic(WindowKind::cubic_spline), quartic(WindowKind::quartic_spline);
  Rational v[3];
  cubic.derivatives(Rational(0), 2, v);
  CHECK(v[0] == Rational(2, 3));
  CHECK(v[1] == 0);
  CHECK(v[2] == -8);
  cubic.derivatives(Rational(1, 2), 0, v);
  CHECK(v[0] == Rational(1, 6));  // 2/3 − 1 + 1/2
  cubic.derivatives(Rational(-3, 4), 1, v);
  // 4/3 − 4r + 4r² − 4/3 r³ at r = 3/4: 1/48; dφ/dr = −4 + 8r − 4r² = −1/4, dz = −dr.
  CHECK(v[0] == Rational(1, 48));
  CHECK(v[1] == Rational(1, 4));
  quartic.derivatives(Rational(1, 2), 2, v);
  CHECK(v[0] == Rational(1) - Rational(6, 4) + Rational(1) - Rational(3, 16));
  CHECK(v[1] == Rational(-6) + Rational(6) - Rational(3, 2));
  CHECK(v[2] == Rational(-12) + Rational(24) - Rational(9));
  for (const auto& w : {cubic, quartic}) {
    w.derivatives(Rational(1), 2, v);
    CHECK(v[0] == 0);
    CHECK(v[1] == 0);
    CHECK(v[2] == 0);
    w.derivatives(Rational(11, 10), 2, v);
    CHECK(v[0] == 0);
  }
}

TEST_CASE("splines are C² exactly: derivatives agree on both sides of each join") {
  // Evaluate each piece's polynomial at the join from both sides by taking
  // points that approach it; exact rationals make the one-sided limits
  // polynomial identities, so compare at the join through the neighbouring
  // piece's formula: the value at r = 1/2 (inner piece) against the outer
  // piece's value, obtained at r = 1/2 + t for t → 0 via exact polynomial
  // extrapolation from three points.
  const Window cubic(WindowKind::cubic_spline);
  auto outer = [&](const Rational& r, int k) {
    Rational v[3];
    cubic.derivatives(r, 2, v);
    return v[k];
  };
  for (int k = 0; k <= 2; ++k) {
    // The outer piece's k-th derivative is a polynomial of degree ≤ 3 − k:
    // Lagrange extrapolation from 4 points right of 1/2 recovers it at 1/2.
    const Rational t[4] = {Rational(51, 100), Rational(52, 100), Rational(53, 100), Rational(54, 100)};
    Rational at_join = 0;
    for (int i = 0; i < 4; ++i) {
      Rational w = outer(t[i], k);
      for (int j = 0; j < 4; ++j)
        if (j != i) w *= (Rational(1, 2) - t[j]) / (t[i] - t[j]);
      at_join += w;
    }
    CHECK(at_join == outer(Rational(1, 2), k));
  }
}

TEST_CASE_TEMPLATE("windows are even, nonnegative inside the support, zero outside", S, double, Rational) {
  for (const auto kind : {WindowKind::cubic_spline, WindowKind::quartic_spline}) {
    const Window w(kind);
    for (int i = -12; i <= 12; ++i) {
      const S z = S(i) / S(10);
      S a[3], b[3];
      w.derivatives(z, 2, a);
      w.derivatives(S(-z), 2, b);
      CHECK(a[0] == b[0]);
      CHECK(a[1] == -b[1]);
      CHECK(a[2] == b[2]);
      if (i > -10 && i < 10) CHECK(a[0] > S(0));
      if (i <= -10 || i >= 10) CHECK(a[0] == S(0));
    }
  }
}

TEST_CASE("Gaussian: 1 at the centre, 0 at |z| = 1, only C⁰, not rational") {
  const Window g(WindowKind::gaussian);
  double v;
  g.derivatives(0.0, 0, &v);
  CHECK(v == 1.0);
  g.derivatives(1.0, 0, &v);
  CHECK(std::abs(v) <= 4 * DBL_EPSILON);
  CHECK(g.smoothness() == 0);
  CHECK_FALSE(g.is_rational());
  double d[2];
  CHECK_THROWS(g.derivatives(0.5, 1, d));
}

// Every window against tests/reference/window_values.txt (closed forms
// evaluated outside the engine, exact for the splines, 100 digits for the
// Gaussian). The exact engine must reproduce the splines exactly. For a
// floating engine the first-order bound is 4.5 ε times the closed form's
// condition scale (the generator's last column): Horner's rule on a
// polynomial of degree ≤ 4 in t ∈ [0, 1] with one rounded coefficient
// division commits at most 2·4 + 1 roundings of u = ε/2 per term, and the
// engine's s = 1 − r form of the outer pieces is exact at dyadic z
// (Sterbenz) and better conditioned than the r form the scale is taken from;
// for the Gaussian the scale (e^(−u)(1 + u) + tail)/(1 − tail) covers the few
// roundings of u = (z/c)², of the exponentials, the difference and the
// quotient. Measured: 0.49 ε × scale in double, long double and MPFR-257
// alike; asserted at 1 ε × scale, so an error twice the measured one fails,
// and a changed constant (c = 1/2 for 2/5 moves φ(1/2) from 0.208 to 0.356)
// is 10¹⁵ times outside.
TEST_CASE_TEMPLATE("every window matches its independent reference values", S, double, long double, Mpfr, Rational) {
  double worst = 0;  // max |error| / (ε scale), reported below
  int compared = 0;
  for (const std::string name : {"cubic-spline", "quartic-spline", "gaussian"}) {
    const Window w = *Window::parse(name);
    if (is_exact_v<S> && !w.is_rational()) continue;
    for (const auto& rec : test::reference_records("window_values.txt", name)) {
      const Rational z = test::reference_rational(rec[1]), expected = test::reference_rational(rec[3]);
      const int k = std::stoi(rec[2]);
      S v[3];
      w.derivatives(ScalarTraits<S>::from_rational(z), k, v);
      const Rational error = abs(ScalarTraits<S>::to_rational(v[k]) - expected);
      INFO(name << " z = " << rec[1] << " k = " << k << " reference " << rec[3]);
      ++compared;
      if constexpr (is_exact_v<S>) {
        CHECK(error == 0);
      } else {
        const Rational allowance = ScalarTraits<S>::to_rational(ScalarTraits<S>::epsilon()) *
                                   test::reference_rational(rec[4]);
        CHECK(error <= allowance);
        if (allowance > 0) worst = std::max(worst, to_double(Rational(error / allowance)));
      }
    }
  }
  CHECK(compared >= 100);
  MESSAGE(ScalarTraits<S>::name() << ": " << compared << " window values, worst error " << worst
                                  << " ε × condition scale");
}

TEST_CASE("window names round-trip") {
  for (const auto& n : Window::names()) CHECK(Window::parse(n)->name() == n);
  CHECK_FALSE(Window::parse("cubic"));
}
