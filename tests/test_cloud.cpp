// MLS on point clouds in d = 1, 2, 3 (core/cloud_evaluator.hpp): the basis,
// the windows, the reproduction of every polynomial of degree ≤ m with its
// gradient and Hessian (exactly 0 in rationals, within the stated round-off
// allowance in floating point), the GMLS coefficients, the d = 1 cloud
// against the 1D chain (a different algorithm: LDLᵀ of Hankel moments), and
// the exact reasons of a singular M(x) (Remark 2.3).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "audit/cloud_audit.hpp"
#include "checks/cloud_run.hpp"
#include "core/cloud_degeneracy.hpp"
#include "core/cloud_evaluator.hpp"
#include "golden/cloud_entries.hpp"
#include "scene/cloud_scene.hpp"
#include "scene/scene.hpp"

#include <random>

using namespace enrich;

namespace {

template <class S>
Cloud<S> cloud_from(int d, const std::vector<Rational>& points, const Rational& rho, const CloudWindow& w, int m) {
  Cloud<S> c{d, {}, ScalarTraits<S>::from_rational(rho), w, m};
  for (const auto& q : points) c.points.push_back(ScalarTraits<S>::from_rational(q));
  return c;
}

/// n random particles in [0, 1]^d, no repeats: with denominators up to 64,
/// or (`dyadic`) multiples of 1/256, exact in every floating engine.
std::vector<Rational> random_cloud(std::mt19937& gen, int d, int n, bool dyadic = false) {
  std::vector<Rational> out;
  std::set<std::vector<Rational>> seen;
  std::uniform_int_distribution<int> k(0, 256);
  while (static_cast<int>(seen.size()) < n) {
    std::vector<Rational> p;
    for (int i = 0; i < d; ++i)
      p.push_back(dyadic ? Rational(k(gen), 256) : test::random_rational(gen, Rational(0), Rational(1), 64));
    if (seen.insert(p).second) out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

/// q(ξ) = ξ^e and its derivative ∂^s q at ξ (exactly, any scalar).
template <class S>
S monomial_derivative(const Exponent& e, int d, int s, const S* xi) {
  Exponent order{};
  if (s >= 1 && s <= d) order[static_cast<std::size_t>(s - 1)] = 1;
  if (s > d)
    for (int i = 0; i < d; ++i)
      for (int k = i; k < d; ++k)
        if (hessian_slot(d, i, k) == s) {
          ++order[static_cast<std::size_t>(i)];
          ++order[static_cast<std::size_t>(k)];
        }
  S v(1);
  for (int i = 0; i < d; ++i) {
    const int p = e[static_cast<std::size_t>(i)], o = order[static_cast<std::size_t>(i)];
    if (o > p) return S(0);
    for (int t = 0; t < o; ++t) v *= S(p - t);
    for (int t = 0; t < p - o; ++t) v *= xi[i];
  }
  return v;
}

const CloudWindow tensor_cubic(Window(WindowKind::cubic_spline), WindowForm::tensor);
const CloudWindow radial_power(Window::power(2, 3), WindowForm::radial);  // (1 − r²)³

}  // namespace

TEST_CASE("the complete basis of degree m in d variables: C(m + d, d) monomials in graded order") {
  for (int d = 1; d <= 3; ++d)
    for (int m = 0; m <= 5; ++m) {
      const MultiIndices P(d, m);
      long expected = 1;
      for (int i = 1; i <= d; ++i) expected = expected * (m + i) / i;
      CHECK(P.size() == expected);
      for (int a = 0; a < P.size(); ++a) {
        CHECK(P.index_of(P[a]) == a);
        if (a > 0) CHECK(P.total_degree(a) >= P.total_degree(a - 1));
      }
    }
  const MultiIndices P(2, 2);
  static const char* const names[] = {"x", "y"};
  std::string order;
  for (int a = 0; a < P.size(); ++a) order += P.name(a, names) + ",";
  CHECK(order == "1,x,y,x^2,x y,y^2,");
  CHECK(P.linear(1) == 2);
  CHECK(P.quadratic(0, 1) == 4);
  CHECK(P.quadratic(1, 1) == 5);
  const Rational z[] = {Rational(2), Rational(-3)};
  Rational v[6];
  P.values(z, v);
  CHECK(v[3] == 4);
  CHECK(v[4] == -6);
  CHECK(v[5] == 9);
}

TEST_CASE("cloud windows: tensor products and (1 - r^2)^3 with their derivatives, exactly") {
  CHECK(tensor_cubic.is_rational());
  CHECK(radial_power.is_rational());
  CHECK_FALSE(CloudWindow(Window(WindowKind::cubic_spline), WindowForm::radial).is_rational());
  CHECK_FALSE(CloudWindow(Window::power(3, 2), WindowForm::radial).is_rational());
  const int d = 3;
  const Rational z[] = {Rational(1, 3), Rational(-1, 4), Rational(1, 2)};
  Rational w[10];
  REQUIRE(CloudWindowTables<Rational>(radial_power).values(z, d, 2, w));
  const Rational s = z[0] * z[0] + z[1] * z[1] + z[2] * z[2], u = 1 - s;
  CHECK(w[0] == u * u * u);
  for (int i = 0; i < d; ++i) {
    CHECK(w[gradient_slot(i)] == -6 * z[i] * u * u);
    for (int k = i; k < d; ++k) CHECK(w[hessian_slot(d, i, k)] == 24 * z[i] * z[k] * u - (i == k ? 6 * u * u : Rational(0)));
  }
  REQUIRE(CloudWindowTables<Rational>(tensor_cubic).values(z, d, 2, w));
  Rational f[3][3];
  for (int i = 0; i < d; ++i) Window(WindowKind::cubic_spline).derivatives(z[i], 2, f[i]);
  CHECK(w[0] == f[0][0] * f[1][0] * f[2][0]);
  CHECK(w[gradient_slot(1)] == f[0][0] * f[1][1] * f[2][0]);
  CHECK(w[hessian_slot(d, 0, 2)] == f[0][1] * f[1][0] * f[2][1]);
  CHECK(w[hessian_slot(d, 2, 2)] == f[0][0] * f[1][0] * f[2][2]);
  // Outside: the ball misses (1/2, 1/2, 3/4) (s = 17/16), the box holds it.
  const Rational corner[] = {Rational(1, 2), Rational(1, 2), Rational(3, 4)};
  CHECK_FALSE(CloudWindowTables<Rational>(radial_power).values(corner, d, 0, w));
  CHECK(CloudWindowTables<Rational>(tensor_cubic).values(corner, d, 0, w));
  const Rational edge[] = {Rational(1), Rational(0), Rational(0)};
  CHECK(CloudWindowTables<Rational>(radial_power).values(edge, d, 2, w));
  CHECK(w[0] == 0);
}

TEST_CASE("a radial window through r = sqrt(s): gradient and Hessian against central differences in MPFR") {
  const int d = 2;
  Window gaussian = Window::gaussian_shape(Rational(2, 5), true);
  gaussian.set_one_sided(true);  // C⁰ at the edge only; smooth at the points below
  for (const Window& phi : {Window(WindowKind::cubic_spline), Window(WindowKind::wendland_c4), gaussian}) {
    CAPTURE(phi.name());
    const CloudWindow cw(phi, WindowForm::radial);
    const CloudWindowTables<Mpfr> w(cw);
    const Mpfr h("1e-25");
    for (const auto& [a, b] : {std::pair{"0.3", "-0.2"}, std::pair{"0.05", "0.61"}, std::pair{"-0.4", "0.4"}}) {
      const Mpfr z[] = {Mpfr(a), Mpfr(b)};
      Mpfr v[6];
      REQUIRE(w.values(z, d, 2, v));
      for (int i = 0; i < d; ++i) {
        Mpfr zp[] = {z[0], z[1]}, zm[] = {z[0], z[1]}, vp[6], vm[6];
        zp[i] += h;
        zm[i] -= h;
        w.values(zp, d, 1, vp);
        w.values(zm, d, 1, vm);
        using std::abs;
        // Central differences are exact to O(h²) ≈ 1e-50 (the derivatives are smooth here).
        CHECK(abs((vp[0] - vm[0]) / (2 * h) - v[gradient_slot(i)]) < Mpfr("1e-45"));
        for (int k = 0; k < d; ++k)
          CHECK(abs((vp[gradient_slot(k)] - vm[gradient_slot(k)]) / (2 * h) - v[hessian_slot(d, i, k)]) < Mpfr("1e-45"));
      }
    }
    // At the origin the limits: gradient 0, Hessian φ″(0) I.
    const Mpfr o[] = {Mpfr(0), Mpfr(0)};
    Mpfr v[6], f[3];
    w.values(o, d, 2, v);
    phi.derivatives(Mpfr(0), 2, f);
    CHECK(v[gradient_slot(0)] == 0);
    CHECK(v[hessian_slot(d, 0, 0)] == f[2]);
    CHECK(v[hessian_slot(d, 0, 1)] == 0);
  }
}

TEST_CASE("reproduction of every polynomial of degree <= m, its gradient and Hessian: exact in rationals") {
  std::mt19937 gen(33);
  for (int d = 1; d <= 3; ++d)
    for (int m = 1; m <= 3; ++m)
      for (const CloudWindow* w : {&tensor_cubic, &radial_power}) {
        CAPTURE(d);
        CAPTURE(m);
        CAPTURE(w->name());
        // Denominators up to 64 in 1D; in 2D and 3D multiples of 1/256 (the
        // Gram matrices' rationals grow too long otherwise: seconds a point).
        const int n = d == 1 ? 12 : d == 2 ? 40 : 60;
        const Rational rho = d == 1 ? Rational(3, 8) : d == 2 ? Rational(1, 2) : Rational(3, 4);
        const Cloud<Rational> cloud = cloud_from<Rational>(d, random_cloud(gen, d, n, d >= 2), rho, *w, m);
        CloudEvaluator<Rational> point(cloud, 2, true);
        const MultiIndices Q(d, m);
        int evaluated = 0;
        // One point for d = 3, m = 3 (about a second each in rationals).
        const int points = d == 3 && m == 3 ? 1 : 4;
        for (int t = 0; t < points; ++t) {
          Rational x[3];
          for (int i = 0; i < d; ++i) x[i] = test::random_rational(gen, Rational(1, 4), Rational(3, 4), 32);
          if (!point.reinit(x)) continue;
          ++evaluated;
          for (int s = 0; s < point.slots(); ++s) {
            CHECK(point.consistency_residual(s) == 0);
            if (slot_order(d, s) <= m) CHECK(point.consistency_residual(s, true) == 0);
            // In the global coordinates: Σ_j ∂^s N_j q(x_j) = ∂^s q(x), the same for c_j^(s).
            for (int e = 0; e < Q.size(); ++e) {
              Rational sum(0), diffuse(0);
              for (std::size_t q = 0; q < point.neighbours().size(); ++q) {
                const Rational qj = monomial_derivative<Rational>(Q[e], d, 0, cloud.point(point.neighbours()[q]));
                sum += point.shape(static_cast<int>(q), s) * qj;
                if (slot_order(d, s) <= m) diffuse += point.diffuse(static_cast<int>(q), s) * qj;
              }
              CHECK(sum == monomial_derivative<Rational>(Q[e], d, s, x));
              if (slot_order(d, s) <= m) CHECK(diffuse == monomial_derivative<Rational>(Q[e], d, s, x));
            }
          }
        }
        CHECK(evaluated == points);
      }
}

TEST_CASE("true derivatives are the derivatives: central differences of N_j in MPFR") {
  std::mt19937 gen(7);
  set_mpfr_bits(256);
  const int d = 2, m = 2;
  const auto pts = random_cloud(gen, d, 40);
  const Cloud<Mpfr> cloud = cloud_from<Mpfr>(d, pts, Rational(1, 2), tensor_cubic, m);
  CloudEvaluator<Mpfr> point(cloud, 2), near(cloud, 1);
  // x off every join and edge of the particles' windows (no x − x_j = ±ρ/2, ±ρ
  // with x_j of denominator ≤ 64), where N_j is smooth; h ≈ ε^(1/3) balances
  // the differences' O(h²) against their rounding ε/h.
  const Mpfr x[] = {Mpfr("0.413"), Mpfr("0.5671")}, h("1e-26");
  REQUIRE(point.reinit(x));
  for (int i = 0; i < d; ++i) {
    Mpfr xp[] = {x[0], x[1]}, xm[] = {x[0], x[1]};
    xp[i] += h;
    xm[i] -= h;
    std::vector<Mpfr> plus(static_cast<std::size_t>(cloud.size()) * 3), minus(plus.size());
    for (auto [xs, out] : {std::pair{xp, &plus}, std::pair{xm, &minus}}) {
      REQUIRE(near.reinit(xs));
      for (std::size_t q = 0; q < near.neighbours().size(); ++q)
        for (int s = 0; s < 3; ++s)
          (*out)[static_cast<std::size_t>(near.neighbours()[q]) * 3 + static_cast<std::size_t>(s)] = near.shape(static_cast<int>(q), s);
    }
    for (std::size_t q = 0; q < point.neighbours().size(); ++q) {
      const std::size_t j = static_cast<std::size_t>(point.neighbours()[q]);
      using std::abs;
      CHECK(abs((plus[j * 3] - minus[j * 3]) / (2 * h) - point.shape(static_cast<int>(q), gradient_slot(i))) < Mpfr("1e-45"));
      for (int k = 0; k < d; ++k)
        CHECK(abs((plus[j * 3 + 1 + static_cast<std::size_t>(k)] - minus[j * 3 + 1 + static_cast<std::size_t>(k)]) / (2 * h) -
                  point.shape(static_cast<int>(q), hessian_slot(d, i, k))) < Mpfr("1e-45"));
    }
  }
}

TEST_CASE("d = 1: the cloud equals the 1D chain exactly (direct LU against LDLT of Hankel moments)") {
  const SceneSpec scene = parse_scene(
      "[mesh]\ndomain = [0, 1]\nelements = 4\n"
      "[particles]\npositions = [\"0\", \"1/9\", \"1/4\", \"2/5\", \"1/2\", \"5/8\", \"3/4\", \"7/8\", \"1\"]\n"
      "dilation = \"1/2\"\nwindow = \"quartic-spline\"\n"
      "[enrichment]\nmode = \"mls\"\nconsistency = 3\n[sample]\npoints = [\"0\"]\n",
      "d1");
  const Problem<Rational> pb = instantiate<Rational>(scene);
  const Cloud<Rational> cloud = cloud_from<Rational>(1, scene.particles, scene.rho, CloudWindow(scene.window, WindowForm::tensor), 3);
  Evaluator<Rational> line(pb, 2);
  CloudEvaluator<Rational> point(cloud, 2);
  for (const Rational& x : {Rational(0), Rational(1, 7), Rational(1, 2), Rational(5, 8), Rational(29, 31), Rational(1)}) {
    CAPTURE(rational_string(x));
    line.reinit(x, rational_string(x));
    REQUIRE(point.reinit(&x));
    int compared = 0;
    for (std::size_t q = 0; q < point.neighbours().size(); ++q) {
      const int row = point.neighbours()[q] - line.first_particle();
      REQUIRE(row >= 0);
      REQUIRE(row < line.shapes().rows());
      for (int k = 0; k <= 2; ++k) CHECK(point.shape(static_cast<int>(q), k) == line.shapes()(row, k));
      ++compared;
    }
    CHECK(compared == line.shapes().rows());
  }
}

TEST_CASE("floating point: the residual of (2.5) within its stated allowance, and the forward error against the exact twin") {
  std::mt19937 gen(5);
  set_mpfr_bits(256);
  double worst_ratio = 0, worst_forward = 0;
  for (int d = 2; d <= 3; ++d)
    for (int m = 1; m <= 3; ++m)
      for (const CloudWindow* w : {&tensor_cubic, &radial_power}) {
        // Dyadic particles and points: the floating engines see the exact problem.
        const auto pts = random_cloud(gen, d, d == 2 ? 50 : 60, true);
        const Rational rho = d == 2 ? Rational(1, 2) : Rational(3, 4);
        const Cloud<Rational> exact = cloud_from<Rational>(d, pts, rho, *w, m);
        const Cloud<double> dbl = cloud_from<double>(d, pts, rho, *w, m);
        const Cloud<Mpfr> mp = cloud_from<Mpfr>(d, pts, rho, *w, m);
        CloudEvaluator<Rational> ex(exact, 2);
        CloudEvaluator<double> fd(dbl, 2, true);
        CloudEvaluator<Mpfr> fm(mp, 2, true);
        for (int t = 0; t < (d == 3 && m == 3 ? 1 : 3); ++t) {
          Rational x[3];
          double xd[3];
          Mpfr xm[3];
          std::uniform_int_distribution<int> k(256, 768);
          for (int i = 0; i < d; ++i) {
            x[i] = Rational(k(gen), 1024);
            xd[i] = round_to_double(x[i]);
            xm[i] = Mpfr(xd[i]);
          }
          if (!ex.reinit(x)) continue;
          REQUIRE(fd.reinit(xd));
          REQUIRE(fm.reinit(xm));
          REQUIRE(fd.neighbours() == ex.neighbours());
          for (int s = 0; s < fd.slots(); ++s) {
            const double r = fd.consistency_residual(s), a = fd.consistency_allowance(s);
            CHECK(r <= a);
            CHECK(fm.consistency_residual(s) <= fm.consistency_allowance(s));
            if (slot_order(d, s) <= m) CHECK(fd.consistency_residual(s, true) <= fd.consistency_allowance(s, true));
            worst_ratio = std::max(worst_ratio, r / a);
            for (std::size_t q = 0; q < fd.neighbours().size(); ++q) {
              const Rational e = ex.shape(static_cast<int>(q), s);
              const double err = std::abs(round_to_double(Rational(exact_rational(fd.shape(static_cast<int>(q), s)) - e)));
              worst_forward = std::max(worst_forward, err / (1 + std::abs(round_to_double(e))));
            }
          }
        }
      }
  MESSAGE("worst residual / allowance " << worst_ratio << ", worst forward error " << worst_forward);
  CHECK(worst_ratio > 0);  // the allowance is not vacuous
}

// The golden files' per-value allowances (golden/cloud_allowance.hpp) are
// upper bounds on the floating engines' forward errors: M, every ∂^s N_j and
// every GMLS coefficient, in double and long double, against the exact twin
// (rational windows) or MPFR at 256 bits (a radial Wendland window in r).
template <class S>
void hold_allowances(const CloudWindow& w, std::mt19937& gen, double& worst) {
  for (int d = 2; d <= 3; ++d)
    for (int m = 1; m <= 3; ++m) {
      const auto pts = random_cloud(gen, d, d == 2 ? 40 : 50, true);
      const Rational rho = d == 2 ? Rational(1, 2) : Rational(3, 4);
      const Cloud<S> fl = cloud_from<S>(d, pts, rho, w, m);
      CloudEvaluator<S> ev(fl, 2, true);
      const bool rational = w.is_rational();
      const Cloud<Rational> exact = cloud_from<Rational>(d, pts, rho, rational ? w : tensor_cubic, m);
      const Cloud<Mpfr> mp = cloud_from<Mpfr>(d, pts, rho, w, m);
      CloudEvaluator<Rational> ex(exact, 2, true);
      CloudEvaluator<Mpfr> em(mp, 2, true);
      std::uniform_int_distribution<int> k(256, 768);
      for (int t = 0; t < (d == 3 ? 1 : 3); ++t) {
        Rational x[3];
        S xs[3];
        Mpfr xm[3];
        for (int i = 0; i < d; ++i) {
          x[i] = Rational(k(gen), 1024);
          xs[i] = ScalarTraits<S>::from_rational(x[i]);
          xm[i] = ScalarTraits<Mpfr>::from_rational(x[i]);
        }
        if (!ev.reinit(xs)) continue;
        std::vector<golden::Entry<Rational>> ref;
        if (rational) {
          REQUIRE(ex.reinit(x));
          ref = golden::cloud_point_entries<Rational>(ex, true, nullptr);
        } else {
          REQUIRE(em.reinit(xm));
          for (const auto& e : golden::cloud_point_entries<Mpfr>(em, true, nullptr))
            ref.push_back({e.quantity, e.indices, ScalarTraits<Mpfr>::to_rational(e.value), {}, {}});
        }
        const auto al = golden::cloud_allowances(ev, true);
        const auto got = golden::cloud_point_entries<S>(ev, true, &al);
        REQUIRE(got.size() == ref.size());
        for (std::size_t i = 0; i < got.size(); ++i) {
          CAPTURE(got[i].quantity);
          REQUIRE(got[i].indices == ref[i].indices);
          const Rational err = abs(Rational(ScalarTraits<S>::to_rational(got[i].value) - ref[i].value));
          const Rational allowance = ScalarTraits<S>::to_rational(got[i].allowance);
          CHECK(err <= allowance);
          if (allowance > 0) worst = std::max(worst, to_double(Rational(err / allowance)));
        }
      }
    }
}

TEST_CASE("the golden allowances bound the forward error of M, N_j and its derivatives, and the GMLS coefficients") {
  std::mt19937 gen(17);
  set_mpfr_bits(256);
  const CloudWindow radial_wendland(Window(WindowKind::wendland_c4), WindowForm::radial);
  double worst = 0;
  for (const CloudWindow* w : {&tensor_cubic, &radial_power, &radial_wendland}) {
    hold_allowances<double>(*w, gen, worst);
    hold_allowances<long double>(*w, gen, worst);
  }
  // Near-degenerate: the unit circle's rational points (rounded to double, so
  // that every engine sees the same inputs) with (1, 0) moved to (1 + 2^-10, 0),
  // κ about 10^8: there the errors of α reach the derivatives through the
  // recursion's operators A_(s,t), which the allowance must carry.
  std::vector<Rational> circle;
  for (const auto& [a, b, c] : std::vector<std::array<int, 3>>{{3, 4, 5}, {5, 12, 13}, {8, 15, 17}, {0, 1, 1}})
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{{a, b}, {b, a}})
      for (const int sx : {1, -1})
        for (const int sy : {1, -1}) {
          circle.push_back(exact_rational(round_to_double(Rational(sx * x, c))));
          circle.push_back(exact_rational(round_to_double(Rational(sy * y, c))));
        }
  {
    std::vector<Rational> unique;  // the axes' points appear twice
    std::set<std::pair<Rational, Rational>> seen;
    for (std::size_t j = 0; j < circle.size(); j += 2)
      if (seen.insert({circle[j], circle[j + 1]}).second) {
        const bool moved = circle[j] == 1 && circle[j + 1] == 0;
        unique.push_back(moved ? Rational(1025, 1024) : circle[j]);
        unique.push_back(circle[j + 1]);
      }
    circle = unique;
  }
  const CloudWindow power3(Window::power(2, 3), WindowForm::radial);
  const Cloud<Rational> exact = cloud_from<Rational>(2, circle, Rational(5, 2), power3, 2);
  const Cloud<double> dbl = cloud_from<double>(2, circle, Rational(5, 2), power3, 2);
  CloudEvaluator<Rational> ex(exact, 2, true);
  CloudEvaluator<double> ev(dbl, 2, true);
  double worst_near = 0;
  for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 0}, {1, 2}, {-3, 1}, {2, -3}}) {
    const Rational x[2] = {Rational(u, 8), Rational(v, 8)};
    const double xd[2] = {round_to_double(x[0]), round_to_double(x[1])};
    REQUIRE(ex.reinit(x));
    REQUIRE(ev.reinit(xd));
    const auto ref = golden::cloud_point_entries<Rational>(ex, true, nullptr);
    const auto al = golden::cloud_allowances(ev, true);
    const auto got = golden::cloud_point_entries<double>(ev, true, &al);
    REQUIRE(got.size() == ref.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      const Rational err = abs(Rational(exact_rational(got[i].value) - ref[i].value));
      CHECK(err <= exact_rational(got[i].allowance));
      worst_near = std::max(worst_near, to_double(Rational(err / exact_rational(got[i].allowance))));
    }
  }
  MESSAGE("worst forward error / allowance " << worst << ", near the circle " << worst_near);
  CHECK(worst > 1e-3);  // not vacuous: measured 0.015 (seed 17)
}

TEST_CASE("a singular M(x) explained exactly: a line, a conic, a plane, too few particles") {
  auto explain = [](int d, int m, const std::vector<Rational>& pts, const Rational& rho, const std::vector<Rational>& x) {
    const Cloud<Rational> cloud = cloud_from<Rational>(d, pts, rho, radial_power, m);
    return cloud_degeneracy(cloud, x.data());
  };
  using R = Rational;
  // m = 1 in 2D: five particles on y = x.
  const auto line = explain(2, 1, {R(0), R(0), R(1, 4), R(1, 4), R(1, 2), R(1, 2), R(3, 4), R(3, 4), R(1), R(1)}, R(2), {R(1, 3), R(1, 2)});
  CHECK(line.rank == 2);
  CHECK(line.size == 3);
  REQUIRE(line.kernel.size() == 1);
  CHECK(line.kernel[0].equation == "x - y = 0");
  CHECK(line.kernel[0].curve == "line");
  CHECK(line.reason.find("lie on the line x - y = 0") != std::string::npos);
  // m = 2 in 2D: eight rational points of the unit circle.
  const auto circle = explain(2, 2,
                              {R(1), R(0), R(0), R(1), R(-1), R(0), R(0), R(-1), R(3, 5), R(4, 5), R(-4, 5), R(3, 5),
                               R(-3, 5), R(-4, 5), R(4, 5), R(-3, 5)},
                              R(3), {R(1, 7), R(0)});
  CHECK(circle.rank == 5);
  REQUIRE(circle.kernel.size() == 1);
  CHECK(circle.kernel[0].equation == "x^2 + y^2 - 1 = 0");
  CHECK(circle.kernel[0].curve == "conic");
  // m = 1 in 3D: the plane z = 1/2.
  const auto plane = explain(3, 1, {R(0), R(0), R(1, 2), R(1), R(0), R(1, 2), R(0), R(1), R(1, 2), R(1), R(1), R(1, 2)}, R(3),
                             {R(1, 2), R(1, 2), R(1, 2)});
  CHECK(plane.rank == 3);
  REQUIRE(plane.kernel.size() == 1);
  CHECK(plane.kernel[0].equation == "2 z - 1 = 0");
  CHECK(plane.kernel[0].curve == "plane");
  // Too few: two particles for the three entries of P in 2D, m = 1.
  const auto few = explain(2, 1, {R(0), R(0), R(1), R(0)}, R(3), {R(1, 2), R(1, 2)});
  CHECK(few.active == 2);
  CHECK(few.rank == 2);
  CHECK(few.reason.find("Remark 2.3 (i)") != std::string::npos);
  CHECK(few.kernel[0].equation == "y = 0");
  // Regular: three particles off a line; and a jittered circle (ε = 1/1000) is regular.
  CHECK(explain(2, 1, {R(0), R(0), R(1), R(0), R(0), R(1)}, R(3), {R(1, 3), R(1, 3)}).regular());
  CHECK(explain(2, 2,
                {R(1), R(0), R(0), R(1), R(-1), R(0), R(0), R(-1), R(3, 5), R(4, 5), R(-4, 5), R(3, 5), R(-3, 5),
                 R(-4, 5), R(4, 5) + R(1, 1000), R(-3, 5)},
                R(3), {R(1, 7), R(0)})
            .regular());
}

TEST_CASE("the lattice at the minimum neighbour count, read from its scene: regular cells, singular edges and particles") {
  const CloudSpec spec = read_cloud_scene("data/scenes/cloud/lattice_2d_m1_wendland.toml");
  CHECK(spec.d == 2);
  CHECK(spec.size() == 25);
  REQUIRE(spec.points.size() == 18);  // two points, then the 4 × 4 grid of cell centres
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  for (std::size_t p = 2; p < 18; ++p) {
    const auto why = cloud_degeneracy(cloud, spec.points[p].x.data());
    CHECK(why.active == 4);
    CHECK(why.regular());
  }
  // (1/4, 1/8): the edge's two ends, on the line x = 1/4.
  const auto edge = cloud_degeneracy(cloud, spec.points[0].x.data());
  CHECK(edge.active == 2);
  CHECK(edge.rank == 2);
  REQUIRE(edge.kernel.size() == 1);
  CHECK(edge.kernel[0].equation == "4 x - 1 = 0");
  // (1/2, 1/2): a particle; its four neighbours sit on the support's edge, where w = 0.
  const auto at_particle = cloud_degeneracy(cloud, spec.points[1].x.data());
  CHECK(at_particle.active == 1);
  CHECK(at_particle.rank == 1);
  REQUIRE(at_particle.kernel.size() == 2);
  CHECK(at_particle.kernel[0].equation == "2 x - 1 = 0");
  CHECK(at_particle.kernel[1].equation == "2 y - 1 = 0");
  // The evaluator refuses the same points in double and long double (the
  // radial Wendland window is not rational: no exact engine here).
  const Cloud<double> dbl = instantiate_cloud<double>(spec);
  const Cloud<long double> ext = instantiate_cloud<long double>(spec);
  CloudEvaluator<double> point(dbl, 0);
  CloudEvaluator<long double> wide(ext, 0);
  for (std::size_t p = 0; p < 18; ++p) {
    const double x[] = {round_to_double(spec.points[p].x[0]), round_to_double(spec.points[p].x[1])};
    const long double xl[] = {x[0], x[1]};
    CHECK(point.reinit(x) == (p >= 2));
    CHECK(wide.reinit(xl) == (p >= 2));
  }
}

TEST_CASE("a CSV cloud in 3D: the reader and the tensor-product window's support") {
  const CloudSpec spec = read_cloud_scene("data/scenes/cloud/scattered_3d_m2_tensor.toml");
  CHECK(spec.d == 3);
  CHECK(spec.size() == 60);
  CHECK(spec.particles[0] == Rational(3, 256));
  CHECK(spec.points[2].x[0] == Rational(3, 10));  // "0.3" read exactly
  const Cloud<Rational> cloud = instantiate_cloud<Rational>(spec);
  // The box support: max |x_i − x_j,i| ≤ ρ, not the ball.
  const auto near = cloud_neighbours(cloud, CloudSearch::of(cloud), spec.points[0].x.data());
  int box = 0;
  for (int j = 0; j < cloud.size(); ++j) {
    bool inside = true;
    for (int i = 0; i < 3; ++i) inside = inside && abs(spec.points[0].x[static_cast<std::size_t>(i)] - cloud.point(j)[i]) <= spec.rho;
    box += inside;
  }
  CHECK(static_cast<int>(near.size()) == box);
  CHECK(box == cloud.size());  // ρ = 1/2 from the centre holds the whole unit cube
}

TEST_CASE("the circle: exactly singular (the conic found), refused in double where rounding hides it; off by 1/1000 it is regular") {
  const CloudSpec spec = read_cloud_scene("data/scenes/cloud/circle_2d_m2_power.toml");
  const CloudSpec jitter = read_cloud_scene("data/scenes/cloud/circle_2d_m2_power_jitter.toml");
  REQUIRE(spec.size() == 28);
  const Cloud<Rational> exact = instantiate_cloud<Rational>(spec), exact_jitter = instantiate_cloud<Rational>(jitter);
  const Cloud<double> dbl = instantiate_cloud<double>(spec);
  CloudEvaluator<double> point(dbl, 2);
  CloudEvaluator<Rational> off(exact_jitter, 0);
  for (const auto& pt : spec.points) {
    const auto why = cloud_degeneracy(exact, pt.x.data());
    CHECK(why.rank == 5);
    REQUIRE(why.kernel.size() == 1);
    CHECK(why.kernel[0].equation == "x^2 + y^2 - 1 = 0");
    // In double the particles are rounded off the circle (3/5, 5/13, … are not
    // binary): M(x) has no zero pivot, but its rcond is below L ε.
    const double x[] = {round_to_double(pt.x[0]), round_to_double(pt.x[1])};
    CHECK_FALSE(point.reinit(x));
    CHECK(point.gram_solver().info() == Eigen::Success);
    CHECK(cloud_degeneracy(exact_jitter, pt.x.data()).regular());
    CHECK(off.reinit(pt.x.data()));
    CHECK(off.consistency_residual(0) == 0);
  }
}

TEST_CASE("enrich run on clouds: pass where evaluated, n/a (never pass) where every point is singular") {
  const SceneReport circle = run_cloud(read_cloud_scene("data/scenes/cloud/circle_2d_m2_power.toml"), {});
  REQUIRE(circle.results.size() == 2);  // consistency in double and exact
  for (const auto& r : circle.results) {
    CHECK(r.status == CheckStatus::not_applicable);
    CHECK(r.points == 0);
  }
  const SceneReport lattice = run_cloud(read_cloud_scene("data/scenes/cloud/lattice_2d_m1_wendland.toml"), {});
  REQUIRE(lattice.results.size() == 4);  // consistency and diffuse-consistency, double and MPFR
  for (const auto& r : lattice.results) {
    CHECK(r.status == CheckStatus::pass);
    CHECK(r.points == 16);
    CHECK(r.details["singular_points"] == 2);
  }
  CHECK(lattice.results[0].engine == "double");
  CHECK(*lattice.results[0].allowance_ratio < 0.01);  // measured 0.0023
  const SceneReport jitter = run_cloud(read_cloud_scene("data/scenes/cloud/circle_2d_m2_power_jitter.toml"), {});
  CHECK(jitter.results[0].status == CheckStatus::pass);
  // κ∞ ≈ 2·10⁹ at its worst point: double's N_j are 10¹⁰ ε off, and (2.5) still holds.
  CHECK(*jitter.results[0].forward_error_eps > 1e9);
  CHECK(jitter.results[1].residual == 0);
}

// The hard clouds whose outcomes are known point by point (generate.py): the
// 3D lattice at the minimum neighbour count, a boundary, a graded cloud (one ρ
// cannot serve it), and clusters shrinking to points.
TEST_CASE("hard clouds with known outcomes: the 3D lattice at its minimum neighbour count, a boundary, a graded cloud, clusters") {
  struct Expect {
    int rank;             // the exact rank of M(x); C(m + d, d) when regular
    const char* reason;   // a part of the reason ("" when regular)
  };
  const std::vector<std::pair<std::string, std::vector<Expect>>> cases{
      {"lattice_3d_m1_min", {{4, ""}, {3, "the plane z = 0"}, {2, "only 2 particles"}, {1, "only 1 particle"}}},
      {"boundary_2d_m2", {{6, ""}, {5, "the conic 4 y^2 - y = 0"}, {4, "only 4 particles"}}},
      {"graded_2d_m2", {{6, ""}, {6, ""}, {4, "only 4 particles"}}}};
  for (const auto& c : cases) {
    const std::string& name = c.first;
    CAPTURE(name);
    const CloudSpec spec = read_cloud_scene("data/scenes/cloud/hard/" + name + ".toml");
    const auto a = audit::audit_cloud(spec);
    CHECK(audit::to_json(audit::audit_cloud(spec, 3)) == audit::to_json(a));  // the threads change nothing
    REQUIRE(a.points.size() == c.second.size());
    CHECK(a.silently_evaluated == 0);
    CHECK(a.goal_met());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      CAPTURE(i);
      const auto& p = a.points[i];
      CHECK(p.exact.rank == c.second[i].rank);
      if (p.exact.regular()) {
        CHECK(std::string(c.second[i].reason).empty());
        CHECK_FALSE(p.double_singular);
      } else {
        CHECK(p.exact.reason.find(c.second[i].reason) != std::string::npos);
        CHECK(p.double_singular);
      }
    }
  }
  // Three clusters of three, legs eps = 10^-k: regular, and κ∞ grows as they shrink.
  std::vector<double> last;
  for (int k = 1; k <= 4; ++k) {
    CAPTURE(k);
    const auto a = audit::audit_cloud(read_cloud_scene("data/scenes/cloud/hard/clustered_2d_m2_eps" + std::to_string(k) + ".toml"));
    std::vector<double> kappa;
    for (const auto& p : a.points) {
      CHECK(p.exact.regular());
      REQUIRE(p.kappa_inf);
      kappa.push_back(*p.kappa_inf);
    }
    for (std::size_t i = 0; i < last.size(); ++i) CHECK(kappa[i] > 10 * last[i]);
    last = kappa;
  }
}

TEST_CASE("the hard clouds of data/scenes/cloud/hard: singular exactly at eps = 0 with the curve named, regular and ever worse conditioned as eps falls, never evaluated by double where singular") {
  const std::vector<std::pair<std::string, std::string>> patterns{
      {"line_2d_m1", "x - y = 0"}, {"ellipse_2d_m2", "x^2 + 16 y^2 - 4 = 0"}, {"plane_3d_m1", "2 z - 1 = 0"}};
  for (const auto& pattern : patterns) {
    const std::string& name = pattern.first;  // not a structured binding: doctest's CAPTURE is a lambda
    const std::string& curve = pattern.second;
    CAPTURE(name);
    std::vector<double> last_kappa;
    for (int k = 0; k <= 6; ++k) {
      CAPTURE(k);
      const auto a = audit::audit_cloud(read_cloud_scene("data/scenes/cloud/hard/" + name + "_eps" + std::to_string(k) + ".toml"));
      REQUIRE(a.points.size() == 2);
      CHECK(a.silently_evaluated == 0);
      CHECK(a.inconsistent == 0);
      CHECK(a.goal_met());
      std::vector<double> kappa;
      for (const auto& p : a.points) {
        if (k == 0) {
          CHECK(p.exact.rank == p.exact.size - 1);
          REQUIRE(!p.exact.kernel.empty());
          CHECK(p.exact.kernel[0].equation == curve);
          CHECK(p.double_singular);
        } else {
          CHECK(p.exact.regular());
          REQUIRE(p.kappa_inf);
          kappa.push_back(*p.kappa_inf);
        }
      }
      // κ∞ grows by more than 10 each time eps falls tenfold (like eps^-1 or eps^-2).
      if (k >= 2)
        for (std::size_t i = 0; i < kappa.size(); ++i) CHECK(kappa[i] > 10 * last_kappa[i]);
      last_kappa = kappa;
    }
  }
}
