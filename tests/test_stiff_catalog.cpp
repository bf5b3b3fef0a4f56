// The expected outcomes written in each scene of data/scenes/stiff/.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "audit/audit_report.hpp"
#include "audit/scene_audit.hpp"
#include "checks/check_result.hpp"
#include "checks/runner.hpp"
#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "core/evaluation_convert.hpp"
#include "scene/scene.hpp"

#include <limits>

using namespace enrich;

namespace {
/// Audits read scenes whose M(x) may be singular somewhere (Remark 2.3).
const SceneOptions singular_allowed{.foreign_tables = {}, .gram_everywhere = false, .limits = {}};

std::string stiff(const std::string& name) { return std::string(ENRICH_SOURCE_DIR) + "/data/scenes/stiff/" + name + ".toml"; }

audit::SceneAudit run_audit(const std::string& name, int samples = 4) {
  audit::AuditOptions opt;
  opt.samples = samples;
  return audit::audit_scene(read_scene(stiff(name), singular_allowed), opt);
}

double kappa(const audit::AuditSummary& s) { return to_double(*s.kappa_max); }

}  // namespace

TEST_CASE("near_duplicate: regular - kappa <= 1e6 - engine error <= 1e3 eps") {
  const auto s = audit::summarize(run_audit("near_duplicate"), Basis::scaled);
  CHECK(s.singular == 0);
  CHECK(kappa(s) <= 1e6);
  CHECK(*s.err_engine_max <= 1e3);
  CHECK(s.goal_met);
}

TEST_CASE("minimal_dilation: worst at the ends - kappa > 1e9 - engine <= 1e3 eps") {
  const auto s = audit::summarize(run_audit("minimal_dilation"), Basis::scaled);
  CHECK(s.singular == 0);
  CHECK((s.worst_x == "0" || s.worst_x == "1"));
  CHECK(kappa(s) > 1e9);
  CHECK(*s.err_engine_max <= 1e3);
  CHECK(s.goal_met);
}

TEST_CASE("singular_in_double: M(x) singular once rounded - the engine widens instead of returning NaN") {
  const auto s = audit::summarize(run_audit("singular_in_double"), Basis::scaled);
  CHECK(s.singular == 0);
  CHECK(kappa(s) > 1e18);
  REQUIRE(s.err_engine_max);
  CHECK(*s.err_engine_max <= 1e3);
  CHECK(s.goal_met);
  // The point itself: plain LU in double is NaN there, evaluate() is finite
  // and redone wider (before the η of a NaN result counted as infinite, it
  // was 0 and the NaN was kept: `enrich run` stopped with exit 4).
  const SceneSpec scene = read_scene(stiff("singular_in_double"));
  const Problem<double> pb = instantiate<double>(scene);
  // M by outer products (the general bases' form) rounds to a singular
  // matrix there; the core's η of the NaN result is infinite.
  Evaluator<double> direct(pb, 1, core::update_default | core::update_error_bound, EvalOptions{.factorisation = core::Factorisation::lu, .outer_products = true});
  const auto& plain = direct.reinit(0.0, "0");
  CHECK_FALSE(plain.N.allFinite());
  CHECK(direct.error_bound() == std::numeric_limits<double>::infinity());
  const auto ev = evaluate(pb, 0.0, 1, "0");
  CHECK(ev.extended);
  CHECK(ev.N.allFinite());
  // The batch call the commands sweep with: η of a NaN point is infinite, so
  // the point is handed on (widened in long double or float128, or to evaluate()), never kept.
  const core::BatchEvaluator batch(pb, 1, core::BatchOptions(core::update_error_bound));
  core::Batch out;
  const std::vector<double> xs{0.0, 1.0 / 64, 0.5, 1.0};
  batch.evaluate(xs, out);
  for (std::size_t q = 0; q < xs.size(); ++q) {
    CAPTURE(xs[q]);
    if (out.needs_engine[q]) continue;
    CHECK((std::isfinite(out.eta[q]) || (std::isnan(out.eta[q]) && out.widened[q])));  // NaN: float128's values
    for (int i = 0; i < out.count[q]; ++i)
      for (int k = 0; k <= 1; ++k) CHECK(std::isfinite(out.shape(q, i, k)));
  }
  CHECK((out.needs_engine[0] == 1 || out.widened[0] == 1));  // plain double is NaN at x = 0
  CHECK(std::isfinite(out.eta[2]));
  // Every check in double holds there (the scene lists none: all of them run),
  // hierarchy included, whose allowance has no M⁻¹ at the ends.
  const SceneReport report = run_scene(scene);
  CHECK(report.results.size() == 6);
  for (const auto& r : report.results) {
    CAPTURE(r.check);
    CHECK(r.status != CheckStatus::fail);
  }
}

TEST_CASE("h_over_rho_small: T computed in product form keeps even plain LU accurate") {
  // With h/ρ = 1e-4 the direct sum for T cancels to ~1e7 ε; the product form
  // of T (right_hand_side.hpp) removes that loss for every solve.
  const auto s = audit::summarize(run_audit("h_over_rho_small"), Basis::scaled);
  CHECK(kappa(s) <= 1e6);
  CHECK(*s.err_plain_max <= 1e3);
  CHECK(*s.err_engine_max <= 1e3);
}

TEST_CASE("h_over_rho_large: regular - kappa <= 1e6 - engine <= 1e3 eps") {
  const auto s = audit::summarize(run_audit("h_over_rho_large", 2), Basis::scaled);
  CHECK(s.singular == 0);
  CHECK(kappa(s) <= 1e6);
  CHECK(*s.err_engine_max <= 1e3);
}

TEST_CASE("high_order: m = 12 - kappa > 1e9 - plain fails - the engine meets the goal") {
  const auto a = run_audit("high_order", 2);
  const auto s = audit::summarize(a, Basis::scaled);
  CHECK(a.scene.m == 12);
  CHECK(s.singular == 0);
  CHECK(kappa(s) > 1e9);
  CHECK(*s.err_plain_max > 1e3);
  CHECK(s.goal_met);
}

TEST_CASE("far_domain: same C^M as the unit scene exactly - the global basis breaks down") {
  const auto far = audit::summarize(run_audit("far_domain", 2), Basis::scaled);
  const auto unit = audit::summarize(run_audit("unit_scale", 2), Basis::scaled);
  CHECK(*far.C_M == *unit.C_M);
  CHECK(*far.err_engine_max <= 1e3);
  CHECK(*audit::summarize(run_audit("far_domain", 2), Basis::global).kappa_max > Rational(Integer("1" + std::string(30, '0'))));
}

TEST_CASE("tiny_rho - unit_scale - huge_rho: same C^M - N_j^rho exactly equal in rationals - close in double") {
  const auto unit_s = read_scene(stiff("unit_scale"));
  const auto u = instantiate<Rational>(unit_s);
  const auto ud = instantiate<double>(unit_s);
  const Rational C = *audit::summarize(run_audit("unit_scale", 2), Basis::scaled).C_M;
  for (const auto& scaled : {std::pair{"tiny_rho", Rational(1, 1000000000)}, std::pair{"huge_rho", Rational(1000000000)}}) {
    // Not a structured binding: CAPTURE's lambda cannot capture one in clang 14 (the sanitizer build).
    const char* const name = scaled.first;
    const Rational& factor = scaled.second;
    CAPTURE(name);
    const auto sc = read_scene(stiff(name));
    CHECK(*audit::summarize(run_audit(name, 2), Basis::scaled).C_M == C);
    const auto p = instantiate<Rational>(sc);
    const auto pd = instantiate<double>(sc);
    for (const char* xt : {"0", "1/3", "0.45", "0.77", "1"}) {
      const Rational x = *parse_rational(xt);
      const auto a = evaluate(u, x, 1, xt), b = evaluate(p, Rational(x * factor), 1, xt);
      REQUIRE(a.N.rows() == b.N.rows());
      CHECK(a.N.col(0) == b.N.col(0));
      CHECK(Vector<Rational>(a.N.col(1)) == Vector<Rational>(b.N.col(1) * factor));
      // Double: the scaled scene's N against the exact unit values, within
      // 1e3 ε normwise; where the exact values are all 0 (x an FE node,
      // Remark 2.4) within 1e3 ε absolutely (N_j^ρ is O(1) on these scenes).
      const auto d = evaluate(pd, round_to_double(x * factor), 0, xt);
      REQUIRE(d.N.rows() == a.N.rows());
      const auto err = normwise_error_eps<double>(d.N.col(0), a.N.col(0));
      if ((a.N.col(0).array() == Rational(0)).all()) CHECK(d.N.col(0).cwiseAbs().maxCoeff() <= 1e3 * DBL_EPSILON);
      else CHECK(*err <= 1e3);
      (void)ud;
    }
  }
}

TEST_CASE("every regular point has an error figure or is counted and named with its reason") {
  const auto a = run_audit("unit_scale", 2);
  const auto s = audit::summarize(a, Basis::scaled);
  long measured = 0;
  for (const auto& p : a.points) measured += p.bases.at(Basis::scaled).engine.N.has_value();
  // The five FE nodes, where every N_j^ρ = 0 exactly (Remark 2.4), have no
  // relative figure: they are listed, with double's largest |N| there.
  REQUIRE(s.unmeasured.size() == 1);
  const auto& zero = s.unmeasured.at(audit::Unmeasured::reference_zero);
  CHECK(zero == std::vector<std::string>{"0", "1/4", "1/2", "3/4", "1"});
  CHECK(measured + static_cast<long>(zero.size()) == s.regular);
  REQUIRE(s.zero_reference_N_abs);
  CHECK(*s.zero_reference_N_abs == 0);
  const auto j = audit::to_json(a)["unmeasured_points"]["reference zero"];
  CHECK(j["count"] == 5);
  CHECK(j["x"].size() == 5);
}

TEST_CASE("on_breakpoints: phi = 0 at x_j plus-minus rho - finite everywhere - hierarchy holds") {
  const auto a = run_audit("on_breakpoints", 2);
  int edges = 0;
  for (const auto& p : a.points) {
    const auto& b = p.bases.at(Basis::scaled);
    CHECK(b.gram.regular());
    CHECK(!b.engine.breakdown);
    if (p.at.kind == "support-edge" && b.gram.card > 0) {
      ++edges;
      CHECK(b.gram.card > b.gram.positive);
    }
  }
  CHECK(edges > 0);
  const auto report = run_scene(read_scene(stiff("on_breakpoints")));
  CHECK(report.all_hold());
}

TEST_CASE("gaussian_derivatives: refused with one clear line") {
  try {
    read_scene(stiff("gaussian_derivatives"), singular_allowed);
    FAIL("accepted");
  } catch (const BadInput& e) {
    CHECK(std::string(e.what()).find("sample.derivatives") != std::string::npos);
    CHECK(std::string(e.what()).find("only C^0") != std::string::npos);
  }
}

TEST_CASE("singular_one_point: refused by default - one singular point explained by the audit") {
  CHECK_THROWS_AS(read_scene(stiff("singular_one_point")), BadInput);
  const auto a = run_audit("singular_one_point");
  const auto s = audit::summarize(a, Basis::scaled);
  CHECK(s.singular == 1);
  for (const auto& p : a.points) {
    const auto& g = p.bases.at(Basis::scaled).gram;
    if (g.regular()) continue;
    CHECK(p.at.point.x == Rational(1, 2));
    CHECK(g.card == 4);
    CHECK(g.positive == 2);
    CHECK(g.rank == 2);
    CHECK(g.singular_reason.find("Remark 2.3 (i)") != std::string::npos);
  }
  const std::string json = audit::to_json(a).dump();
  CHECK(json.find("NaN") == std::string::npos);
  CHECK(audit::to_json(a)["singular_points"].size() == 1);
  CHECK(s.goal_met);
}
