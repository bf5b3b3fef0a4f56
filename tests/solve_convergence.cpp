// The enriched Galerkin solve on the shipped scenes: expected orders
// (Theorem 3.2 with k = 0 and k = 1), exact nullity against SuiteSparseQR,
// the MPFR twin, local enrichment against FE at equal DOFs, bad input.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/solve_output.hpp"
#include "solve/solve_run.hpp"
#include "scene_builder.hpp"
#include "solve_scene.hpp"

using namespace enrich;
using namespace enrich::solve;
using nlohmann::json;

namespace {
json run(const SolveSpec& s, int levels) { return run_solve(s, SolveRunOptions{levels, EngineSpec{}, false}); }
}  // namespace

TEST_CASE("Theorem 3.2, p = 1, m = 2: L2 order m + 1 = 3, H1 order m = 2; nullity exact = SPQR; MPFR twin") {
  const SolveSpec s = test::solve_scene("sin_p1_m2.toml");
  json r = run(s, 4);
  CHECK(check_solve_report(r));
  const auto& last = r["levels"].back();
  CHECK(last["order_l2"].get<double>() >= 3.0 - order_slack);
  CHECK(last["order_h1"].get<double>() >= 2.0 - order_slack);
  for (const auto& L : r["levels"]) {
    // One cluster, structural nullity p + 1 = 2: exact, certified, and the dropped set is the structural one.
    CHECK(L["nullity"]["method"] == "exact");
    CHECK(L["nullity"]["value"] == 2);
    CHECK(L["nullity"]["certified"] == true);
    CHECK(L["nullity"]["matches_structural_drop"] == true);
    CHECK(L["nullity"]["kernel_identity_failures"] == 0);
    CHECK(L["nullity"]["spqr_double"] == 2);
    CHECK(L["nullity"]["spqr_double_after_drop"] == 0);
    CHECK(L["cond1_estimate"].get<double>() > L["cond1_estimate_fe"].get<double>());
    if (L.contains("twin")) {
      // Same discrete problem: the engines differ by round-off only, far below the error.
      CHECK(L["twin"]["difference_l2"].get<double>() < 1e-6 * L["error_l2"].get<double>());
    }
  }
  CHECK(r["levels"][0].contains("twin"));
}

TEST_CASE("Theorem 3.2, p = 2, m = 3, Neumann end: L2 order 4, H1 order 3") {
  json r = run(test::solve_scene("exp_neumann_p2_m3.toml"), 4);
  CHECK(check_solve_report(r));
  CHECK(r["levels"].back()["order_l2"].get<double>() >= 4.0 - order_slack);
  CHECK(r["levels"].back()["order_h1"].get<double>() >= 3.0 - order_slack);
  CHECK(r["levels"][0]["nullity"]["value"] == 3);  // p + 1
}

TEST_CASE("steep layer: local enrichment beats uniform FE refinement at equal DOFs") {
  json r = run(test::solve_scene("layer_local_p1_m3.toml"), 3);
  for (const auto& L : r["levels"]) {
    CHECK(L["enriched_elements"].get<int>() < L["elements"].get<int>());
    CHECK(L["nullity"]["value"] == 2);
    CHECK(L["fe_equal_dofs"]["dofs"].get<long>() >= L["dofs"].get<long>());
    CHECK(L["error_l2"].get<double>() < L["fe_equal_dofs"]["error_l2"].get<double>());
    CHECK(L["error_h1"].get<double>() < L["fe_equal_dofs"]["error_h1"].get<double>());
  }
}

TEST_CASE("quadrature: one Gauss point per cell is visibly worse than four") {
  SolveSpec s = test::solve_scene("exp_neumann_p2_m3.toml");
  s.twin.reset();
  const double e4 = run(s, 2)["levels"].back()["error_l2"];
  s.quadrature = 1;
  const double e1 = run(s, 2)["levels"].back()["error_l2"];
  CHECK(e1 > 10 * e4);
}

TEST_CASE("exact twin: the double solution equals the exact rational one to round-off") {
  json r = run(test::solve_scene("poly_p1_m2_exact_twin.toml"), 1);
  const auto& t = r["levels"][0]["twin"];
  CHECK(t["engine"] == "exact");
  CHECK(t["coefficient_difference_max"].get<double>() < 1e-12);
}

TEST_CASE("bad input names the field") {
  test::SceneParams params;
  params.spacing = "1/8";
  params.rho = "0.3";
  const std::string base = test::shared_tables(params);
  CHECK_THROWS_AS(parse_solve_scene(base, "x"), BadInput);  // no [problem]
  CHECK_THROWS_AS(parse_solve_scene(base + "[problem]\nsolution = \"sin\"\nleft = \"neumann\"\nright = \"neumann\"\n", "x"),
                  BadInput);
  CHECK_THROWS_AS(parse_solve_scene(base + "[problem]\nsolution = \"sin\"\n[solve]\nquadrture = 3\n", "x"), BadInput);
  CHECK_THROWS_AS(parse_solve_scene(base + "[problem]\nsolution = \"sin\"\n[solve]\ntwin = \"exact\"\n", "x"), BadInput);
  CHECK_NOTHROW(parse_solve_scene(base + "[problem]\nsolution = \"sin\"\n", "x"));
  // Local enrichment: M(x) only needs to be regular on the enriched elements.
  params.positions = R"(["0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8"])";
  params.rho = "0.25";
  const std::string sparse = test::shared_tables(params) + "[problem]\nsolution = \"sin\"\n";
  CHECK_THROWS_AS(parse_solve_scene(sparse, "x"), BadInput);  // enriched everywhere: singular near 0
  CHECK_NOTHROW(parse_solve_scene(sparse + "[solve]\nenriched_intervals = [[\"0.25\", \"0.75\"]]\n", "x"));
}
