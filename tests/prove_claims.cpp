// `enrich prove` on scenes (lib/prove/prove_scene.hpp): shipped scenes are
// proved; the refutation paths each fire with an exact point (a perturbed
// identity, a bound whose constant is below its proved supremum, a scene whose
// M(x) is singular at the domain end or inside); the supremum over an element
// is at least every sampled sharpness of `enrich run`; threads change nothing.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "checks/runner.hpp"
#include "prove/exact_poly.hpp"
#include "prove/prove_report.hpp"
#include "prove/prove_scene.hpp"
#include "run_enrich.hpp"

#include <map>

using enrich::Rational;
namespace prove = enrich::prove;

namespace {

std::map<std::string, prove::ClaimProof> by_name(const prove::SceneProof& p) {
  std::map<std::string, prove::ClaimProof> out;
  for (const auto& c : p.claims) out[c.name] = c;
  return out;
}

enrich::SceneSpec scene_text(const std::string& text) {
  enrich::SceneOptions o;
  o.gram_everywhere = false;
  return enrich::parse_scene(text, "test", o);
}

/// Spacing 1/8 on [0, 1], cubic spline, p = 1, m = 2, dilation ρ.
std::string uniform(const std::string& rho, const std::string& extra_particles = "") {
  return "[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n[particles]\n" +
         (extra_particles.empty() ? std::string("spacing = \"1/8\"\n") : "positions = " + extra_particles + "\n") +
         "dilation = \"" + rho + "\"\nwindow = \"cubic-spline\"\n[enrichment]\nconsistency = 2\n[sample]\n"
         "points = [\"1/3\"]\n";
}

}  // namespace

TEST_CASE("shipped scenes: every claim proved, with the pieces counted") {
  for (const char* path : {"data/scenes/p1_m2_cubic_uniform.toml", "data/scenes/p2_m6_cubic_fine_mesh.toml",
                           "data/scenes/p3_m4_cubic_shifted_domain.toml"}) {
    INFO(path);
    const auto proof = prove::prove_scene(enrich::read_scene(path), {{}, Rational(0), Rational(1), 2});
    REQUIRE(proof.claims.size() == prove::known_claims().size());
    for (const auto& c : proof.claims) {
      INFO(c.name);
      CHECK(c.status == "proved");
      CHECK(c.examined > 0);
      CHECK(c.skipped == 0);
    }
    CHECK(by_name(proof)["regularity"].examined == proof.intervals);
  }
  // p1_m2: 8 elements, particles j/8 with ρ = 0.3; breakpoints 0, 1/8, …, 1
  // and x_j ± 0.3, x_j ± 0.15 inside (0, 1): 34 pieces; 9 FE nodes.
  const auto p = by_name(prove::prove_scene(enrich::read_scene("data/scenes/p1_m2_cubic_uniform.toml")));
  CHECK(p.at("regularity").examined == 34);
  CHECK(p.at("hierarchy").examined == 9);
  CHECK(p.at("identity-3.9").examined == 860);  // 0 ≤ k ≤ r ≤ 40, r ≥ 1
  // D_M = (m + 1)(d_φ + m) = 15 for m = 2 and the cubic spline: 18 nodes per piece > degree 17.
  CHECK(p.at("consistency").method == "(2.6) exact at 18 points per piece > degree 17; Lemma 3.1 (k <= 1) by differentiation");
  CHECK(p.at("regularity").method == "exact Sturm count of det M on each closed piece (degree <= 15)");
  // p1_m3: h/ρ = 5/9 > Q_k on every element, so Lemma 3.5 claims nothing there.
  const auto q = by_name(prove::prove_scene(enrich::read_scene("data/scenes/p1_m3_cubic_uniform.toml"), {{"bound-3.19"}}));
  CHECK(q.at("bound-3.19").status == "n/a");
  CHECK(q.at("bound-3.19").note == "h > Q_k rho on every element: the hypothesis of Lemma 3.5 is never met");
}

TEST_CASE("the bounds' suprema are exact where they are attained: sharpness 1/2 at an element end") {
  // S_{p+1,p} = (p+1)!(x − η₀) with η₀ the element's midpoint (3.2): its
  // supremum is (p+1)! h/2 at both ends, half of μ_{p+1,p} h.
  const auto p = by_name(prove::prove_scene(enrich::read_scene("data/scenes/p3_m4_cubic_shifted_domain.toml")));
  const auto& b = p.at("bound-3.5");
  REQUIRE(b.sharpness);
  CHECK(b.sharpness->first == Rational(1, 2));
  CHECK(b.sharpness->second == Rational(1, 2));
  REQUIRE(b.argmax);
  CHECK(b.argmax->first == -2);  // the domain's left end
  CHECK(b.argmax_where == "element 0 r=4 k=3");
}

TEST_CASE("a perturbed identity is refuted at an exact point") {
  // (2.6) with r = 0 claimed as Σ N = 1 + 2^−100: refuted at the first node of the first piece.
  Rational offset(1);
  for (int i = 0; i < 100; ++i) offset /= 2;
  const auto scene = enrich::read_scene("data/scenes/p1_m2_cubic_uniform.toml");
  const auto p = by_name(prove::prove_scene(scene, {{"consistency"}, offset, Rational(1), 1}));
  const auto& c = p.at("consistency");
  CHECK(c.status == "refuted");
  REQUIRE(c.counterexample);
  CHECK(c.counterexample->first == c.counterexample->second);
  CHECK(c.counterexample->first > 0);
  CHECK(c.counterexample->first < Rational(1, 8));
  CHECK(c.counterexample_what == "r=0 k=0: residual = -1/1267650600228229401496703205376");
}

TEST_CASE("a bound below its supremum is refuted; at the supremum it holds with equality") {
  const auto scene = enrich::read_scene("data/scenes/p1_m2_cubic_uniform.toml");
  // μ halved: the supremum is exactly the halved bound (sharpness 1), which holds.
  auto p = by_name(prove::prove_scene(scene, {{"bound-3.5"}, Rational(0), Rational(1, 2), 1}));
  CHECK(p.at("bound-3.5").status == "proved");
  CHECK(p.at("bound-3.5").sharpness->first == 1);
  // Slightly less than half: refuted at the exact point where S_{2,1} attains it.
  Rational below(1, 2);
  for (int i = 0; i < 40; ++i) below /= 2;
  p = by_name(prove::prove_scene(scene, {{"bound-3.5", "bound-3.15"}, Rational(0), Rational(1, 2) - below, 1}));
  for (const char* name : {"bound-3.5", "bound-3.15"}) {
    INFO(name);
    CHECK(p.at(name).status == "refuted");
    REQUIRE(p.at(name).counterexample);
    CHECK(p.at(name).counterexample->first == 0);
    CHECK(p.at(name).counterexample_what.rfind("element 0 r=2 k=1: |lhs| = ", 0) == 0);
  }
}

TEST_CASE("regularity: ρ an exact multiple of the spacing is refuted at the domain end") {
  // ρ = 2/8: at x = 0 the particle at ρ has φ = 0, so only 2 < m + 1 = 3
  // particles carry weight and det M(0) = 0; just inside, 3 do.
  const auto p = by_name(prove::prove_scene(scene_text(uniform("1/4"))));
  const auto& r = p.at("regularity");
  CHECK(r.status == "refuted");
  REQUIRE(r.counterexample);
  CHECK(r.counterexample->first == 0);
  CHECK(r.counterexample->second == 0);
  CHECK(r.counterexample_what == "det M(x) = 0");
  // Consistency is not claimed where M(x) is singular: those pieces are counted, not passed.
  CHECK(p.at("consistency").status == "unproved");
  CHECK(p.at("consistency").skipped > 0);
  // A dilation just above ρ₀ = 1/4 is regular everywhere.
  CHECK(by_name(prove::prove_scene(scene_text(uniform("257/1024"))))["regularity"].status == "proved");
}

TEST_CASE("regularity: a gap in the particles is refuted inside the domain") {
  // No particle in (3/8, 6/8): with ρ = 3/10 the points near 9/16 see only 3/8 and 6/8.
  const auto p = by_name(prove::prove_scene(
      scene_text(uniform("3/10", "[0, \"1/8\", \"2/8\", \"3/8\", \"6/8\", \"7/8\", 1]")), {{"regularity"}}));
  const auto& r = p.at("regularity");
  CHECK(r.status == "refuted");
  REQUIRE(r.counterexample);
  CHECK(r.counterexample->first > Rational(3, 8));
  CHECK(r.counterexample->first < Rational(6, 8));
}

TEST_CASE("the supremum over the elements is at least every sharpness `enrich run` samples") {
  for (const char* path : {"data/scenes/p1_m2_cubic_uniform.toml", "data/scenes/p3_m4_cubic_shifted_domain.toml",
                           "data/scenes/p2_m4_quartic_graded_mesh.toml"}) {
    INFO(path);
    const auto scene = enrich::read_scene(path);
    const auto proved = by_name(prove::prove_scene(scene));
    int compared = 0;
    for (const auto& r : enrich::run_scene(scene).results) {
      const char* claim = r.check == "lemma-3.3" ? "bound-3.5" : r.check == "lemma-3.4" ? "bound-3.15" : nullptr;
      if (!claim || !r.sharpness || r.engine != "exact") continue;
      CHECK(*r.sharpness <= double(proved.at(claim).sharpness->second));
      ++compared;
    }
    CHECK(compared >= 1);
  }
}

TEST_CASE("the report does not depend on the thread count") {
  const auto scene = enrich::read_scene("data/scenes/p1_m5_quartic_nonuniform.toml");
  const auto one = prove::to_json(prove::prove_scene(scene, {{}, Rational(0), Rational(1), 1}), 17);
  const auto two = prove::to_json(prove::prove_scene(scene, {{}, Rational(0), Rational(1), 2}), 17);
  CHECK(one == two);
}

TEST_CASE("enrich prove: exit codes, claim names and the JSON report") {
  using enrich::test::run;
  const enrich::test::Scratch s("prove");
  auto o = run("prove data/scenes/p1_m2_cubic_uniform.toml --no-times --report '" + (s.dir / "r.json").string() + "'",
               s.dir);
  CHECK(o.code == 0);
  CHECK(o.out.find("regularity     proved    34 intervals") != std::string::npos);
  const auto doc = nlohmann::json::parse(enrich::test::slurp(s.dir / "r.json"));
  const auto& claims = doc["scenes"][0]["claims"];
  CHECK(claims.size() == prove::known_claims().size());
  CHECK(claims[4]["name"] == "bound-3.5");
  CHECK(claims[4]["sharpness"]["exact"] == true);
  CHECK(claims[4]["argmax"] == "0");
  o = run("prove data/scenes/p1_m2_cubic_uniform.toml --claims regularty", s.dir);
  CHECK(o.code == 2);
  CHECK(o.err.find("--claims = regularty: unknown claim") != std::string::npos);
  // The Gaussian is not piecewise polynomial: its particle claims are n/a, shown and counted as such.
  o = run("prove data/scenes/p2_m3_gaussian.toml --claims regularity,bound-3.5", s.dir);
  CHECK(o.code == 0);
  CHECK(o.out.find("regularity     n/a") != std::string::npos);
  CHECK(o.out.find("bound-3.5      proved") != std::string::npos);
  CHECK(o.out.find("summary: 1 scene(s), 2 claim(s): 1 proved, 0 refuted, 0 unproved, 1 n/a") != std::string::npos);
  // A refuted claim (ρ = 2 spacings: det M(0) = 0) fails the command.
  {
    std::ofstream f(s.dir / "quarter.toml");
    f << uniform("1/4");
  }
  o = run("prove '" + (s.dir / "quarter.toml").string() + "' --claims regularity", s.dir);
  CHECK(o.code == 1);
  CHECK(o.out.find("regularity     refuted") != std::string::npos);
  CHECK(o.out.find("x = 0: det M(x) = 0") != std::string::npos);
}

TEST_CASE("C_M: the enclosure holds ‖M⁻¹(x)‖∞ at every exact point tried, and is 1e-6 wide") {
  for (const char* path : {"data/scenes/p1_m2_cubic_uniform.toml", "data/scenes/p3_m4_cubic_shifted_domain.toml"}) {
    INFO(path);
    const auto scene = enrich::read_scene(path);
    const auto c = by_name(prove::prove_scene(scene, {{"C_M"}, Rational(0), Rational(1), 2}))["C_M"];
    CHECK(c.status == "proved");
    REQUIRE(c.enclosure);
    const auto [lo, hi] = *c.enclosure;
    CHECK((hi - lo) / hi <= Rational(1, 1000000));
    const auto pb = enrich::instantiate<Rational>(scene);
    auto norm = [&](const Rational& x) {
      const auto inv = prove::inverse(enrich::evaluate(pb, x, 0, "x").gram[0]);
      Rational worst(0);
      for (Eigen::Index a = 0; a < inv.rows(); ++a) {
        Rational row(0);
        for (Eigen::Index b = 0; b < inv.cols(); ++b) row += abs(inv(a, b));
        worst = std::max(worst, row);
      }
      return worst;
    };
    // At the argmax the value reaches lo; 400 points across [a, b] stay below hi.
    CHECK(norm(c.argmax->first) >= lo);
    for (int i = 0; i <= 400; ++i) {
      const Rational x = scene.a() + (scene.b() - scene.a()) * Rational(i, 400);
      CHECK(norm(x) <= hi);
    }
  }
  // A singular scene has no finite C^M.
  const auto s = by_name(prove::prove_scene(scene_text(uniform("1/4")), {{"C_M"}}));
  CHECK(s.at("C_M").status == "n/a");
}
