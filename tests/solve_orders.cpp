// Theorem 3.2's orders over 8 levels on a subset of data/scenes/solve/orders/
// (data/reports/solve/orders.txt has all 18, made by `data/reports/regenerate
// orders`): L2 order m + 1 and H1 order m within ±0.2 on the last two levels,
// with the quadrature chosen per level.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "solve/solve_output.hpp"
#include "solve/solve_run.hpp"

using namespace enrich;
using namespace enrich::solve;
using nlohmann::json;

namespace {
void check_orders(const std::string& name, const std::string& engine) {
  const SolveSpec spec = read_solve_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/solve/orders/" + name);
  json r = run_solve(spec, SolveRunOptions{std::nullopt, EngineSpec::parse_or_throw("--engine", engine), false});
  CHECK(check_solve_report(r));
  const auto& levels = r["levels"];
  REQUIRE(levels.size() == 8);
  const int m = spec.scene.m;
  for (std::size_t l = 6; l < 8; ++l) {
    INFO(name << ", level " << l);
    CHECK(std::abs(levels[l]["order_l2"].get<double>() - (m + 1)) <= order_slack);
    CHECK(std::abs(levels[l]["order_h1"].get<double>() - m) <= order_slack);
  }
}
}  // namespace

TEST_CASE("p = 1, m = 2, cubic spline, Dirichlet/Neumann, in double: orders 3 and 2 at levels 6 and 7") {
  check_orders("p1_m2_cubic.toml", "double");  // measured 3.00, 3.00 and 2.00, 2.00
}

TEST_CASE("p = 2, m = 3, quartic spline, Neumann/Dirichlet, in MPFR-160: orders 4 and 3 at levels 6 and 7") {
  check_orders("p2_m3_quartic.toml", "mpfr:160");
}
