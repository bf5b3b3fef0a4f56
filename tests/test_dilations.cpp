// Per-particle dilations ρ_j (scene fields `dilations`, `dilation_factor` with
// `dilation_neighbour`): the core against a direct MLS computation
// (direct_mls.hpp), M = Σ_j φ((x − x_j)/ρ_j) p pᵀ and N_j, N_j′ by the
// product rule in rationals; the same values as
// the one-ρ path when every ρ_j = ρ (bit for bit in double, exactly in
// rationals, where the two take different phases); the reader's exact
// regularity and the rule against brute force; and the refusals.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "direct_mls.hpp"
#include "scene/gram_regularity.hpp"
#include "scene/scene.hpp"

#include <string>
#include <vector>

using namespace enrich;

namespace {

const char* positions = R"(["0", "1/16", "3/16", "5/16", "3/8", "1/2", "5/8", "3/4", "13/16", "15/16", "1"])";
const char* dilations = R"(["5/16", "1/4", "5/16", "3/8", "1/4", "5/16", "3/8", "1/4", "5/16", "1/4", "5/16"])";

std::string scene_text(const std::string& dilation_lines, const std::string& window, int m) {
  return std::string("[mesh]\ndomain = [0, 1]\nelements = 4\n[particles]\npositions = ") + positions + "\n" +
         dilation_lines + "\nwindow = \"" + window + "\"\n[enrichment]\nmode = \"mls\"\nconsistency = " +
         std::to_string(m) + "\n[sample]\npoints = [\"0\"]\n";
}

/// Every support end x_j ± ρ_j and window break x_j ± ρ_j/2 lies on the 1/64 grid here.
std::vector<Rational> points() {
  std::vector<Rational> xs;
  for (int i = 0; i <= 64; ++i) xs.emplace_back(i, 64);
  return xs;
}

template <class S>
long against_direct(const SceneSpec& scene, double tolerance) {
  const Problem<S> pb = instantiate<S>(scene);
  REQUIRE(pb.particles.per_particle());
  Evaluator<S> ev(pb, 1, core::update_alpha, {}, core::PrecisionPolicy::plain());
  long compared = 0;
  for (const auto& x : points()) {
    CAPTURE(x);
    const auto& got = ev.reinit(ScalarTraits<S>::from_rational(x), rational_string(x));
    const auto d = test::direct_mls(scene.window, scene.particles, scene.dilations, scene.rho, scene.m, x, 1);
    for (int i = 0; i < got.N.rows(); ++i) {  // a particle outside its own support has N_j = 0 exactly
      const int j = got.first_particle + i;
      const auto it = std::find(d.index.begin(), d.index.end(), j);
      for (int k = 0; k <= 1; ++k) {
        const Rational want = it == d.index.end() ? Rational(0) : (k == 0 ? d.N : d.dN)[static_cast<std::size_t>(it - d.index.begin())];
        const Rational value = ScalarTraits<S>::to_rational(got.N(i, k));
        if constexpr (is_exact_v<S>)
          CHECK(value == want);
        else
          CHECK(to_double(Rational(abs(Rational(value - want)))) <= tolerance * (1 + to_double(Rational(abs(want)))));
        ++compared;
      }
    }
    CHECK(static_cast<long>(d.index.size()) <= got.N.rows());
  }
  return compared;
}

}  // namespace

TEST_CASE("per-particle dilations: the core equals the direct rational MLS, exact, double and MPFR") {
  for (const char* window : {"cubic-spline", "wendland-c2", "quartic-spline"}) {
    CAPTURE(window);
    const SceneSpec scene = parse_scene(scene_text(std::string("dilations = ") + dilations, window, 2), "dilations");
    CHECK(scene.rho == Rational(3, 8));  // the largest ρ_j
    CHECK(against_direct<Rational>(scene, 0) > 800);
    // κ∞(M) below 10⁴ here: 10⁻¹¹ is 5·10⁴ ε, far below a wrong factor ρ/ρ_j
    // (at least 4/3 off) or a window taken at (x − x_j)/ρ.
    against_direct<double>(scene, 1e-11);
    const MpfrPrecisionScope scope(128);
    against_direct<Mpfr>(scene, 1e-30);
  }
}

TEST_CASE("per-particle dilations all equal to ρ give the one-ρ values: bit for bit in double, exactly in rationals") {
  const SceneSpec one = parse_scene(scene_text("dilation = \"5/16\"", "cubic-spline", 2), "one");
  std::string same = "dilations = [";
  for (int j = 0; j < 11; ++j) same += std::string(j ? ", " : "") + "\"5/16\"";
  const SceneSpec many = parse_scene(scene_text(same + "]", "cubic-spline", 2), "many");
  REQUIRE(many.per_particle());
  auto compare = [&](auto tag) {
    using S = decltype(tag);
    const Problem<S> a = instantiate<S>(one), b = instantiate<S>(many);
    Evaluator<S> ea(a, 2, core::update_alpha), eb(b, 2, core::update_alpha);
    for (const auto& x : points()) {
      const S xs = ScalarTraits<S>::from_rational(x);
      const auto& va = ea.reinit(xs, "x");
      const auto& vb = eb.reinit(xs, "x");
      REQUIRE(va.N.rows() == vb.N.rows());
      for (int j = 0; j < va.N.rows(); ++j)
        for (int k = 0; k <= 2; ++k) CHECK(va.N(j, k) == vb.N(j, k));
    }
  };
  compare(double{});
  compare(Rational{});  // the integer moments against the generic phases
}

TEST_CASE("per-particle dilations: the reader's regularity is exact, and the rule is the k-th nearest distance") {
  // The per-particle regularity agrees with the one-ρ sweep when every ρ_j = ρ, at and around the limit.
  const std::vector<Rational> xs{0, Rational(1, 8), Rational(3, 8), Rational(1, 2), 1};
  for (const Rational& rho : {Rational(1, 4), Rational(3, 8), Rational(1, 2), Rational(5, 8)})
    for (int m = 1; m <= 3; ++m) {
      CAPTURE(rho);
      CAPTURE(m);
      const std::vector<Rational> radii(xs.size(), rho);
      CHECK(first_singular_point(xs, radii, m, {{0, 1}}) == first_singular_point(xs, m, rho, {{0, 1}}));
    }
  // Gaps: at 1/4 the support of x_0 = 0 has ended (open) and x_2's not begun;
  // at 5/8 the two covering supports end together.
  CHECK(first_singular_point(xs, {Rational(1, 4), Rational(1, 4), Rational(1, 16), Rational(1, 16), Rational(1, 16)}, 1,
                             {{0, 1}}) == Rational(1, 4));
  CHECK(!first_singular_point(xs, {Rational(1, 16), Rational(1, 16), 1, 1, 1}, 1, {{0, 1}}));
  CHECK(first_singular_point(xs, {Rational(1, 2), Rational(1, 2), Rational(1, 8), Rational(1, 8), Rational(1, 8)}, 1,
                             {{0, 1}}) == Rational(5, 8));

  const SceneSpec rule = parse_scene(scene_text("dilation_factor = \"5/2\"\ndilation_neighbour = 2", "wendland-c2", 1), "rule");
  REQUIRE(rule.dilations.size() == rule.particles.size());
  for (std::size_t j = 0; j < rule.particles.size(); ++j) {
    std::vector<Rational> d;
    for (std::size_t i = 0; i < rule.particles.size(); ++i)
      if (i != j) d.push_back(abs(Rational(rule.particles[i] - rule.particles[j])));
    std::sort(d.begin(), d.end());
    CHECK(rule.dilations[j] == Rational(5, 2) * d[1]);
  }
}

TEST_CASE("per-particle dilations: bad fields are refused naming the field") {
  auto field_of = [](const std::string& lines) -> std::string {
    try {
      parse_scene(scene_text(lines, "cubic-spline", 2), "bad");
    } catch (const BadInput& e) {
      return e.field;
    }
    return "(accepted)";
  };
  CHECK(field_of(R"(dilations = ["1/4", "1/4"])") == "bad: particles.dilations");
  CHECK(field_of(std::string("dilations = ") + R"(["5/16", "1/4", "5/16", "3/8", "0", "5/16", "3/8", "1/4", "5/16", "1/4", "5/16"])") ==
        "bad: particles.dilations[4]");
  CHECK(field_of("dilation = \"1/4\"\ndilation_factor = 2\ndilation_neighbour = 2") == "bad: particles");
  CHECK(field_of("dilation_factor = 2") == "bad: particles.dilation_neighbour");
  CHECK(field_of("dilation_factor = 0\ndilation_neighbour = 2") == "bad: particles.dilation_factor");
  CHECK(field_of("dilation_factor = 2\ndilation_neighbour = 11") == "bad: particles.dilation_neighbour");
  // Small supports leave M(x) singular: named with the first such point.
  CHECK(field_of("dilation_factor = \"1/2\"\ndilation_neighbour = 1") == "bad: particles");
}
