// Every window family through the evaluation core (the batch kernel: the
// exact engine's integer moments, the float branch-free path, the generic
// Horner tables) against a direct MLS computation written here: M, α and
// N_j = φ_j p(z_j)ᵀ M⁻¹ p(0) and their first derivatives by the product
// rule, in rationals with Eigen's LU (direct_mls.hpp), from Window::derivatives (which
// test_window holds against tests/reference/window_values.txt). Points sit on
// the joins and edges of the windows (x_j ± ρ/2, x_j ± ρ), where a wrong piece
// or a wrong edge is seen.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/batch_evaluator.hpp"
#include "direct_mls.hpp"
#include "scene/scene.hpp"


#include <string>
#include <vector>

using namespace enrich;

namespace {

std::string scene_with(const std::string& window_lines) {
  return "[mesh]\ndomain = [0, 1]\nelements = 2\n"
         "[particles]\nspacing = \"1/8\"\ndilation = \"3/8\"\n" + window_lines +
         "\n[enrichment]\nmode = \"mls\"\nconsistency = 2\n"
         "[sample]\npoints = [\"0\"]\n";
}

struct Case {
  const char* name;
  std::string window;  // [particles] window = … and its [window] table
  int K;
};

std::vector<Case> cases() {
  return {{"wendland-c2", "window = \"wendland-c2\"", 1},
          {"wendland-c4", "window = \"wendland-c4\"", 1},
          {"wendland-c6", "window = \"wendland-c6\"", 1},
          {"power (1 − r²)³", "window = \"power\"\n[window]\nexponents = [2, 3]", 1},
          {"power (1 − r)², one-sided", "window = \"power\"\n[window]\nexponents = [1, 2]\none_sided = true", 1},
          {"a step at r = 1/2, open support",
           "window = \"piecewise\"\n[window]\nends = [\"1/2\", 1]\npieces = [[2], [1]]\nsupport = \"open\"", 0},
          {"a step at r = 1/2, closed support", "window = \"piecewise\"\n[window]\nends = [\"1/2\", 1]\npieces = [[2], [1]]", 0},
          {"cubic spline", "window = \"cubic-spline\"", 1}};
}

template <class S>
void check_against_direct(const Case& c, double tolerance) {
  CAPTURE(c.name);
  const SceneSpec scene = parse_scene(scene_with(c.window), "window-kernel");
  const Problem<S> pb = instantiate<S>(scene);
  std::vector<Rational> xq;
  for (int i = 0; i <= 64; ++i) xq.emplace_back(i, 64);  // every x_j ± ρ/2 = x_j ± 3/16 and x_j ± ρ among them
  std::vector<S> xs;
  for (const auto& x : xq) xs.push_back(ScalarTraits<S>::from_rational(x));
  core::BatchOf<S> out;
  core::BatchEvaluatorOf<S>(pb, c.K).evaluate(xs, out, 1);
  long compared = 0;
  for (std::size_t q = 0; q < xs.size(); ++q) {
    CAPTURE(xq[q]);
    const auto d = test::direct_mls(scene.window, scene.particles,
                                    std::vector<Rational>(scene.particles.size(), scene.rho), scene.rho, scene.m,
                                    xq[q], c.K);
    REQUIRE_FALSE(out.singular[q]);
    for (std::size_t i = 0; i < d.index.size(); ++i) {
      const int j = d.index[i] - out.first[q];
      REQUIRE(j >= 0);
      REQUIRE(j < out.count[q]);
      for (int k = 0; k <= c.K; ++k) {
        const Rational expected = k == 0 ? d.N[i] : d.dN[i];
        const Rational got = ScalarTraits<S>::to_rational(out.shape(q, j, k));
        if constexpr (is_exact_v<S>) {
          CHECK(got == expected);
        } else {
          CHECK(to_double(Rational(abs(Rational(got - expected)))) <= tolerance * (1 + to_double(Rational(abs(expected)))));
        }
        ++compared;
      }
    }
  }
  CHECK(compared > 300);
}

}  // namespace

TEST_CASE("every window family: the exact kernel equals the direct rational MLS value for value") {
  for (const auto& c : cases()) check_against_direct<Rational>(c, 0);
}

// The float engines' agreement is the round-off of an m = 2 solve with
// κ∞(M) below 10³ here: 10⁻¹¹ is 4·10⁴ ε, far below the O(1) jump of the
// step window at its join, which a wrong piece would show.
TEST_CASE("every window family: double and MPFR kernels agree with the direct rational MLS") {
  for (const auto& c : cases()) check_against_direct<double>(c, 1e-11);
  const MpfrPrecisionScope scope(128);
  for (const auto& c : cases()) check_against_direct<Mpfr>(c, 1e-30);
}
