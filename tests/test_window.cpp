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
  // Exactly 0 on the edge, in every floating engine and by either
  // parameter: a particle at distance ρ weighs nothing (Remark 2.4's N_j = 0).
  for (double z : {1.0, -1.0}) {
    g.derivatives(z, 0, &v);
    CHECK(v == 0.0);
    long double lv;
    g.derivatives(static_cast<long double>(z), 0, &lv);
    CHECK(lv == 0.0L);
    const MpfrPrecisionScope scope(100);
    Mpfr mv;
    g.derivatives(Mpfr(z), 0, &mv);
    CHECK(mv == 0);
    Window::gaussian_decay(Rational(9, 2), true).derivatives(z, 0, &v);
    CHECK(v == 0.0);
  }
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
/// The windows of tests/reference/window_values.txt under its labels; every
/// one takes the pieces' derivatives (the reference differentiates them too,
/// one-sided at r = 0 from z ≥ 0).
Window reference_window(const std::string& label) {
  Window w = Window(WindowKind::cubic_spline);
  if (label == "power-2-3") {
    w = Window::power(2, 3);
  } else if (label == "power-1-4") {
    w = Window::power(1, 4);
  } else if (label == "compadre-cardinal-bspline") {
    w = Window::piecewise({Rational(1, 2), Rational(1)}, {{1, 0, -6, 6}, {2, -6, 6, -2}});
  } else if (label == "gaussian-decay-9/2-cut") {
    w = Window::gaussian_decay(Rational(9, 2), false);
  } else if (label == "gaussian-shape-2/5-shifted") {
    w = Window::gaussian_shape(Rational(2, 5), true);
  } else {
    w = *Window::parse(label);
  }
  w.set_one_sided(true);
  return w;
}

TEST_CASE_TEMPLATE("every window matches its independent reference values", S, double, long double, Mpfr, Rational) {
  double worst = 0;  // max |error| / (ε scale), reported below
  int compared = 0;
  for (const std::string name : {"cubic-spline", "quartic-spline", "gaussian", "wendland-c2", "wendland-c4", "wendland-c6",
                                 "power-2-3", "power-1-4", "compadre-cardinal-bspline", "gaussian-decay-9/2-cut",
                                 "gaussian-shape-2/5-shifted"}) {
    const Window w = reference_window(name);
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
  CHECK(compared == (is_exact_v<S> ? 432 : 558));
  MESSAGE(ScalarTraits<S>::name() << ": " << compared << " window values, worst error " << worst
                                  << " ε × condition scale");
}

TEST_CASE("window names round-trip") {
  for (const auto& n : Window::names()) CHECK(Window::parse(n)->name() == n);
  CHECK_FALSE(Window::parse("cubic"));
}

// Smoothness decided exactly from the pieces: the known orders of each
// family (Wendland ψ_{3,k} is C^(2k); (1 − r^a)^b is C^(b−1) at the edge and
// only C⁰ at z = 0 when a = 1; the cardinal B-spline is C²).
TEST_CASE("every family's smoothness is its textbook order") {
  CHECK(Window(WindowKind::cubic_spline).smoothness() == 2);
  CHECK(Window(WindowKind::quartic_spline).smoothness() == 2);
  CHECK(Window(WindowKind::wendland_c2).smoothness() == 2);
  CHECK(Window(WindowKind::wendland_c4).smoothness() == 4);
  CHECK(Window(WindowKind::wendland_c6).smoothness() == 6);
  CHECK(Window::power(2, 3).smoothness() == 2);
  CHECK(Window::power(2, 1).smoothness() == 0);
  CHECK(Window::power(1, 4).smoothness() == 0);
  CHECK(Window::power(4, 5).smoothness() == 4);
  CHECK(Window::piecewise({Rational(1, 2), Rational(1)}, {{1, 0, -6, 6}, {2, -6, 6, -2}}).smoothness() == 2);
  // A join that matches in value only: 1 − r/2 and (3/2)(1 − r), both 3/4 at r = 1/2.
  CHECK(Window::piecewise({Rational(1, 2), Rational(1)}, {{1, Rational(-1, 2)}, {Rational(3, 2), Rational(-3, 2)}}).smoothness() == 0);
  // Smooth at 0 (even) and C² at the edge (a triple zero), only C⁰ at the
  // join: 1 − r² and 6(1 − r)³ meet at 3/4 with slopes −1 and −9/2.
  CHECK(Window::piecewise({Rational(1, 2), Rational(1)}, {{1, 0, -1}, {6, -18, 18, -6}}).smoothness() == 0);
  CHECK(Window::gaussian_shape(Rational(2, 5), true).smoothness() == 0);
  CHECK(Window::gaussian_decay(Rational(9, 2), false).smoothness() == -1);
  CHECK(Window::piecewise({Rational(1)}, {{1}}).smoothness() == -1);  // the boxcar
  CHECK(Window(WindowKind::wendland_c6).degree() == 11);
  CHECK(Window::power(4, 5).degree() == 20);
}

TEST_CASE("the cubic spline is Compadre's cardinal B-spline times 2/3, exactly") {
  const Window ours(WindowKind::cubic_spline);
  const Window theirs = Window::piecewise({Rational(1, 2), Rational(1)}, {{1, 0, -6, 6}, {2, -6, 6, -2}});
  for (int i = -20; i <= 20; ++i) {
    Rational a[3], b[3];
    ours.derivatives(Rational(i, 17), 2, a);
    theirs.derivatives(Rational(i, 17), 2, b);
    for (int k = 0; k < 3; ++k) CHECK(a[k] == Rational(2, 3) * b[k]);
  }
}

TEST_CASE("a user's piecewise window is refused unless it is a window") {
  auto refused = [](const std::vector<Rational>& ends, const std::vector<std::vector<Rational>>& pieces, const char* why) {
    try {
      Window::piecewise(ends, pieces);
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      CHECK(std::string(e.what()).find(why) != std::string::npos);
    }
  };
  refused({Rational(1)}, {{1, -2}}, "must be > 0");                      // 1 − 2r vanishes at 1/2
  refused({Rational(1)}, {{Rational(1, 4), -1, 1}}, "must be > 0");      // (r − 1/2)², a double root inside
  refused({Rational(1)}, {{0, 1}}, "must be > 0");                       // 0 at the centre
  // (r − 1/8)(r − 3/8): > 0 at 0 and at the midpoint 1/2, < 0 between its roots.
  refused({Rational(1)}, {{Rational(3, 64), Rational(-1, 2), 1}}, "must be > 0");
  refused({Rational(1, 2)}, {{1, -1}}, "must end at r = 1");
  refused({Rational(1, 2), Rational(1, 4), Rational(1)}, {{1}, {1}, {1}}, "must increase");
  refused({Rational(1, 2), Rational(1)}, {{1}}, "one coefficient list per piece");
  refused({Rational(1, 2), Rational(1)}, {{1, -2}, {1}}, "must be > 0");  // 0 at the join r = 1/2
  std::vector<Rational> high(Window::max_degree + 2, Rational(0));
  high[0] = 1;
  high.back() = -1;
  refused({Rational(1)}, {high}, "degree");
  CHECK_THROWS_AS(Window::power(0, 2), std::invalid_argument);
  CHECK_THROWS_AS(Window::power(5, 5), std::invalid_argument);
  CHECK_THROWS_AS(Window::gaussian_decay(Rational(0), true), std::invalid_argument);
}

TEST_CASE("an open support drops the edge, a closed one keeps it") {
  Window box = Window::piecewise({Rational(1)}, {{1}});
  Rational v;
  box.derivatives(Rational(-1), 0, &v);
  CHECK(v == 1);
  box.set_open(true);
  box.derivatives(Rational(-1), 0, &v);
  CHECK(v == 0);
  box.derivatives(Rational(99, 100), 0, &v);
  CHECK(v == 1);
}
