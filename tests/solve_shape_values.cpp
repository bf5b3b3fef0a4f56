// The Galerkin solve's shape values (lib/solve/shape_values.hpp, the batch
// call of lib/core/ over runs of quadrature points) against the foundation's
// evaluate(): the same N_i^h, N_j^ρ and first derivatives at every quadrature
// point the assembly visits.
//
// In rationals they are equal. In double the two solve M α = T with different
// factorisations (unpivoted LDLᵀ against LU with partial pivoting) and sum
// in different orders. T is itself a cancellation (T_bound ≫ |T|), so the
// perturbation of α is of size ε κ₂(M) ‖M⁻¹‖ ‖T_bound‖, and of α′ one more
// solve with M′ on top:
//   A₀ = ‖M⁻¹‖ ‖T_bound⁽⁰⁾‖,  A₁ = ‖M⁻¹‖ (‖T_bound⁽¹⁾‖ + ‖M′‖ A₀) + A₀/ρ,
// and |solve − evaluate| ≤ 64 ε κ₂(M) (N_bound + A_k) for N_j^ρ⁽ᵏ⁾ (|Pφ| and
// |(Pφ)′| are O(1) on |z| ≤ 1; 64 covers the O(m²) operations of each path).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/evaluator.hpp"
#include "solve/assembly.hpp"
#include "solve/enriched_space.hpp"
#include "solve/solve_spec.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <limits>

using namespace enrich;
using namespace enrich::solve;

namespace {

struct Visited {
  int points = 0, enriched_points = 0, particle_values = 0;
};

/// Every quadrature point of the scene's level-1 space (3 points per cell):
/// `check(e, x, sv)` compares the solve's values there with evaluate().
template <class S, class Check>
Visited visit(const std::string& scene_file, Check&& check) {
  const SolveSpec spec = read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/" + scene_file);
  const SceneSpec level = refine(spec.scene, 1);
  const Problem<S> pb = instantiate<S>(level);
  const EnrichedSpace space = build_space(level, enriched_elements(spec, level));
  Visited v;
  ShapeEvaluator<S> one(pb);
  ShapeValues<S> single;
  for_each_quadrature_point<S>(pb, space, 3, [&](int e, const S& x, const S&, const ShapeValues<S>& sv) {
    ++v.points;
    // A batch of one point gives the run's values bit for bit.
    one(e, x, space.enriched[e] != 0, single);
    CHECK(single.fe0 == sv.fe0);
    CHECK(single.fe1 == sv.fe1);
    CHECK(single.pa0 == sv.pa0);
    CHECK(single.pa1 == sv.pa1);
    if (space.enriched[e]) {
      ++v.enriched_points;
      v.particle_values += static_cast<int>(sv.pa0.size());
    } else {
      CHECK(sv.pa0.empty());
    }
    check(e, x, sv, space.enriched[e] != 0);
  });
  return v;
}

void compare_double(const std::string& scene_file) {
  const double eps = std::numeric_limits<double>::epsilon();
  const SolveSpec spec = read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/" + scene_file);
  const Problem<double> pb = instantiate<double>(refine(spec.scene, 1));
  const Visited v = visit<double>(scene_file, [&](int e, double x, const ShapeValues<double>& sv, bool enriched) {
    // The core's other form (outer products, dot products, LU): M and (3.24)
    // computed independently of the Hankel form the solve's values come from.
    const auto ev = evaluate(pb, x, 1, "x", EvalOptions{.factorisation = core::Factorisation::lu, .outer_products = true});
    REQUIRE(sv.first_node == ev.fe.first_node);
    REQUIRE(ev.fe.element == e);
    for (int i = 0; i <= pb.p(); ++i) {  // the same lagrange() call: equal
      CHECK(sv.fe0[i] == ev.fe.d(i, 0));
      CHECK(sv.fe1[i] == ev.fe.d(i, 1));
    }
    if (!enriched) return;
    REQUIRE(sv.first_particle == ev.first_particle);
    REQUIRE(static_cast<long>(sv.pa0.size()) == ev.N.rows());
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ev.gram[0]);
    const double smax = svd.singularValues()(0), smin = svd.singularValues().tail(1)(0);
    const double cond = smax / smin, inv = 1.0 / smin;
    const double A0 = inv * ev.T_bound[0].norm();
    const double A1 = inv * (ev.T_bound[1].norm() + ev.gram[1].norm() * A0) + A0 / pb.particles.rho();
    for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
      CHECK(std::abs(sv.pa0[j] - ev.N(j, 0)) <= 64 * eps * cond * (ev.N_bound(j, 0) + A0));
      CHECK(std::abs(sv.pa1[j] - ev.N(j, 1)) <= 64 * eps * cond * (ev.N_bound(j, 1) + A1));
    }
  });
  CHECK(v.enriched_points >= 50);  // not vacuous: 60 on the smallest scene
  CHECK(v.particle_values >= 200);
}

}  // namespace

TEST_CASE("solve shape values = evaluate(): p = 1, m = 2, cubic spline") { compare_double("data/scenes/solve/sin_p1_m2.toml"); }
TEST_CASE("solve shape values = evaluate(): p = 2, m = 3, cubic spline") {
  compare_double("data/scenes/solve/exp_neumann_p2_m3.toml");
}
TEST_CASE("solve shape values = evaluate(): p = 1, m = 2, quartic spline") {
  compare_double("data/scenes/solve/poly_p1_m2_exact_twin.toml");
}
TEST_CASE("solve shape values = evaluate(): local enrichment, plain FE elements get no particle values") {
  compare_double("data/scenes/solve/layer_local_p1_m3.toml");
}

TEST_CASE("solve shape values = evaluate() exactly in rationals") {
  const std::string file = "data/scenes/solve/poly_p1_m2_exact_twin.toml";
  const SolveSpec spec = read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/" + file);
  const Problem<Rational> pb = instantiate<Rational>(refine(spec.scene, 1));
  const Visited v = visit<Rational>(file, [&](int, const Rational& x, const ShapeValues<Rational>& sv, bool enriched) {
    if (!enriched) return;
    const auto ev = evaluate(pb, x, 1, "x");
    REQUIRE(sv.first_particle == ev.first_particle);
    REQUIRE(static_cast<long>(sv.pa0.size()) == ev.N.rows());
    for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
      CHECK(sv.pa0[j] == ev.N(j, 0));
      CHECK(sv.pa1[j] == ev.N(j, 1));
    }
  });
  CHECK(v.enriched_points > 20);
}
