// The nullity of the particle family (lib/solve/nullity.hpp): the structural
// kernel counted from windows of p + 2 consecutive candidates against the
// exact rank (GMP rationals) and SuiteSparseQR, for enriched zones that share
// 0, 1, ..., p + 1 particles. Counting (p + 1) per cluster said 2 where the
// exact rank and SPQR find 3 for two zones sharing one particle (p = 1).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/nullity.hpp"
#include "solve/solve_run.hpp"

#include <sstream>

using namespace enrich;
using namespace enrich::solve;
using nlohmann::json;

namespace {

// p, m; uniform particles of spacing d = h/2 on 40 elements of [0, 1]; zones
// [1/5, 2/5] and [lo, 3/5]. A particle touches both zones when
// x_j ∈ (lo′ − ρ, 2/5 + ρ), lo′ the first vertex ≥ lo.
std::string two_zones(int p, int m, const std::string& rho, const std::string& lo) {
  std::ostringstream s;
  s << "[mesh]\ndomain = [0, 1]\nelements = 40\norder = " << p << "\n[particles]\nspacing = \"1/80\"\ndilation = \""
    << rho << "\"\nwindow = \"cubic-spline\"\n[enrichment]\nconsistency = " << m
    << "\n[problem]\nsolution = \"sin\"\nc = 1\n[solve]\nenriched_intervals = [[\"1/5\", \"2/5\"], [\"" << lo
    << "\", \"3/5\"]]\n";
  return s.str();
}

}  // namespace

TEST_CASE("structural nullity = exact rank for two zones sharing s particles") {
  struct Case {
    int p, m;
    const char* rho;
    const char* lo;
    int shared, expected;  // expected: (p + 1) per zone, less min(shared, p + 1)
  };
  // d = 1/80: lo = 9/20 leaves a gap of 4d, 37/80 (→ vertex 19/40) of 6d.
  const Case cases[] = {
      {1, 2, "11/400", "9/20", 1, 3},   // ρ = 2.2d: x = 2/5 + 2d only
      {1, 2, "11/400", "37/80", 0, 4},  // no particle shared: two clusters
      {1, 2, "1/25", "9/20", 3, 2},     // ρ = 3.2d: 3 ≥ p + 1 shared, one block
      {2, 3, "13/400", "9/20", 1, 5},   // ρ = 2.6d
      {2, 3, "1/25", "9/20", 3, 3},     // 3 = p + 1 shared
  };
  for (const auto& c : cases) {
    INFO("p = " << c.p << ", m = " << c.m << ", rho = " << c.rho << ", lo = " << c.lo);
    const SolveSpec spec = parse_solve_scene(two_zones(c.p, c.m, c.rho, c.lo), "test");
    const EnrichedSpace space = build_space(spec.scene, enriched_elements(spec, spec.scene));
    int shared = 0;
    for (int j = 0; j < static_cast<int>(spec.scene.particles.size()); ++j) {
      bool left = false, right = false;
      for (int e = 0; e < space.elements; ++e)
        if (space.enriched[e] && j >= space.first[e] && j < space.last[e]) (spec.scene.vertices[e] < Rational(2, 5) ? left : right) = true;
      shared += left && right;
    }
    CHECK(shared == c.shared);
    const NullityResult exact = exact_nullity(spec.scene, space);
    CHECK(exact.nullity == c.expected);
    CHECK(exact.structural == c.expected);
    CHECK(exact.matches_structural_drop);
    CHECK(static_cast<int>(space.structural_drop().size()) == c.expected);
    CHECK(static_cast<int>(space.summed_drop().size()) == c.expected);  // the summed basis' zeros are the kernel
  }
}

// The stop of a solve whose structural nullity SuiteSparseQR refutes (issue
// 13, item 2): no shipped scene reaches it since build_space counts shared
// particles exactly, so the decision is checked on its own, at each side of
// both comparisons.
TEST_CASE("the structural nullity's verdict from SuiteSparseQR's ranks before and after the drop") {
  CHECK(judge_structural(3, 3, 0) == StructuralVerdict::verified);
  CHECK(judge_structural(3, 5, 0) == StructuralVerdict::verified);      // the drop removed all of it
  CHECK(judge_structural(3, 3, 2) == StructuralVerdict::unverified);    // p = 2, m = 3, level 6
  CHECK(judge_structural(3, 2, 1) == StructuralVerdict::unverified);
  CHECK(judge_structural(2, 3, 1) == StructuralVerdict::refuted);       // the 400-element case: 2 structural, 3, 1
  CHECK(judge_structural(2, 3, 3) == StructuralVerdict::refuted);
}

TEST_CASE("beyond the exact-rank limit the structural nullity is verified by SuiteSparseQR") {
  SolveSpec spec = parse_solve_scene(two_zones(1, 2, "11/400", "9/20") + "exact_rank_max_particles = 0\n", "test");
  const json r = run_solve(spec, SolveRunOptions{1, EngineSpec{}, false});
  const auto& n = r["levels"][0]["nullity"];
  CHECK(n["method"] == "structural");
  CHECK(n["value"] == 3);
  CHECK(n["spqr_double"] == 3);
  CHECK(n["spqr_double_after_drop"] == 0);
  CHECK(n["verified"] == true);
  // Without SuiteSparseQR the report says the value is unverified.
  spec.spqr_max_dofs = 0;
  const json u = run_solve(spec, SolveRunOptions{1, EngineSpec{}, false});
  CHECK(u["levels"][0]["nullity"]["verified"] == false);
}
