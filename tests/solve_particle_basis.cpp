// The summed particle basis of the solve (lib/solve/enriched_space.hpp):
// Ñ_k = Σ_{j ≥ k} π_k(x_j) N_j^ρ with π_k of degree p vanishing at the p
// particles before k. It spans the same space as the N_j^ρ (so the discrete
// solution is the same function), its vanishing functions are the kernel of
// (2.6), and it keeps the enriched matrix as well conditioned as FE alone,
// where the N_j^ρ lose a factor h^(−2p) per level (smooth combinations
// Σ g(x_j) N_j^ρ are O(h^(p+1))).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/quadrature_choice.hpp"
#include "solve/solve_run.hpp"
#include "solve_scene.hpp"

using namespace enrich;
using namespace enrich::solve;
using nlohmann::json;

TEST_CASE("summed basis: the same discrete solution as the N_j, in MPFR-128") {
  MpfrPrecisionScope scope(128);
  for (const char* name : {"sin_p1_m2.toml", "exp_neumann_p2_m3.toml", "layer_local_p1_m3.toml"}) {
    const SolveSpec spec = test::solve_scene(name);
    for (int l = 0; l < 3; ++l) {
      INFO(name << ", level " << l);
      const SceneSpec level = refine(spec.scene, l);
      EnrichedSpace space = build_space(level, enriched_elements(spec, level));
      const QuadraturePlan rule{8, 1, 12, false};
      const auto plain = galerkin_solve<Mpfr>(spec, level, space, space.structural_drop(), rule);
      space.summed = true;
      const std::vector<int> zero = space.summed_drop();
      CHECK(zero.size() == space.structural_drop().size());
      const auto summed = galerkin_solve<Mpfr>(spec, level, space, zero, rule);
      // Same function: the errors agree to the twin's round-off (measured
      // relative differences ≤ 1e-30), not to double's.
      CHECK(abs(summed.error.l2_sq - plain.error.l2_sq) <= Mpfr(1e-25) * plain.error.l2_sq);
      CHECK(abs(summed.error.h1_sq - plain.error.h1_sq) <= Mpfr(1e-25) * plain.error.h1_sq);
    }
  }
}

TEST_CASE("summed basis: the condition number stays that of FE; the N_j lose h^(-2) per level (p = 1)") {
  SolveSpec spec = test::solve_scene("sin_p1_m2.toml");
  spec.twin.reset();
  const json s = run_solve(spec, SolveRunOptions{6, EngineSpec{}, false});
  spec.summed_basis = false;
  const json p = run_solve(spec, SolveRunOptions{6, EngineSpec{}, false});
  for (int l = 0; l < 6; ++l) {
    INFO("level " << l);
    const auto& S = s["levels"][l];
    const auto& P = p["levels"][l];
    CHECK(S["particle_basis"] == "summed");
    CHECK(P["particle_basis"] == "plain");
    const double ratio_s = S["cond1_estimate"].get<double>() / S["cond1_estimate_fe"].get<double>();
    const double ratio_p = P["cond1_estimate"].get<double>() / P["cond1_estimate_fe"].get<double>();
    CHECK(ratio_s < 5);  // measured 1.0 to 4.1
    if (l > 0) {
      // measured 6.0e2 → 8.6e5 over levels 0..5: at least 3.5× per level
      const double prev = p["levels"][l - 1]["cond1_estimate"].get<double>() / p["levels"][l - 1]["cond1_estimate_fe"].get<double>();
      CHECK(ratio_p > 3.5 * prev);
    }
    // The same function: errors agree to double's round-off.
    CHECK(S["error_l2"].get<double>() == doctest::Approx(P["error_l2"].get<double>()).epsilon(1e-6));
  }
}

TEST_CASE("summed basis: Ñ_k vanishes where I_x starts at or after k − p, exactly (the zeros fill() sets)") {
  // In rationals, from the plain N_j at points of every enriched element:
  // Σ_{j ∈ I_x} π_k(x_j) N_j(x) = 0 for every k with first(I_x) ≥ k − p,
  // k − p ≥ 1, by (2.6).
  const SolveSpec spec = test::solve_scene("exp_neumann_p2_m3.toml");
  const SceneSpec level = refine(spec.scene, 1);
  const EnrichedSpace space = build_space(level, enriched_elements(spec, level));
  const Problem<Rational> pb = instantiate<Rational>(level);
  ShapeEvaluator<Rational> shapes(pb);
  ShapeValues<Rational> sv;
  const int p = space.order;
  int checked = 0;
  for (int e = 0; e < space.elements; ++e)
    for (int i = 1; i < 4; ++i) {
      const Rational x = level.vertices[e] + (level.vertices[e + 1] - level.vertices[e]) * Rational(i, 4);
      shapes(e, x, true, sv);
      const int f = sv.first_particle, n = static_cast<int>(sv.pa0.size());
      for (int k = std::max(f, p + 1); k <= f + p && k < f + n; ++k) {
        Rational s0 = 0, s1 = 0;
        for (int u = 0; u < n; ++u) {
          Rational w = 1;
          for (int q = 1; q <= p; ++q)
            w *= (pb.particles.position(f + u) - pb.particles.position(k - q)) /
                 (pb.particles.position(k) - pb.particles.position(k - q));
          s0 += w * sv.pa0[u];
          s1 += w * sv.pa1[u];
        }
        CHECK(s0 == 0);
        CHECK(s1 == 0);
        ++checked;
      }
    }
  CHECK(checked > 50);
}
