// The diffuse (GMLS) operator coefficients c_j^(k) (EvalOptions::diffuse,
// core/right_hand_side.hpp) against a direct computation written here that
// shares nothing with the core's right-hand side or basis: the weighted
// least-squares fit in the unshifted, unscaled monomials y^a, G b = Vᵀ Φ e_j,
// c_j^(k) = Σ_a b_a (a)_k x^(a−k), in rationals with Eigen's LU. Then the
// properties users rely on: the three bases give the same numbers exactly,
// c^(0) is N_j bit for bit, c^(k) is not d^k N_j/dx^k, the batch call and
// the point evaluator agree bit for bit, and the bad requests are refused.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "scene/scene.hpp"

#include <Eigen/LU>

#include <string>
#include <vector>

using namespace enrich;

namespace {

using MatrixQ = Eigen::Matrix<Rational, Eigen::Dynamic, Eigen::Dynamic>;
using VectorQ = Eigen::Matrix<Rational, Eigen::Dynamic, 1>;

/// c_j^(k) at x for every particle with |x − x_j| ≤ ρ, as (index, value).
std::vector<std::pair<int, Rational>> direct(const SceneSpec& s, const Rational& x, int k) {
  const int m1 = s.m + 1;
  MatrixQ G = MatrixQ::Zero(m1, m1);
  std::vector<int> index;
  std::vector<Rational> phi;
  std::vector<VectorQ> V;
  for (int j = 0; j < static_cast<int>(s.particles.size()); ++j) {
    const Rational& xj = s.particles[static_cast<std::size_t>(j)];
    if (abs(Rational(x - xj)) > s.rho) continue;
    Rational v[1];
    s.window.derivatives(Rational((x - xj) / s.rho), 0, v);
    VectorQ row(m1);
    for (int a = 0; a < m1; ++a) row(a) = a == 0 ? Rational(1) : Rational(row(a - 1) * xj);
    G += v[0] * row * row.transpose();
    index.push_back(j);
    phi.push_back(v[0]);
    V.push_back(row);
  }
  const Eigen::FullPivLU<MatrixQ> lu(G);
  REQUIRE(lu.isInvertible());
  VectorQ d = VectorQ::Zero(m1);  // d^k/dy^k y^a at y = x
  for (int a = k; a < m1; ++a) {
    Rational f(1);
    for (int t = a - k + 1; t <= a; ++t) f *= t;
    for (int t = 0; t < a - k; ++t) f *= x;
    d(a) = f;
  }
  const VectorQ g = lu.solve(d);  // c_j = φ_j V_jᵀ G⁻¹ d (G is symmetric)
  std::vector<std::pair<int, Rational>> out;
  for (std::size_t i = 0; i < index.size(); ++i) out.emplace_back(index[i], Rational(phi[i] * V[i].dot(g)));
  return out;
}

std::string scene_text(const std::string& window_lines, int m, const std::string& rho) {
  return "[mesh]\ndomain = [0, 1]\nelements = 2\n"
         "[particles]\nspacing = \"1/8\"\ndilation = \"" + rho + "\"\n" + window_lines +
         "\n[enrichment]\nmode = \"mls\"\nconsistency = " + std::to_string(m) + "\n[sample]\npoints = [\"0\"]\n";
}

struct Case {
  const char* name;
  std::string window;
  int m;
  const char* rho;
};

std::vector<Case> cases() {
  return {{"cubic spline, m = 2", "window = \"cubic-spline\"", 2, "3/8"},
          {"Wendland C4, m = 3", "window = \"wendland-c4\"", 3, "1/2"},
          {"power (1 − r)², open, m = 2", "window = \"power\"\n[window]\nexponents = [1, 2]\nsupport = \"open\"", 2, "3/8"},
          {"a step at r = 1/2, m = 1",
           "window = \"piecewise\"\n[window]\nends = [\"1/2\", 1]\npieces = [[2], [1]]", 1, "5/16"}};
}

/// The points: every x_j ± ρ/2 and x_j ± ρ of these scenes lie on the 1/64 or 1/32 grid.
std::vector<Rational> points() {
  std::vector<Rational> xs;
  for (int i = 0; i <= 64; ++i) xs.emplace_back(i, 64);
  return xs;
}

template <class S>
long check_case(const Case& c, Basis basis, double tolerance) {
  CAPTURE(c.name);
  const SceneSpec scene = parse_scene(scene_text(c.window, c.m, c.rho), "diffuse");
  const Problem<S> pb = instantiate<S>(scene);
  long compared = 0;
  for (int k = 0; k <= c.m; ++k) {
    CAPTURE(k);
    EvalOptions options;
    options.diffuse = k;
    options.basis = basis;
    Evaluator<S> ev(pb, 0, core::update_alpha, options);
    for (const auto& x : points()) {
      CAPTURE(x);
      const auto& got = ev.reinit(ScalarTraits<S>::from_rational(x), rational_string(x));
      for (const auto& [j, want] : direct(scene, x, k)) {
        const int i = j - got.first_particle;
        REQUIRE(i >= 0);
        REQUIRE(i < got.N.rows());
        const Rational value = ScalarTraits<S>::to_rational(got.N(i, 0));
        if constexpr (is_exact_v<S>)
          CHECK(value == want);
        else
          CHECK(to_double(Rational(abs(Rational(value - want)))) <= tolerance * (1 + to_double(Rational(abs(want)))));
        ++compared;
      }
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("diffuse coefficients: exact, in every basis, equal to the direct least-squares fit in y^a") {
  for (const auto& c : cases())
    for (Basis b : {Basis::scaled, Basis::global, Basis::legendre}) {
      CAPTURE(static_cast<int>(b));
      CHECK(check_case<Rational>(c, b, 0) > 400);
    }
}

// m ≤ 3 with κ∞(M) below 10⁴ on these scenes; c^(k) carries 1/ρ^k ≤ 2^k·…,
// so 10⁻¹⁰ (5·10⁵ ε) is round-off, far below the O(1) effect of a wrong
// sign, a wrong factorial or a wrong power of ρ.
TEST_CASE("diffuse coefficients: double and MPFR agree with the direct least-squares fit") {
  for (const auto& c : cases()) check_case<double>(c, Basis::scaled, 1e-10);
  const MpfrPrecisionScope scope(128);
  for (const auto& c : cases()) check_case<Mpfr>(c, Basis::scaled, 1e-28);
}

TEST_CASE("diffuse coefficients: c^(0) is N_j bit for bit; c^(1) is not dN_j/dx; the batch equals the point evaluator") {
  const SceneSpec scene = parse_scene(scene_text("window = \"cubic-spline\"", 2, "3/8"), "diffuse");
  const Problem<double> pb = instantiate<double>(scene);
  const Problem<Rational> pq = instantiate<Rational>(scene);
  EvalOptions zero, one;
  zero.diffuse = 0;
  one.diffuse = 1;
  Evaluator<double> c0(pb, 0, core::update_alpha, zero), shapes(pb, 1, core::update_alpha);
  Evaluator<Rational> c1(pq, 0, core::update_alpha, one), true_derivative(pq, 1, core::update_alpha);
  long differ = 0;
  std::vector<double> xs;
  for (const auto& x : points()) {
    xs.push_back(to_double(x));
    const auto& a = c0.reinit(xs.back(), "x");
    const auto& b = shapes.reinit(xs.back(), "x");
    REQUIRE(a.N.rows() == b.N.rows());
    for (int j = 0; j < a.N.rows(); ++j) CHECK(a.N(j, 0) == b.N(j, 0));
    const auto& d = c1.reinit(x, "x");
    const auto& t = true_derivative.reinit(x, "x");
    for (int j = 0; j < d.N.rows(); ++j) differ += d.N(j, 0) != t.N(j, 1);
  }
  CHECK(differ > 100);  // they differ by the derivatives of M and φ

  // The batch call with the same options gives the point evaluator's values bit for bit.
  core::BatchOf<double> out;
  core::BatchEvaluatorOf<double>(pb, 0, core::BatchOptions(core::update_alpha, one), core::PrecisionPolicy::plain())
      .evaluate(xs, out, 1);
  Evaluator<double> point(pb, 0, core::update_alpha, one, core::PrecisionPolicy::plain());
  for (std::size_t q = 0; q < xs.size(); ++q) {
    const auto& e = point.reinit(xs[q], "x");
    REQUIRE(out.count[q] == e.N.rows());
    for (int j = 0; j < out.count[q]; ++j) CHECK(out.shape(q, j, 0) == e.N(j, 0));
  }
}

TEST_CASE("diffuse coefficients: an enriched problem, K > 0 and an order above m are refused naming the field") {
  const SceneSpec mls = parse_scene(scene_text("window = \"cubic-spline\"", 2, "3/8"), "diffuse");
  const Problem<double> pb = instantiate<double>(mls);
  auto field_of = [](auto&& make) -> std::string {
    try {
      make();
    } catch (const BadInput& e) {
      return e.field;
    }
    return "(accepted)";
  };
  EvalOptions three, one;
  three.diffuse = 3;
  one.diffuse = 1;
  CHECK(field_of([&] { Evaluator<double>(pb, 0, core::update_alpha, three); }) == "diffuse");
  CHECK(field_of([&] { Evaluator<double>(pb, 1, core::update_alpha, one); }) == "derivatives");
  const SceneSpec enriched = parse_scene(
      "[mesh]\ndomain = [0, 1]\nelements = 2\norder = 1\n[particles]\nspacing = \"1/8\"\ndilation = \"3/8\"\nwindow = \"cubic-spline\"\n"
      "[enrichment]\nconsistency = 2\n[sample]\npoints = [\"0\"]\n",
      "enriched");
  const Problem<double> pe = instantiate<double>(enriched);
  CHECK(field_of([&] { Evaluator<double>(pe, 0, core::update_alpha, one); }) == "diffuse");
  CHECK(field_of([&] { core::BatchEvaluatorOf<double>(pe, 0, core::BatchOptions(core::update_alpha, one)); }) ==
        "diffuse");
}
