// A per-target support (scene fields `target_factor`, `target_neighbour`):
// at each x the one dilation ε(x) = c · d_k(x). Its values and diffuse
// coefficients against the direct MLS of direct_mls.hpp with ρ = ε(x) taken
// from a brute-force sort of the distances (exact in rationals, double and
// MPFR within round-off), ε(x) itself against the sort at every point and
// every tie, and the refusals (enriched mode, c ≤ 1, k ≤ m, K > 0, the batch
// sweeps).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "direct_mls.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <string>
#include <vector>

using namespace enrich;

namespace {

const char* positions = R"(["0", "1/16", "3/16", "5/16", "3/8", "1/2", "5/8", "3/4", "13/16", "15/16", "1"])";

std::string scene_text(const std::string& support_lines, const std::string& window, int m,
                       const std::string& extra = "", const std::string& mode = "mls") {
  return std::string("[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n[particles]\npositions = ") + positions + "\n" +
         support_lines + "\nwindow = \"" + window + "\"\n[enrichment]\nmode = \"" + mode +
         "\"\nconsistency = " + std::to_string(m) + "\n[sample]\npoints = [\"0\"]\n" + extra;
}

/// c times the k-th smallest |x − x_j|, by sorting.
Rational brute_support(const SceneSpec& s, const Rational& x) {
  std::vector<Rational> d;
  for (const auto& xj : s.particles) d.push_back(abs(Rational(x - xj)));
  std::sort(d.begin(), d.end());
  return s.target_factor * d[static_cast<std::size_t>(s.target_neighbour - 1)];
}

/// Every midpoint of two particles (where the k-th nearest changes) and the 1/64 grid.
std::vector<Rational> points(const SceneSpec& s) {
  std::vector<Rational> xs;
  for (int i = 0; i <= 64; ++i) xs.emplace_back(i, 64);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t j = i + 1; j < s.particles.size(); ++j) xs.push_back((s.particles[i] + s.particles[j]) / 2);
  return xs;
}

template <class S>
long against_direct(const SceneSpec& scene, double tolerance) {
  const Problem<S> pb = instantiate<S>(scene);
  REQUIRE(pb.particles.per_target());
  Evaluator<S> ev(pb, 0, core::update_alpha);
  long compared = 0;
  for (const auto& x : points(scene)) {
    CAPTURE(x);
    const S xs = ScalarTraits<S>::from_rational(x);
    const Rational eps = brute_support(scene, x);
    if constexpr (is_exact_v<S>) CHECK(pb.particles.support_at(xs) == eps);
    const auto& got = ev.reinit(xs, rational_string(x));
    const auto d = test::direct_mls(scene.window, scene.particles, std::vector<Rational>(scene.particles.size(), eps),
                                    eps, scene.m, x, 0);
    REQUIRE(static_cast<long>(d.index.size()) == got.N.rows());
    for (std::size_t i = 0; i < d.index.size(); ++i) {
      REQUIRE(got.first_particle + static_cast<int>(i) == d.index[i]);
      const Rational value = ScalarTraits<S>::to_rational(got.N(static_cast<int>(i), 0));
      if constexpr (is_exact_v<S>)
        CHECK(value == d.N[i]);
      else
        CHECK(to_double(Rational(abs(Rational(value - d.N[i])))) <= tolerance * (1 + to_double(Rational(abs(d.N[i])))));
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("per-target support: ε(x) and the values equal the direct MLS with ρ = ε(x), exact, double and MPFR") {
  for (const char* window : {"wendland-c2", "cubic-spline"}) {
    CAPTURE(window);
    const SceneSpec scene = parse_scene(scene_text("target_factor = \"5/4\"\ntarget_neighbour = 4", window, 2), "target");
    CHECK(against_direct<Rational>(scene, 0) > 500);
    // κ∞(M) stays below 10⁴ (k = 4 nearest inside 5/4 of their distance):
    // 10⁻¹¹ is 5·10⁴ ε, far below a support off by one neighbour.
    against_direct<double>(scene, 1e-11);
    const MpfrPrecisionScope scope(128);
    against_direct<Mpfr>(scene, 1e-30);
  }
}

TEST_CASE("per-target support: the diffuse coefficients are those of the one-ρ problem at ε(x)") {
  const SceneSpec scene = parse_scene(scene_text("target_factor = \"3/2\"\ntarget_neighbour = 5", "cubic-spline", 2), "target");
  const Problem<Rational> pb = instantiate<Rational>(scene);
  for (int k = 0; k <= 2; ++k) {
    EvalOptions options;
    options.diffuse = k;
    Evaluator<Rational> target(pb, 0, core::update_alpha, options);
    for (const auto& x : points(scene)) {
      SceneSpec one = scene;
      one.target_factor = 0;
      one.target_neighbour = 0;
      one.rho = brute_support(scene, x);
      const auto want = evaluate(instantiate<Rational>(one), x, 0, "x", options);
      const auto& got = target.reinit(x, "x");
      REQUIRE(got.N.rows() == want.N.rows());
      CHECK(got.N == want.N);
    }
  }
}

TEST_CASE("per-target support: bad fields and the commands that sweep with one support are refused") {
  auto field_of = [](const std::string& text) -> std::string {
    try {
      const SceneSpec s = parse_scene(text, "bad");
      const Problem<double> pb = instantiate<double>(s);
      core::BatchEvaluatorOf<double> batch(pb, 0);
    } catch (const BadInput& e) {
      return e.field;
    }
    return "(accepted)";
  };
  const std::string ok = "target_factor = \"5/4\"\ntarget_neighbour = 4";
  CHECK(field_of(scene_text(ok, "wendland-c2", 2)) == "particles.target_factor");  // the batch sweep
  CHECK(field_of(scene_text(ok, "wendland-c2", 2, "", "enriched")) == "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = 1\ntarget_neighbour = 4", "wendland-c2", 2)) == "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = 2\ntarget_neighbour = 2", "wendland-c2", 2)) == "bad: particles.target_neighbour");
  CHECK(field_of(scene_text("target_factor = 2", "wendland-c2", 2)) == "bad: particles.target_neighbour");
  CHECK(field_of(scene_text(ok + "\ndilation = \"1/4\"", "wendland-c2", 2)) == "bad: particles");
  CHECK(field_of(scene_text(ok, "wendland-c2", 2, "derivatives = 1\n")) == "bad: sample.derivatives");
}
