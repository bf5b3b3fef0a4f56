// The audit's building blocks: the three bases give the same N_j^ρ exactly,
// the engine solve keeps exact results exact and plain results bit for bit
// where it does not widen, refinement keeps C^M of the scaled basis exactly.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "audit/audit_report.hpp"
#include "audit/scene_audit.hpp"
#include "core/evaluator.hpp"
#include "scene/refinement.hpp"
#include "scene/scene.hpp"

using namespace enrich;

namespace {
/// Audits read scenes whose M(x) may be singular somewhere (Remark 2.3).
const SceneOptions singular_allowed{.foreign_tables = {}, .gram_everywhere = false, .limits = {}};
const std::string unit = std::string(ENRICH_SOURCE_DIR) + "/data/scenes/p1_m3_cubic_uniform.toml";
}

TEST_CASE("N_j^rho and its derivatives are identical in the three bases - exactly") {
  const SceneSpec s = read_scene(unit);
  const auto pb = instantiate<Rational>(s);
  for (const char* xt : {"0", "1/3", "0.77", "1"}) {
    const Rational x = *parse_rational(xt);
    const auto ref = evaluate(pb, x, s.K, xt, EvalOptions{Basis::scaled, core::Factorisation::lu});
    for (Basis b : {Basis::global, Basis::legendre}) {
      const auto ev = evaluate(pb, x, s.K, xt, EvalOptions{b, core::Factorisation::lu});
      CHECK(ev.N == ref.N);
      CHECK(!(ev.gram[0] == ref.gram[0]));  // M itself does change
    }
  }
}

TEST_CASE("the exact engine gives the same values for every solve option") {
  const SceneSpec s = read_scene(unit);
  const auto pb = instantiate<Rational>(s);
  const Rational x(1, 3);
  const auto a = evaluate(pb, x, s.K, "1/3");
  const auto b = evaluate(pb, x, s.K, "1/3", EvalOptions{Basis::scaled, core::Factorisation::weighted_qr});
  CHECK(a.N == b.N);
  CHECK(a.alpha[1] == b.alpha[1]);
  CHECK(!a.extended);
}

TEST_CASE("the double engine is its plain batch-core result bit for bit where it does not widen") {
  const SceneSpec s = read_scene(unit);
  const auto pb = instantiate<double>(s);
  int plain_points = 0, widened = 0;
  for (int i = 0; i <= 40; ++i) {
    const double x = i / 40.0;
    const auto e = evaluate(pb, x, s.K, "x");
    Evaluator<double> plain(pb, s.K, core::update_default | core::update_error_bound, {},
                            core::PrecisionPolicy::plain());
    const auto& p = plain.reinit(x, "x");
    const double eta = plain.error_bound();
    CHECK(e.N.rows() == p.N.rows());
    if (e.extended) {
      ++widened;
      CHECK(eta > core::PrecisionPolicy{}.threshold);
    } else {
      ++plain_points;
      CHECK(eta <= core::PrecisionPolicy{}.threshold);
      CHECK(e.N == p.N);
      for (int k = 0; k <= s.K; ++k) CHECK(e.alpha[k] == p.alpha[k]);
    }
  }
  CHECK(plain_points > 0);
  CHECK(widened > 0);
}

TEST_CASE("homothetic refinement: C^M of the scaled basis exactly unchanged - global grows") {
  const SceneSpec s = read_scene(unit);
  audit::AuditOptions opt;
  opt.samples = 2;
  opt.refine = {1, 2, 4};
  const auto a = audit::audit_scene(s, opt);
  REQUIRE(a.levels.size() == 3);
  const Rational c1 = *a.levels[0].C_M.at(Basis::scaled);
  for (const auto& l : a.levels) CHECK(*l.C_M.at(Basis::scaled) == c1);
  CHECK(*a.levels[1].C_M.at(Basis::global) > *a.levels[0].C_M.at(Basis::global) * 10);
  CHECK(*a.levels[2].C_M.at(Basis::global) > *a.levels[1].C_M.at(Basis::global) * 10);
  const SceneSpec fine = tile(s, 2);
  CHECK(fine.rho == s.rho / 2);
  CHECK(fine.particles.size() == 2 * s.particles.size() - 1);
}

TEST_CASE("the audit points include every breakpoint kind") {
  const SceneSpec s = read_scene(unit);
  const auto pts = audit::audit_points(s, 3);
  std::set<std::string> kinds;
  for (const auto& p : pts) kinds.insert(p.kind);
  for (const char* k : {"sample", "fe-node", "support-edge", "window-break", "domain-end", "scene"})
    CHECK(kinds.count(k) == 1);
  for (std::size_t i = 1; i < pts.size(); ++i) CHECK(pts[i - 1].point.x < pts[i].point.x);
}

TEST_CASE("T in product form in every basis: plain LU on p3_m4_cubic_shifted_domain stays near kappa eps") {
  // The direct sum of (2.7) cancelled from terms of size 1 to T = O((h/ρ)^4):
  // plain LU errors of 8.1e16 ε (Legendre) and 1.9e17 ε (global) at
  // κ∞ = 2.9e6 and 3.6e12. With the product form of right_hand_side.hpp the
  // measured errors are 2.5e5 ε and 4.1e9 ε (data/reports/audit/table.txt).
  const SceneSpec s = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/p3_m4_cubic_shifted_domain.toml",
                                 singular_allowed);
  const auto a = audit::audit_scene(s, audit::AuditOptions{});
  const auto legendre = audit::summarize(a, Basis::legendre), global = audit::summarize(a, Basis::global);
  REQUIRE(legendre.err_plain_max);
  REQUIRE(global.err_plain_max);
  CHECK(*legendre.err_plain_max <= 1e6);
  CHECK(*global.err_plain_max <= 1e11);
  CHECK(*legendre.err_plain_max <= 0.2 * to_double(*legendre.kappa_max));
  CHECK(*global.err_plain_max <= 0.01 * to_double(*global.kappa_max));
}

TEST_CASE("the audit on two threads gives the same report, refinement levels and the MPFR reference included") {
  for (const char* name : {"/data/scenes/p1_m3_cubic_uniform.toml", "/data/scenes/p2_m3_gaussian.toml"}) {
    INFO(name);
    const SceneSpec s = read_scene(std::string(ENRICH_SOURCE_DIR) + name, singular_allowed);
    audit::AuditOptions opt;
    opt.samples = 2;
    opt.refine = {1, 2};
    const auto one = audit::to_json(audit::audit_scene(s, opt));
    opt.threads = 2;
    const auto two = audit::audit_scene(s, opt);
    CHECK(two.points.size() > 10);
    CHECK(audit::to_json(two) == one);
  }
}

TEST_CASE("kappa_1 equals kappa_inf exactly and kappa_2 lies within the norm equivalence, at every audit point") {
  // M(x) and M⁻¹(x) are symmetric, so their 1- and ∞-norms are equal and
  // κ₁ = κ∞ exactly; for an n×n matrix κ∞/n ≤ κ₂ ≤ n κ∞ (‖A‖₂ ≤ √n ‖A‖∞ and
  // ‖A‖∞ ≤ √n ‖A‖₂, for A and A⁻¹). Properties of the mathematics, not of
  // the code: the audit's κ₁ and κ₂ have no other check. κ₂ is a double from
  // MPFR singular values: the bounds get a margin of 1e-12 relative.
  long points = 0;
  for (const char* name : {"p1_m3_cubic_uniform", "p3_m4_cubic_shifted_domain", "p2_m4_quartic_graded_mesh"}) {
    CAPTURE(name);
    const SceneSpec s = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/" + name + ".toml", singular_allowed);
    const auto a = audit::audit_scene(s, audit::AuditOptions{});
    for (const auto& p : a.points)
      for (const auto& [basis, b] : p.bases) {
        if (!b.gram.regular()) continue;
        REQUIRE(b.gram.kappa_1);
        REQUIRE(b.gram.kappa_inf);
        REQUIRE(b.gram.kappa_2);
        CHECK(*b.gram.kappa_1 == *b.gram.kappa_inf);
        const double n = b.gram.size, k_inf = to_double(*b.gram.kappa_inf), k2 = *b.gram.kappa_2;
        CHECK(k2 >= k_inf / n * (1 - 1e-12));
        CHECK(k2 <= k_inf * n * (1 + 1e-12));
        CHECK(k2 >= 1);
        ++points;
      }
  }
  CHECK(points >= 100);
}
