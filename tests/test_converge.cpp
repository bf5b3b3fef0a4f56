// Convergence studies (lib/converge/): the shipped scenes of
// data/scenes/converge/ reproduce their stated orders (Remark 3.3,
// Corollary 3.3) within ±0.2; the degree-m polynomial is reproduced exactly
// in rationals at every level; refinement, fits, targets and bad input.
#include "arith/errors.hpp"
#include "converge/fit.hpp"
#include "converge/interpolant.hpp"
#include "converge/refine.hpp"
#include "converge/sample.hpp"
#include "converge/settings.hpp"
#include "converge/sweep.hpp"
#include "converge/sweep_report.hpp"
#include "converge/target.hpp"
#include "core/evaluator.hpp"
#include "core/sweep_points.hpp"
#include "scene/scene.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace enrich;
using namespace enrich::converge;

namespace {
const std::string dir = ENRICH_SOURCE_DIR "/data/scenes/converge/";

SweepResult sweep(const std::string& name) {
  const ConvergeScene cs = read_converge_scene(dir + name);
  return run_sweep(cs.scene, cs.settings, nullptr);
}

// Every stated order is met within ±0.2, and the statement applies to at
// least one fit per k (a scene that states nothing would pass vacuously).
void check_stated(const SweepResult& r) {
  int stated = 0;
  for (const auto& f : r.fits) {
    if (!f.expected) continue;
    ++stated;
    INFO(r.scene << " target " << f.target << " k=" << f.k);
    REQUIRE(f.order.has_value());
    CHECK(std::abs(*f.order - *f.expected) <= 0.2);
  }
  CHECK(stated >= r.K + 1);
}
}  // namespace

TEST_CASE("Remark 3.3, h and rho together: order m+1-k, as predicted") {
  const auto r = sweep("both.toml");
  check_stated(r);
  for (const auto& f : r.fits)
    if (f.expected) {
      CHECK(f.prediction.order == *f.expected);  // the statement is Remark 3.3's, not a fitted number
      CHECK_FALSE(f.prediction.at_least);
    }
  for (const auto& l : r.levels) CHECK(l.restriction);
}

TEST_CASE("Remark 3.3, rho fixed: order p+1-k asymptotically, m+1-k on the coarse levels") {
  const auto r = sweep("h_fixed_rho.toml");
  check_stated(r);
  for (const auto& f : r.fits)
    if (f.expected) CHECK(f.prediction.order == *f.expected);
  // The transition: the first local order (h/ρ > 1) is near m+1−k = 4 for sin, k = 0.
  std::size_t sin = 0;
  while (r.settings.targets[sin] != "sin") ++sin;
  const auto first = local_order(r.parameter(r.levels[0]), r.levels[0].targets[sin].error[0],
                                 r.parameter(r.levels[1]), r.levels[1].targets[sin].error[0]);
  REQUIRE(first.has_value());
  CHECK(std::abs(*first - (r.m + 1)) <= 0.2);
}

TEST_CASE("Remark 3.3, h fixed: order q in rho") {
  const auto r = sweep("rho_fixed_h.toml");
  check_stated(r);
  for (const auto& f : r.fits)
    if (f.expected) CHECK(f.prediction.order == *f.expected);
}

TEST_CASE("Theorem 3.3, h fixed and rho below h: the error stagnates") {
  const auto r = sweep("corollary33_h_fixed.toml");
  check_stated(r);
  for (const auto& f : r.fits)
    if (f.expected) CHECK(f.prediction.order == *f.expected);
  CHECK_FALSE(r.levels.back().restriction);
}

TEST_CASE("Corollary 3.3, h/rho = 4 refined together: the bound holds and is not sharp (documented departure)") {
  const auto r = sweep("corollary33_together.toml");
  check_stated(r);
  CHECK_FALSE(r.levels.back().restriction);
  for (const auto& f : r.fits) {
    CHECK(f.prediction.at_least);
    if (f.expected) {
      REQUIRE(f.order.has_value());
      CHECK(*f.order >= f.prediction.order - 0.2);     // Corollary 3.3's bound
      CHECK(*f.expected == double(r.m + 1 - f.k));     // the homothetic order it departs to
    }
  }
}

TEST_CASE("the degree-m polynomial is reproduced exactly in rationals at every level") {
  ConvergeScene cs = read_converge_scene(dir + "both.toml");
  cs.settings.engine = *EngineSpec::parse("exact");
  cs.settings.targets = {"poly-m", "poly:2", "poly-m+1"};
  cs.settings.expected.clear();
  cs.settings.expected_targets.clear();
  cs.settings.levels = 4;
  cs.settings.per_element = 3;
  for (auto regime : {Regime::both, Regime::h, Regime::rho}) {
    cs.settings.regime = regime;
    const auto r = run_sweep(cs.scene, cs.settings, nullptr);
    CHECK(polynomials_reproduced(r));
    for (const auto& l : r.levels)
      for (int k = 0; k <= r.K; ++k) {
        CHECK(l.targets[0].exact_zero[k]);
        CHECK(l.targets[1].exact_zero[k]);
        CHECK_FALSE(l.targets[2].exact_zero[k]);  // degree m + 1 is not reproduced
        CHECK_FALSE(l.targets[0].roundoff[k]);
      }
  }
}

TEST_CASE("in double the degree-m polynomial is at round-off and left out of the fits") {
  ConvergeScene cs = read_converge_scene(dir + "both.toml");
  cs.settings.targets = {"poly-m"};
  cs.settings.expected_targets.clear();
  cs.settings.levels = 3;
  const auto r = run_sweep(cs.scene, cs.settings, nullptr);
  for (const auto& l : r.levels) CHECK(l.targets[0].roundoff[0]);
  for (const auto& f : r.fits) {
    CHECK_FALSE(f.order.has_value());
    CHECK(f.roundoff_levels == 3);
  }
}

TEST_CASE("Lemma 3.6 / Theorem 3.1 constants are bounded across levels (invariant under homothetic refinement)") {
  const auto r = sweep("both.toml");
  for (int k = 0; k <= r.K; ++k) {
    const double a0 = r.levels.front().alpha_constant[k], n0 = r.levels.front().N_constant[k];
    for (const auto& l : r.levels) {
      CHECK(std::abs(l.alpha_constant[k] / a0 - 1) < 1e-6);
      CHECK(std::abs(l.N_constant[k] / n0 - 1) < 1e-6);
    }
  }
}

TEST_CASE("refinement levels: elements, particles and rho scale as the regime says") {
  const SceneSpec base = read_converge_scene(dir + "both.toml").scene;
  const auto both = refine(base, Regime::both, 2);
  CHECK(both.vertices.size() - 1 == 4 * (base.vertices.size() - 1));
  CHECK(both.particles.size() - 1 == 4 * (base.particles.size() - 1));
  CHECK(both.rho == base.rho / 4);
  const auto h = refine(base, Regime::h, 3);
  CHECK(h.particles == base.particles);
  CHECK(h.rho == base.rho);
  CHECK(largest_gap(h.vertices) == largest_gap(base.vertices) / 8);
  const auto rho = refine(base, Regime::rho, 1);
  CHECK(rho.vertices == base.vertices);
  CHECK(largest_gap(rho.particles) == largest_gap(base.particles) / 2);
}

TEST_CASE("Corollary 3.2's restriction is decided exactly") {
  CHECK(meets_corollary32(1, 3, Rational(1, 3)));
  CHECK_FALSE(meets_corollary32(1, 3, Rational(1, 3) + Rational(1, 1000000)));
  CHECK(meets_corollary32(1, 2, Rational(1)));
  CHECK_FALSE(meets_corollary32(1, 2, Rational(1001, 1000)));
}

TEST_CASE("least-squares orders recover a known slope") {
  const std::vector<double> h{0.1, 0.05, 0.025};
  std::vector<double> e;
  for (double x : h) e.push_back(3 * std::pow(x, 2.5));
  CHECK(std::abs(*fitted_order(h, e) - 2.5) < 1e-12);
  CHECK_FALSE(fitted_order({0.1}, {1.0}).has_value());
  CHECK_FALSE(local_order(0.1, 0.0, 0.05, 1.0).has_value());
}

TEST_CASE("targets: derivatives agree with their definitions") {
  const Target p = parse_target("poly:3", 3, "t");
  Rational out[4];
  TargetAt<Rational>(p, 3)(Rational(1, 2), out);
  // u = 1 + x/2 + x²/3 + x³/4 at 1/2; u' = 1/2 + 2x/3 + 3x²/4; u'' = 2/3 + 3x/2; u''' = 3/2.
  CHECK(out[0] == Rational(1) + Rational(1, 4) + Rational(1, 12) + Rational(1, 32));
  CHECK(out[1] == Rational(1, 2) + Rational(1, 3) + Rational(3, 16));
  CHECK(out[2] == Rational(2, 3) + Rational(3, 4));
  CHECK(out[3] == Rational(3, 2));
  // atan50 and sin: central differences of the lower derivative (long double).
  for (const char* name : {"atan50", "sin", "exp"}) {
    const Target t = parse_target(name, 3, "t");
    const long double x = 0.47L, d = 1e-6L;
    long double a[3], b[3], c[3];
    const TargetAt<long double> at(t, 2);
    at(x, a);
    at(x + d, b);
    at(x - d, c);
    for (int k = 0; k < 2; ++k) {
      const long double fd = (b[k] - c[k]) / (2 * d);
      INFO(name << " k=" << k);
      CHECK(std::abs(static_cast<double>((fd - a[k + 1]) / a[k + 1])) < 1e-6);
    }
  }
}

TEST_CASE("targets: every parameter of the family, against central differences in MPFR-256") {
  // The solve's members with parameters other than converge's (k = 3/2,
  // λ = −7/4, s = 20 at x₀ = 2/5, a polynomial with signed coefficients):
  // (u^(k)(x + d) − u^(k)(x − d))/(2d) = u^(k+1)(x) + O(d²) with d = 2^-40,
  // so they agree to about 1e-24 relative; a wrong factor in one derivative
  // or a wrong parameter in the rounding of TargetAt fails by far more.
  const MpfrPrecisionScope bits(256);
  auto q = [](const Rational& r) { return ScalarTraits<Mpfr>::from_rational(r); };
  const std::vector<model::Target> family{
      model::Target::sine("sin", Rational(3, 2)), model::Target::exponential("exp", Rational(-7, 4)),
      model::Target::atan_layer("atan-layer", 20, Rational(2, 5)),
      model::Target::polynomial("polynomial", {Rational(1, 3), -2, 0, Rational(5, 7), -1})};
  const Mpfr d = ldexp(Mpfr(1), -40);
  for (const auto& u : family) {
    const int K = u.max_derivative() < 4 ? u.max_derivative() : 4;
    const model::TargetAt<Mpfr> at(u, K);
    for (const Mpfr& x : {q(Rational(3, 10)), q(Rational(41, 100))}) {
      std::vector<Mpfr> a(K + 1), b(K + 1), c(K + 1);
      at(x, a.data());
      at(x + d, b.data());
      at(x - d, c.data());
      for (int k = 0; k < K; ++k) {
        INFO(u.name() << " k=" << k);
        const Mpfr fd = (b[k] - c[k]) / (2 * d);
        CHECK(static_cast<double>(abs(fd - a[k + 1]) / (1 + abs(a[k + 1]))) < 1e-20);
      }
    }
  }
  // The closed forms at one point, so that the differences above cannot
  // agree with a consistently wrong family: sin(3π/2 · 1/3) = 1, exp(−7/4·0)
  // = 1 with slope −7/4, atan(20(2/5 − 2/5)) = 0 with slope 20.
  Mpfr v[2];
  model::TargetAt<Mpfr>(family[0], 1)(q(Rational(1, 3)), v);
  CHECK(static_cast<double>(abs(v[0] - 1)) < 1e-70);
  model::TargetAt<Mpfr>(family[1], 1)(Mpfr(0), v);
  CHECK(v[0] == 1);
  CHECK(v[1] == q(Rational(-7, 4)));
  model::TargetAt<Mpfr>(family[2], 1)(q(Rational(2, 5)), v);
  CHECK(static_cast<double>(abs(v[0])) < 1e-70);
  CHECK(static_cast<double>(abs(v[1] - 20)) < 1e-70);
  // The polynomial exactly: u″(1/2) = 2·0 + 6·(5/7)·(1/2) − 12·(1/4) in rationals.
  Rational r[3];
  model::TargetAt<Rational>(family[3], 2)(Rational(1, 2), r);
  CHECK(r[2] == Rational(15, 7) - 3);
  CHECK(family[3].degree() == 4);
}

TEST_CASE("muparser expressions: double only, value and first derivative") {
  const Target e = parse_target("expr:exp(x)", 3, "t");
  const Target s = parse_target("exp", 3, "t");
  double a[2], b[2];
  TargetAt<double>(e, 1)(0.3, a);
  TargetAt<double>(s, 1)(0.3, b);
  CHECK(a[0] == b[0]);
  CHECK(std::abs(a[1] - b[1]) < 1e-12);  // muparser's Diff: a finite difference (target.cpp)
  CHECK_THROWS_AS(parse_target("expr:sin(x", 3, "t"), BadInput);
  ConvergeScene cs = read_converge_scene(dir + "both.toml");
  cs.settings.targets = {"expr:x^5"};
  cs.settings.engine = *EngineSpec::parse("mpfr:128");
  CHECK_THROWS_AS(run_sweep(cs.scene, cs.settings, nullptr), BadInput);
}

TEST_CASE("bad input is refused with BadInput") {
  CHECK_THROWS_AS(parse_target("cos", 3, "t"), BadInput);
  CHECK_THROWS_AS(parse_converge_scene("[mesh]\ndomain=[0,1]\nelements=2\norder=1\n[particles]\nspacing=\"1/8\"\n"
                                       "dilation=\"0.45\"\nwindow=\"cubic-spline\"\n[enrichment]\nconsistency=3\n"
                                       "[converge]\nlevelz = 3\n",
                                       "inline"),
                  BadInput);
  ConvergeScene cs = read_converge_scene(dir + "both.toml");
  cs.settings.engine = *EngineSpec::parse("exact");
  cs.settings.targets = {"sin"};
  CHECK_THROWS_AS(run_sweep(cs.scene, cs.settings, nullptr), BadInput);
}

namespace {
// measure_level (the batch call, with the engine for the points it hands
// over) against the same figures computed point by point with evaluate() and
// combine(): the sample, the targets and the maxima written out again here.
template <class S>
LevelResult engine_level(const SceneSpec& spec, const std::vector<Target>& targets, int per_element) {
  using std::abs;
  const Problem<S> pb = instantiate<S>(spec);
  LevelResult out;
  out.targets.resize(targets.size());
  std::vector<S> exact(static_cast<std::size_t>(spec.K + 1));
  std::vector<std::vector<S>> err(targets.size(), std::vector<S>(spec.K + 1, S(0)));
  std::vector<S> N_sup(spec.K + 1, S(0)), alpha_sup(spec.K + 1, S(0));
  for (const auto& xq : dense_sample(spec.vertices, per_element)) {
    const S x = ScalarTraits<S>::from_rational(xq);
    const auto ev = evaluate(pb, x, spec.K, "x");
    for (int k = 0; k <= spec.K; ++k) {
      N_sup[k] = std::max(N_sup[k], S(ev.N.col(k).cwiseAbs().maxCoeff()));
      alpha_sup[k] = std::max(alpha_sup[k], S(ev.alpha[k].cwiseAbs().maxCoeff()));
    }
    for (std::size_t t = 0; t < targets.size(); ++t) {
      const auto v = combine(ev, nodal_values(pb, targets[t]));
      TargetAt<S>(targets[t], spec.K)(x, exact.data());
      for (int k = 0; k <= spec.K; ++k) err[t][k] = std::max(err[t][k], S(abs(exact[k] - v.value[k])));
    }
  }
  for (int k = 0; k <= spec.K; ++k) {
    out.N_sup.push_back(to_double(N_sup[k]));
    out.alpha_sup.push_back(to_double(alpha_sup[k]));
  }
  for (std::size_t t = 0; t < targets.size(); ++t)
    for (int k = 0; k <= spec.K; ++k) out.targets[t].error.push_back(to_double(err[t][k]));
  return out;
}
}  // namespace

TEST_CASE("a converge level on the batch call gives the engine's figures: equal in rationals, to round-off in double") {
  for (const char* name : {"both.toml", "engines_stiff.toml"}) {
    CAPTURE(name);
    const ConvergeScene cs = read_converge_scene(dir + name);
    const SceneSpec spec = refine(cs.scene, cs.settings.regime, 1);
    const std::vector<Target> targets{parse_target("poly-m+1", spec.m, "target"), parse_target("poly-m", spec.m, "target")};
    const int per_element = 7;
    LevelResult batch;
    measure_level<double>(spec, targets, per_element, batch);
    const LevelResult engine = engine_level<double>(spec, targets, per_element);
    REQUIRE(batch.points == static_cast<long>(dense_sample(spec.vertices, per_element).size()));
    for (int k = 0; k <= spec.K; ++k) {
      CAPTURE(k);
      // evaluate() is the sweep's kernel for one point, bit for bit
      // (test_fast_batch): the same N_j^ρ and α, so the same maxima.
      CHECK(batch.N_sup[k] == engine.N_sup[k]);
      CHECK(batch.alpha_sup[k] == engine.alpha_sup[k]);
      CHECK(batch.targets[0].error[k] == engine.targets[0].error[k]);
    }
  }
  const ConvergeScene cs = read_converge_scene(dir + "both.toml");
  const SceneSpec spec = refine(cs.scene, cs.settings.regime, 0);
  const std::vector<Target> targets{parse_target("poly-m+1", spec.m, "target")};
  LevelResult batch;
  measure_level<Rational>(spec, targets, 3, batch);
  const LevelResult engine = engine_level<Rational>(spec, targets, 3);
  CHECK(batch.N_sup == engine.N_sup);  // doubles rounded from equal rationals
  CHECK(batch.alpha_sup == engine.alpha_sup);
  CHECK(batch.targets[0].error == engine.targets[0].error);
}

TEST_CASE("a converge level on two threads gives the one-thread figures bit for bit") {
  const ConvergeScene cs = read_converge_scene(dir + "both.toml");
  const SceneSpec spec = refine(cs.scene, cs.settings.regime, 1);
  const std::vector<Target> targets{parse_target("sin", spec.m, "target"), parse_target("poly-m+1", spec.m, "target")};
  const int per_element = 4096;
  REQUIRE(core::sweep_parts(2, dense_sample(spec.vertices, per_element).size()) == 2);
  LevelResult one, two;
  measure_level<double>(spec, targets, per_element, one, 1);
  measure_level<double>(spec, targets, per_element, two, 2);
  CHECK(one.N_sup == two.N_sup);
  CHECK(one.alpha_sup == two.alpha_sup);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    CHECK(one.targets[t].error == two.targets[t].error);
    CHECK(one.targets[t].floor == two.targets[t].floor);
  }
}

TEST_CASE("the dense sample in double and long double is the exact sample correctly rounded, point for point") {
  const Rational third(1, 3), tiny = Rational(1) / Rational(boost::multiprecision::pow(boost::multiprecision::mpz_int(3), 40));
  const std::vector<std::vector<Rational>> meshes{
      {0, Rational(1, 4), Rational(1, 2), Rational(3, 4), 1},
      {0, third, Rational(1, 2), Rational(7, 9), 1},
      {Rational(-3, 7), Rational(1, 1000003), Rational(2, 11)},
      {0, tiny, 1},                                 // denominators beyond 2^53: the rational path
      {Rational(1000000), Rational(1000001), Rational(1000003)}};
  for (const auto& v : meshes)
    for (int n : {1, 3, 7, 4096}) {
      CAPTURE(n);
      const auto exact = dense_sample(v, n);
      const auto d = dense_sample_in<double>(v, n);
      const auto ld = dense_sample_in<long double>(v, n);
      REQUIRE(d.size() == exact.size());
      REQUIRE(ld.size() == exact.size());
      for (std::size_t i = 0; i < exact.size(); ++i) {
        CHECK(d[i] == ScalarTraits<double>::from_rational(exact[i]));
        CHECK(ld[i] == ScalarTraits<long double>::from_rational(exact[i]));
        CHECK(dense_sample_point(v, n, i) == exact[i]);
      }
    }
}
