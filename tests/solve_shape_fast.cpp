// The double fast path (lib/solve/shape_fast.hpp) against the foundation's
// evaluate(): the same N_i^h, N_j^ρ and first derivatives at many points.
//
// Tolerance: the two paths solve M α = T with different factorisations
// (Cholesky vs LU with partial pivoting) and sum in different orders. T is
// itself a cancellation (T_bound ≫ |T|), so the perturbation of α is of
// size ε κ₂(M) ‖M⁻¹‖ ‖T_bound‖, and of α′ one more solve with M′ on top:
//   A₀ = ‖M⁻¹‖ ‖T_bound⁽⁰⁾‖,  A₁ = ‖M⁻¹‖ (‖T_bound⁽¹⁾‖ + ‖M′‖ A₀) + A₀/ρ,
// and |fast − evaluate| ≤ 64 ε κ₂(M) (N_bound + A_k) for N_j^ρ⁽ᵏ⁾ (|Pφ| and
// |(Pφ)′| are O(1) on |z| ≤ 1; 64 covers the O(m²) operations of each path).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/shape_values.hpp"
#include "solve/solve_spec.hpp"

#include <Eigen/SVD>

#include <random>

using namespace enrich;
using namespace enrich::solve;

namespace {
void compare(const std::string& scene_file) {
  const SolveSpec spec = read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/" + scene_file);
  const Problem<double> pb = instantiate<double>(refine(spec.scene, 1));
  FastShapes fast;
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int first_node = 0, first_particle = 0;
  std::vector<double> fe0, fe1, pa0, pa1;
  const double eps = std::numeric_limits<double>::epsilon();
  int compared = 0;
  for (int e = 0; e < pb.mesh.elements(); ++e)
    for (int k = 0; k < 40; ++k) {
      const double x = pb.mesh.vertices()[e] + u(gen) * pb.mesh.h(e);
      fast.evaluate(pb, e, x, true, first_node, fe0, fe1, first_particle, pa0, pa1);
      const auto ev = evaluate(pb, x, 1, "x");
      REQUIRE(first_node == ev.fe.first_node);
      REQUIRE(first_particle == ev.first_particle);
      REQUIRE(static_cast<long>(pa0.size()) == ev.N.rows());
      for (int i = 0; i <= pb.p(); ++i) {
        CHECK(std::abs(fe0[i] - ev.fe.d(i, 0)) <= 64 * eps * ev.fe.bound(i, 0));
        CHECK(std::abs(fe1[i] - ev.fe.d(i, 1)) <= 64 * eps * ev.fe.bound(i, 1));
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ev.gram[0]);
      const double smax = svd.singularValues()(0), smin = svd.singularValues().tail(1)(0);
      const double cond = smax / smin, inv = 1.0 / smin;
      const double A0 = inv * ev.T_bound[0].norm();
      const double A1 = inv * (ev.T_bound[1].norm() + ev.gram[1].norm() * A0) + A0 / pb.particles.rho();
      for (Eigen::Index j = 0; j < ev.N.rows(); ++j) {
        CHECK(std::abs(pa0[j] - ev.N(j, 0)) <= 64 * eps * cond * (ev.N_bound(j, 0) + A0));
        CHECK(std::abs(pa1[j] - ev.N(j, 1)) <= 64 * eps * cond * (ev.N_bound(j, 1) + A1));
        ++compared;
      }
    }
  CHECK(compared > 500);
}
}  // namespace

TEST_CASE("fast path = evaluate(): p = 1, m = 2, cubic spline") { compare("data/scenes/solve/sin_p1_m2.toml"); }
TEST_CASE("fast path = evaluate(): p = 2, m = 3, cubic spline") { compare("data/scenes/solve/exp_neumann_p2_m3.toml"); }
TEST_CASE("fast path = evaluate(): p = 1, m = 2, quartic spline") {
  compare("data/scenes/solve/poly_p1_m2_exact_twin.toml");
}
