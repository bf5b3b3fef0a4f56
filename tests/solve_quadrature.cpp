// The solve's quadrature (lib/solve/quadrature_choice.hpp): a fixed number of
// Gauss points per cell floors the orders at L² 3/2 and H¹ 1/2 whatever m is
// (the quadrature error keeps its relative size under homothetic refinement);
// the per-level choice recovers Theorem 3.2's orders and passes the patch
// test at round-off; the estimate it reports bounds the quadrature error of
// the reported solution, measured against a rule with many more points.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/quadrature_choice.hpp"
#include "solve/solve_output.hpp"
#include "solve/solve_run.hpp"
#include "scene_builder.hpp"

using namespace enrich;
using namespace enrich::solve;
using nlohmann::json;

namespace {

SolveSpec patch_scene() {
  // u = 1 + x − 2x² (degree m = 2): in the enriched space, which reproduces
  // degree m on every enriched element by (2.6), so the Galerkin solution is u.
  return read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/solve/patch_p1_m2.toml");
}

// p = 2, m = 3 with the quartic spline and a Neumann end: the case whose
// orders stopped at 3/2 and 1/2 with 5 points per cell.
const std::string p2_m3_scene = test::shared_tables({2, 3, 0, 4, "quartic-spline", "1/8", "0.45"}) + R"(
[problem]
kappa = "1/2"
c = 2
solution = "exp"
rate = 1
left = "dirichlet"
right = "neumann"
[solve]
expected_order_l2 = 4
expected_order_h1 = 3
)";

json run(const SolveSpec& spec, int levels, const std::string& engine = "double") {
  return run_solve(spec, SolveRunOptions{levels, EngineSpec::parse_or_throw("--engine", engine), false});
}
json run(const std::string& text, int levels, const std::string& engine = "double") {
  return run(parse_solve_scene(text, "test"), levels, engine);
}

}  // namespace

TEST_CASE("patch test: a polynomial of degree m is solved to round-off at every level, not to a fixed rule's floor") {
  SolveSpec spec = patch_scene();
  json r = run(spec, 7);
  CHECK(check_solve_report(r));
  CHECK(r["checks"]["patch_test"]["levels_judged"] == 7);
  for (const auto& L : r["levels"]) {
    INFO("level " << L["level"]);
    // Measured (summed particle basis): L² ≤ 2.2e-12 and H¹ ≤ 7.5e-12 over
    // the 7 levels, growing with FE's own round-off, not with the rule; the
    // MPFR-128 twin, the quadrature alone, ≤ 1.4e-20.
    CHECK(L["error_l2"].get<double>() < 1e-11);
    CHECK(L["error_h1"].get<double>() < 1e-10);
    CHECK(L["twin"]["error_l2"].get<double>() < 1e-19);
    const auto status = L["quadrature"]["status"].get<std::string>();
    CHECK((status == "met" || status == "round-off"));
  }
  // 4 points per cell: the error is the quadrature's, 1.2e-6 → 2.7e-9 in L²
  // at order 3/2, and the estimate says so at every level.
  spec.quadrature = 4;
  spec.twin.reset();
  json f = run(spec, 7);
  CHECK_FALSE(check_solve_report(f));
  CHECK(f["checks"]["patch_test"]["holds"] == false);  // no twin: not judged is not a pass
  for (const auto& L : f["levels"]) {
    INFO("level " << L["level"]);
    CHECK(L["quadrature"]["status"] == "not met");
    CHECK(L["error_l2"].get<double>() > 1e-9);
    // The estimate (4 against 6 points) is the error itself, to 5 %.
    CHECK(L["quadrature"]["estimate_l2"].get<double>() == doctest::Approx(L["error_l2"].get<double>()).epsilon(0.05));
  }
  CHECK(f["levels"].back()["order_l2"].get<double>() == doctest::Approx(1.5).epsilon(0.05));
  CHECK(f["levels"].back()["order_h1"].get<double>() == doctest::Approx(0.5).epsilon(0.05));
}

TEST_CASE("p = 2, m = 3, quartic spline, Neumann end: orders 4 and 3 with the chosen rule, 3/2 and 1/2 with 5 points") {
  // Long double: in double the L2 error of this case reaches FE's own
  // round-off (about 1e-11) at level 5.
  json r = run(p2_m3_scene, 6, "long-double");
  CHECK(check_solve_report(r));
  const auto& levels = r["levels"];
  for (std::size_t l = levels.size() - 2; l < levels.size(); ++l) {
    INFO("level " << l);  // measured 4.11, 4.06 and 3.04, 3.01
    CHECK(std::abs(levels[l]["order_l2"].get<double>() - 4) <= order_slack);
    CHECK(std::abs(levels[l]["order_h1"].get<double>() - 3) <= order_slack);
  }
  json f = run(p2_m3_scene + "quadrature = 5\n", 6, "long-double");
  CHECK_FALSE(check_solve_report(f));
  CHECK(f["levels"].back()["order_l2"].get<double>() < 1.6);
  CHECK(f["levels"].back()["order_h1"].get<double>() < 0.6);
}

TEST_CASE("the estimate bounds the reported solution's quadrature error") {
  // The auto choice at levels 0..3 against the same level solved with 40
  // points per cell, all in MPFR-128 so that round-off plays no part.
  MpfrPrecisionScope scope(128);
  const SolveSpec spec = parse_solve_scene(p2_m3_scene, "test");
  QuadraturePlan plan;
  for (int l = 0; l < 4; ++l) {
    INFO("level " << l);
    const SceneSpec level = refine(spec.scene, l);
    const EnrichedSpace space = build_space(level, enriched_elements(spec, level));
    const std::vector<int> dropped = space.structural_drop();
    const auto chosen = galerkin_solve<Mpfr>(spec, level, space, dropped, plan);
    plan.start = chosen.quadrature.next_start;
    const auto reference = galerkin_solve<Mpfr>(spec, level, space, dropped, QuadraturePlan{40, 1, 44, false});
    REQUIRE(chosen.estimate);
    const Problem<Mpfr> pb = instantiate<Mpfr>(level);
    const Vector<Mpfr> diff = chosen.coeff - reference.coeff;
    const auto actual = error_norms<Mpfr>(pb, space, diff, nullptr, 44);
    CHECK(chosen.quadrature.status == "met");
    // The estimate is that of the n − 2 rule: it exceeds the reported
    // solution's actual quadrature error, and both are within 1/100 of the error.
    CHECK(actual.l2_sq <= chosen.estimate->l2_sq);
    CHECK(actual.h1_sq <= chosen.estimate->h1_sq);
    CHECK(chosen.estimate->l2_sq * Mpfr(10000) <= chosen.error.l2_sq);
    CHECK(chosen.estimate->h1_sq * Mpfr(10000) <= chosen.error.h1_sq);
  }
}
