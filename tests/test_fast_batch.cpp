// The evaluation core (lib/core/) in its Hankel form (what every command
// runs) against its outer-product form (BatchOptions::outer_products: M^(k)
// by outer products of P(z_j), (3.24) by dot products, LU), against
// evaluate() and against the exact golden values.
//
// Allowance: both forms compute N_j^ρ(k) within the per-value round-off
// allowance A of lib/golden/allowance.hpp (built at the point from the
// outer-product form's values and conditioning); they differ in the order
// of roundings and in the solver (unpivoted LDLᵀ of the SPD M, whose
// backward error is no worse than the GEPP bound A assumes). So
//   |batch − exact| ≤ A (+ the exact shift from rounding the inputs), and
//   |batch − outer-product form| ≤ 2 A,
// and both are checked value by value; in rationals the forms are equal.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "../verify/bench/bench_problem.hpp"
#include "arith/engine_dispatch.hpp"
#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "core/evaluation_convert.hpp"
#include "core/right_hand_side.hpp"
#include "golden/allowance.hpp"
#include "golden/golden_file.hpp"
#include "scene/rounded_scene.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <string>
#include <vector>

using namespace enrich;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> files(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  for (const auto& f : fs::directory_iterator(fs::path(ENRICH_SOURCE_DIR) / dir))
    if (f.path().extension() == ext) out.push_back(f.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/// The normwise error of a double batch's d^k N_j^ρ/dx^k at point q against
/// the exact values exact(j), j < out.count[q], of the same rounded problem,
/// in ε: max_j |δN_j^(k)| / max_j |N_j^(k)|; −1 where N^(k) = 0 (nothing to
/// compare).
template <class Exact>
double normwise_error_eps(const core::Batch& out, std::size_t q, int k, Exact&& exact) {
  Rational err(0), scale(0);
  for (int j = 0; j < out.count[q]; ++j) {
    const Rational& e = exact(j);
    err = std::max(err, Rational(abs(Rational(ScalarTraits<double>::to_rational(out.shape(q, j, k)) - e))));
    scale = std::max(scale, Rational(abs(e)));
  }
  if (scale == 0) return -1;
  return to_double(Rational(err / scale)) / std::numeric_limits<double>::epsilon();
}

int fast_K(const SceneSpec& s) { return std::min({s.K, core::max_derivative, s.window.smoothness()}); }

/// Batch vs evaluate() at `x` (in the given order), in the scalar S; returns
/// the values checked. In rationals the allowance is 0: the values are equal.
template <class S>
long check_against_evaluate(const Problem<S>& pb, const std::vector<S>& x, int K) {
  const core::BatchEvaluatorOf<S> fe(pb, K);
  core::BatchOf<S> out;
  fe.evaluate(x, out, 1);
  long checked = 0;
  // The core's other form (outer products, dot products, LU; no wider
  // re-evaluation): M^(k) and (3.24) computed independently of the Hankel form.
  Evaluator<S> direct(pb, K, core::update_default | core::update_inverse, EvalOptions{.factorisation = core::Factorisation::lu, .outer_products = true});
  for (std::size_t q = 0; q < x.size(); ++q) {
    const auto& ev = direct.reinit(x[q], "");
    const auto al = golden::point_allowances(pb, direct);
    REQUIRE(out.first[q] == ev.first_particle);
    REQUIRE(out.count[q] == ev.N.rows());
    for (int j = 0; j < ev.N.rows(); ++j)
      for (int k = 0; k <= K; ++k) {
        INFO("x = ", to_double(x[q]), ", j = ", ev.first_particle + j, ", k = ", k);
        using std::abs;
        CHECK(abs(S(out.shape(q, j, k) - ev.N(j, k))) <= 2 * al.N.allowance(j, k));
        ++checked;
      }
  }
  return checked;
}

/// The scene's sample points in S, every `step`-th one.
template <class S>
std::vector<S> points_of(const SceneSpec& scene, std::size_t step = 1) {
  std::vector<S> x;
  for (std::size_t i = 0; i < scene.points.size(); i += step) x.push_back(ScalarTraits<S>::from_rational(scene.points[i].x));
  return x;
}

/// In rationals, every object evaluate() returns (the core for one point:
/// Hankel M^(k), exact moments, Horner sums, LDLᵀ) equals the core's other
/// form (outer products of P(z_j), dot products, LU), the bounds T_bound and
/// N_bound included.
void check_core_is_direct(const Problem<Rational>& pr, const Rational& x, int K) {
  const auto core = evaluate(pr, x, K, "");
  const auto direct = evaluate(pr, x, K, "", EvalOptions{.factorisation = core::Factorisation::lu, .outer_products = true});
  REQUIRE(core.N.rows() == direct.N.rows());
  CHECK(core.first_particle == direct.first_particle);
  CHECK(core.positive_window == direct.positive_window);
  CHECK(core.N == direct.N);
  for (int k = 0; k <= K; ++k) {
    CHECK(core.gram[k] == direct.gram[k]);
    CHECK(core.T[k] == direct.T[k]);
    CHECK(core.T_bound[k] == direct.T_bound[k]);
    CHECK(core.alpha[k] == direct.alpha[k]);
  }
  CHECK(core.N_bound == direct.N_bound);
  // Both forms above build N_bound the same way; the triangle inequality
  // judges it on its own: |N_j^(k)| = |Σ_s C(k,s) ρ^(s−k) α^(s)ᵀ G_j^(k−s)|
  // ≤ Σ_s C(k,s) ρ^(s−k) |α^(s)|ᵀ |G_j^(k−s)| = N_bound(j, k), exactly.
  for (Eigen::Index j = 0; j < core.N.rows(); ++j)
    for (int k = 0; k <= K; ++k) CHECK(core.N_bound(j, k) >= abs(core.N(j, k)));
  // T^(k) and T_bound straight from right_hand_side.hpp (both forms above
  // copy them out of the kernel the same way).
  const int m1 = pr.m + 1;
  std::vector<Rational> T(static_cast<std::size_t>((K + 1) * m1)), T_bound(T.size());
  RightHandSide<Rational> rhs(pr.p(), pr.m, K, Basis::scaled);
  rhs.operator()<true>(&pr.mesh.nodes()[static_cast<std::size_t>(core.fe.first_node)], x, pr.particles.rho(), T.data(),
                       T_bound.data(), m1);
  for (int k = 0; k <= K; ++k)
    for (int a = 0; a < m1; ++a) {
      CHECK(core.T[k](a) == T[static_cast<std::size_t>(k * m1 + a)]);
      CHECK(core.T_bound[k](a) == T_bound[static_cast<std::size_t>(k * m1 + a)]);
    }
}

}  // namespace

TEST_CASE("fast batch equals evaluate() within twice the round-off allowance on the default scenes") {
  long checked = 0;
  for (const auto& path : files("data/scenes", ".toml")) {
    const SceneSpec scene = read_scene(path);
    if (scene.m > core::max_consistency) continue;
    CAPTURE(path);
    const Problem<double> pb = instantiate<double>(scene);
    std::vector<double> x = points_of<double>(scene);
    checked += check_against_evaluate(pb, x, fast_K(scene));  // ascending: shared searches
    std::reverse(x.begin(), x.end());
    checked += check_against_evaluate(pb, x, fast_K(scene));  // descending: binary searches
  }
  CHECK(checked > 1000);
}

TEST_CASE("the exact fast twin equals evaluate() in rationals, value for value, on the default scenes") {
  long checked = 0;
  for (const auto& path : files("data/scenes", ".toml")) {
    const SceneSpec scene = read_scene(path);
    if (scene.m > core::max_consistency || !scene.window.is_rational()) continue;
    CAPTURE(path);
    const Problem<Rational> pb = instantiate<Rational>(scene);
    std::vector<Rational> x = points_of<Rational>(scene, 5);
    checked += check_against_evaluate(pb, x, fast_K(scene));
    std::reverse(x.begin(), x.end());
    checked += check_against_evaluate(pb, x, fast_K(scene));
  }
  CHECK(checked > 300);
}

TEST_CASE("the MPFR fast twin at 256 bits equals evaluate() within twice the round-off allowance") {
  const MpfrPrecisionScope scope(256);
  long checked = 0;
  for (const auto& path : files("data/scenes", ".toml")) {
    const SceneSpec scene = read_scene(path);
    if (scene.m > core::max_consistency) continue;
    CAPTURE(path);
    const Problem<Mpfr> pb = instantiate<Mpfr>(scene);
    std::vector<Mpfr> x = points_of<Mpfr>(scene, 3);
    checked += check_against_evaluate(pb, x, fast_K(scene));
  }
  CHECK(checked > 300);
}

TEST_CASE("evaluate() is the batch core for one point: the sweep's values bit for bit, the outer-product form's exactly") {
  // data/scenes, data/scenes/stiff and the engine table's stiff scene, where
  // the batch takes most points through long double to float128.
  std::vector<std::string> paths = files("data/scenes", ".toml");
  const std::size_t top = paths.size();  // the rational check runs on these
  for (const auto& p : files("data/scenes/stiff", ".toml"))
    if (!p.ends_with("gaussian_derivatives.toml")) paths.push_back(p);  // refused by the reader on purpose
  paths.push_back(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/converge/engines_stiff.toml");
  SceneOptions options;
  options.gram_everywhere = false;
  long bitwise = 0, widened = 0, in_float128 = 0, exact = 0;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string& path = paths[i];
    const SceneSpec scene = read_scene(path, options);
    if (scene.m > core::max_consistency) continue;
    CAPTURE(path);
    const Problem<double> pd = instantiate<double>(scene);
    const int K = fast_K(scene);
    // Double: the sweep with the error bound, as the commands run it; a point
    // it keeps or widens itself (long double, float128) is evaluate()'s
    // value, bit for bit.
    const std::vector<double> xd = points_of<double>(scene);
    core::Batch out;
    core::BatchEvaluator(pd, K, core::BatchOptions(core::update_alpha | core::update_error_bound)).evaluate(xd, out, 1);
    for (std::size_t q = 0; q < xd.size(); ++q) {
      if (out.singular[q] || out.needs_engine[q]) continue;
      INFO("x = ", xd[q]);
      const auto ev = evaluate(pd, xd[q], K, "");
      CHECK(ev.extended == bool(out.widened[q]));
      REQUIRE(ev.N.rows() == out.count[q]);
      for (int j = 0; j < out.count[q]; ++j)
        for (int k = 0; k <= K; ++k) CHECK(ev.N(j, k) == out.shape(q, j, k));
      for (int k = 0; k <= K; ++k)
        for (int a = 0; a <= pd.m; ++a) CHECK(ev.alpha[k](a) == out.alpha_of(q, k, a));
      ++bitwise;
      widened += out.widened[q];
      in_float128 += std::isnan(out.eta[q]);  // float128, the last resort: no bound
      if (std::isnan(out.eta[q])) CHECK(out.widened[q]);
    }
    // Rationals: check_core_is_direct.
    if (i >= top || !scene.window.is_rational()) continue;
    const Problem<Rational> pr = instantiate<Rational>(scene);
    for (const Rational& x : points_of<Rational>(scene, 7)) {
      check_core_is_direct(pr, x, K);
      ++exact;
    }
  }
  MESSAGE("bit for bit: ", bitwise, " points (", widened, " widened, ", in_float128, " of them to float128); exact: ",
          exact);
  CHECK(bitwise >= 150);
  CHECK(widened >= 100);
  CHECK(in_float128 >= 20);  // measured 26
  CHECK(exact >= 30);
}

TEST_CASE("m above 12 runs on the kernel's large work space: the outer-product form's values exactly, the sweep's bit for bit") {
  // p = 2, m = 14: 15 positive windows needed, 18 at the domain ends.
  const fs::path path = fs::temp_directory_path() / "enrich_test_fast_batch_m14.toml";
  {
    std::ofstream f(path);
    f << "[mesh]\ndomain = [0, 1]\nelements = 4\norder = 2\n"
         "[particles]\nspacing = \"1/40\"\ndilation = \"0.45\"\nwindow = \"quartic-spline\"\n"
         "[enrichment]\nconsistency = 14\n[sample]\nper_element = 3\nderivatives = 2\n";
  }
  const SceneSpec scene = read_scene(path.string());
  fs::remove(path);
  REQUIRE(scene.m > 12);
  const Problem<Rational> pr = instantiate<Rational>(scene);
  long exact = 0, bitwise = 0;
  for (const Rational& x : points_of<Rational>(scene, 2)) {
    check_core_is_direct(pr, x, 2);
    ++exact;
  }
  const Problem<double> pd = instantiate<double>(scene);
  const std::vector<double> xd = points_of<double>(scene);
  core::Batch out;
  core::BatchEvaluator(pd, 2, core::BatchOptions(core::update_alpha | core::update_error_bound)).evaluate(xd, out, 1);
  // κ(M) is far beyond 1/ε there: the batch redoes every point itself, in
  // float128 on the large work space, as evaluate() does (bit for bit); its
  // values are then within 64 ε of the exact ones of the rounded problem
  // (measured: at most 8.1 ε, at x = 1, k = 2).
  const Problem<Rational> rounded = instantiate<Rational>(rounded_scene(scene, pd));
  long widened = 0;
  for (std::size_t q = 0; q < xd.size(); ++q) {
    const auto ev = evaluate(pd, xd[q], 2, "");
    REQUIRE(!out.needs_engine[q]);
    CHECK(ev.extended == bool(out.widened[q]));
    REQUIRE(ev.N.rows() == out.count[q]);
    for (int j = 0; j < out.count[q]; ++j)
      for (int k = 0; k <= 2; ++k) CHECK(ev.N(j, k) == out.shape(q, j, k));
    ++bitwise;
    if (!out.widened[q]) continue;
    const auto ref = evaluate(rounded, ScalarTraits<double>::to_rational(xd[q]), 2, "");
    REQUIRE(ref.N.rows() == ev.N.rows());
    for (int k = 0; k <= 2; ++k) {
      Rational scale(0), error(0);
      for (int j = 0; j < ref.N.rows(); ++j) {
        scale = std::max(scale, Rational(abs(ref.N(j, k))));
        error = std::max(error, Rational(abs(Rational(ScalarTraits<double>::to_rational(ev.N(j, k)) - ref.N(j, k)))));
      }
      const double ratio = scale > 0 ? to_double(error / scale) / ScalarTraits<double>::epsilon() : 0.0;
      INFO("x = ", xd[q], ", k = ", k, ", error/(ε scale) = ", ratio);
      CHECK(error <= Rational(64) * ScalarTraits<double>::to_rational(ScalarTraits<double>::epsilon()) * scale);
    }
    ++widened;
  }
  MESSAGE("m = 14: ", exact, " points exact; double: ", bitwise, " kept by the sweep (bit for bit with evaluate()), ",
          widened, " of them widened");
  CHECK(exact >= 6);
  CHECK(bitwise == static_cast<long>(xd.size()));
  CHECK(widened == bitwise);
}

TEST_CASE("the MPFR engine's evaluate() is the MPFR sweep, value for value") {
  const MpfrPrecisionScope scope(256);
  long checked = 0;
  for (const auto& name : {"p1_m3_cubic_uniform", "p1_m5_quartic_nonuniform", "p2_m3_gaussian"}) {
    const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/" + name + ".toml");
    CAPTURE(name);
    const Problem<Mpfr> pb = instantiate<Mpfr>(scene);
    const int K = fast_K(scene);
    const std::vector<Mpfr> x = points_of<Mpfr>(scene, 2);
    core::BatchOf<Mpfr> out;
    core::BatchEvaluatorOf<Mpfr>(pb, K).evaluate(x, out, 1);
    for (std::size_t q = 0; q < x.size(); ++q) {
      const auto ev = evaluate(pb, x[q], K, "");
      REQUIRE(ev.N.rows() == out.count[q]);
      for (int j = 0; j < out.count[q]; ++j)
        for (int k = 0; k <= K; ++k) CHECK(ev.N(j, k) == out.shape(q, j, k));
      ++checked;
    }
  }
  CHECK(checked > 30);
}

TEST_CASE("the twins on two threads give the one-thread values") {
  const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/p1_m3_cubic_uniform.toml");
  const MpfrPrecisionScope scope(200);
  const Problem<Mpfr> pb = instantiate<Mpfr>(scene);
  std::vector<Mpfr> x;
  for (int q = 0; q < 300; ++q) x.push_back(Mpfr(2 * q + 1) / 600);
  const core::BatchEvaluatorOf<Mpfr> fe(pb, 2);
  core::BatchOf<Mpfr> one, two;
  fe.evaluate(x, one, 1);
  fe.evaluate(x, two, 2);
  CHECK(one.N == two.N);
  CHECK(mpfr_get_prec(two.N.back().backend().data()) == static_cast<mpfr_prec_t>(mpfr_bits()));  // the values at the caller's precision
}

TEST_CASE("a pivot that is not positive is flagged per point and still gives finite values") {
  // stiff/high_order (p = 4, m = 12): κ(M) ε ≳ 1 at a few points of a fine
  // grid, where round-off makes a pivot of the SPD M^(0) non-positive; the
  // batch then solves by partial-pivoting LU and sets `pivoted`. No double
  // solver is accurate there (the exact twin and `enrich audit` are).
  SceneOptions options;
  options.gram_everywhere = false;
  const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/stiff/high_order.toml", options);
  const Problem<double> pb = instantiate<double>(scene);
  const int K = fast_K(scene);
  std::vector<double> grid;
  for (int q = 0; q <= 20000; ++q) grid.push_back(to_double(scene.a() + (scene.b() - scene.a()) * Rational(q, 20000)));
  core::Batch all;
  core::BatchEvaluator(pb, K).evaluate(grid, all, 1);
  std::vector<double> pivoted;
  for (std::size_t q = 0; q < grid.size(); ++q)
    if (all.pivoted[q]) pivoted.push_back(grid[q]);
  CHECK(pivoted.size() >= 5);
  CHECK(pivoted.size() < grid.size() / 100);
  CHECK(std::all_of(all.N.begin(), all.N.end(), [](double v) { return std::isfinite(v); }));
  // A property of the point's own M(x), not of the other points in its block.
  core::Batch again;
  core::BatchEvaluator(pb, K).evaluate(pivoted, again, 1);
  CHECK(std::all_of(again.pivoted.begin(), again.pivoted.begin() + static_cast<long>(pivoted.size()),
                    [](unsigned char f) { return f == 1; }));
}

TEST_CASE("fast batch on two threads gives the one-thread values bit for bit") {
  const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/p1_m3_cubic_uniform.toml");
  const Problem<double> pb = instantiate<double>(scene);
  std::vector<double> x;
  for (int q = 0; q < 5000; ++q) x.push_back((q + 0.5) / 5000.0);
  const core::BatchEvaluator fe(pb, 1);
  core::Batch one, two;
  fe.evaluate(x, one, 1);
  fe.evaluate(x, two, 2);
  CHECK(one.first == two.first);
  CHECK(one.count == two.count);
  CHECK(one.N == two.N);
}

TEST_CASE("fast batch passes the golden values (data/golden) within the double allowances") {
  long checked = 0;
  for (const auto& path : files("data/golden", ".json")) {
    const golden::GoldenFile g = golden::read_golden(path);
    CAPTURE(path);
    if (g.problem.contains("dimension")) continue;  // a point cloud: no batch (golden_check_double)
    const SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/" + g.scene);
    if (scene.per_target()) continue;  // evaluated point by point: the batch refuses it (test_target_support)
    if (!scene.window.is_rational()) continue;  // MPFR reference values, no rational twin: golden_check_double
    const Problem<double> pb = instantiate<double>(scene);
    const Problem<Rational> rounded = instantiate<Rational>(rounded_scene(scene, pb));
    const int K = fast_K(scene);
    std::vector<double> x;
    for (const auto& pt : g.points) x.push_back(ScalarTraits<double>::from_rational(pt.x));
    const core::BatchEvaluator fe(pb, K);
    core::Batch out;
    fe.evaluate(x, out, 1);
    Evaluator<double> point(pb, K, core::update_default | core::update_inverse);
    for (std::size_t q = 0; q < x.size(); ++q) {
      point.reinit(x[q], "");
      const auto al = golden::point_allowances(pb, point);
      const auto shifted = evaluate(rounded, ScalarTraits<double>::to_rational(x[q]), K, "");
      for (const auto& v : g.points[q].values) {
        if (v.quantity != "N_rho" || v.indices[1] > K) continue;
        const int j = v.indices[0] - out.first[q], k = v.indices[1];
        REQUIRE(j >= 0);
        REQUIRE(j < out.count[q]);
        const Rational shift = abs(Rational(shifted.N(j, k) - v.exact));
        const Rational error = abs(Rational(ScalarTraits<double>::to_rational(out.shape(q, j, k)) - v.exact));
        INFO("x = ", x[q], ", j = ", v.indices[0], ", k = ", k);
        CHECK(error <= ScalarTraits<double>::to_rational(al.N.allowance(j, k)) + shift);
        ++checked;
      }
    }
  }
  CHECK(checked > 100);
}

TEST_CASE("fast batch refuses what it does not cover; a singular M(x) is a status of its point alone") {
  SceneSpec scene = read_scene(std::string(ENRICH_SOURCE_DIR) + "/data/scenes/p1_m3_cubic_uniform.toml");
  const Problem<double> pb = instantiate<double>(scene);
  CHECK_THROWS_AS(core::BatchEvaluator(pb, 3), BadInput);
  // Particles 0, 1/16, …, 1/2, none in (1/2, 1]: with ρ = 0.2 and m = 3 the
  // points beyond about 0.51 see fewer than 4 positive windows.
  std::vector<double> xs;
  for (int j = 0; j <= 8; ++j) xs.push_back(j / 16.0);
  Problem<double> gap = pb;
  gap.particles = Particles<double>(xs, 0.2);
  const std::vector<double> x{0.1, 0.2, 0.3, 0.6, 0.4, 0.9, 0.45};  // two singular among five regular, across lanes
  int widened_apart = 0;
  // Every scalar's batch (the lanes of hardware floats, the exact path) and every option.
  auto check = [&](auto tag, bool bound) {
    using S = typename decltype(tag)::type;
    Problem<S> p = instantiate<S>(scene);
    std::vector<S> sx;
    for (double v : xs) sx.push_back(S(v));
    p.particles = Particles<S>(sx, S(0.2));
    std::vector<S> sxq;
    for (double v : x) sxq.push_back(S(v));
    const core::BatchEvaluatorOf<S> fe(p, 1, core::BatchOptions(bound ? core::update_alpha | core::update_error_bound : core::update_alpha));
    core::BatchOf<S> out;
    fe.evaluate(sxq, out, 1);
    for (std::size_t q = 0; q < x.size(); ++q) {
      INFO("x = " << x[q]);
      const bool singular = x[q] > 0.5;
      CHECK(bool(out.singular[q]) == singular);
      if (singular) {
        CHECK(out.count[q] == 0);
        CHECK_THROWS_AS(evaluate(p, sxq[q], 1, "x"), SingularGram);
        continue;
      }
      const auto ev = evaluate(p, sxq[q], 1, "x");
      REQUIRE(out.count[q] == ev.N.rows());
      // evaluate() is the batch's kernel for one point: the same values bit for
      // bit (equal in rationals) wherever both take the point from the same
      // arithmetic, that is unless evaluate() widened a point that the batch
      // without its bound keeps in double (none here: counted below).
      if (!bound && ev.extended) {
        ++widened_apart;
        continue;
      }
      for (int j = 0; j < out.count[q]; ++j)
        for (int k = 0; k <= 1; ++k) CHECK(out.shape(q, j, k) == ev.N(j, k));
    }
  };
  check(ScalarTag<double>{}, false);
  check(ScalarTag<double>{}, true);
  check(ScalarTag<Rational>{}, false);
  CHECK(widened_apart == 0);
}

TEST_CASE("the batch's running-error bound η certifies the points it keeps, on data/scenes and data/scenes/stiff") {
  // Where η ≤ the policy's threshold (needs_engine = 0, in double or after the
  // batch's own widening to long double) the batch's N_j^ρ(k) are within a
  // small multiple of η ε of the exact values of the same rounded problem,
  // normwise per k (‖δN^(k)‖∞ / ‖N^(k)‖∞, the audit's measure); where the
  // batch kept float128's values (no bound) within ε; elsewhere the commands
  // redo the point with evaluate().
  SceneOptions options;
  options.gram_everywhere = false;
  std::vector<std::string> paths = files("data/scenes", ".toml");
  for (const auto& p : files("data/scenes/stiff", ".toml")) paths.push_back(p);
  long kept = 0, widened = 0, in_float128 = 0, handed_over = 0;
  double worst_ratio = 0, worst_quad = 0;
  for (const auto& path : paths) {
    if (path.ends_with("gaussian_derivatives.toml")) continue;  // refused by the reader on purpose
    const SceneSpec scene = read_scene(path, options);
    if (scene.m > core::max_consistency || !scene.window.is_rational()) continue;
    CAPTURE(path);
    const Problem<double> pb = instantiate<double>(scene);
    const Problem<Rational> rounded = instantiate<Rational>(rounded_scene(scene, pb));
    const int K = fast_K(scene);
    const std::vector<double> x = points_of<double>(scene);
    const core::BatchEvaluator fe(pb, K, core::BatchOptions(core::update_error_bound));
    core::Batch out;
    for (std::size_t i = 0; i < x.size(); ++i) {
      fe.evaluate(std::span<const double>(&x[i], 1), out, 1);
      if (out.singular[0]) continue;  // stiff/singular_one_point: M(x) singular there
      const std::size_t q = 0;
      if (out.needs_engine[q]) {
        ++handed_over;
        continue;
      }
      // Kept from float128, the last resort, without a bound (eta NaN), or with η.
      const bool quad = std::isnan(out.eta[q]);
      if (quad) {
        CHECK(out.widened[q]);
      } else {
        REQUIRE(out.eta[q] >= 0);
        CHECK(out.eta[q] <= core::PrecisionPolicy{}.threshold);
      }
      widened += out.widened[q];
      in_float128 += quad;
      const auto ex = evaluate(rounded, ScalarTraits<double>::to_rational(x[i]), K, "");
      if (out.count[q] != ex.N.rows() || out.first[q] != ex.first_particle) continue;  // I_x^ρ moved on rounding
      for (int k = 0; k <= K; ++k) {
        const double err_eps = normwise_error_eps(out, q, k, [&](int j) -> const Rational& { return ex.N(j, k); });
        if (err_eps < 0) continue;
        INFO("x = ", x[i], ", k = ", k, ", error ", err_eps, " ε, η = ", out.eta[q]);
        if (quad) {  // float128's values rounded into double: measured 1.0 ε at most
          CHECK(err_eps <= 1);
          worst_quad = std::max(worst_quad, err_eps);
        } else {
          CHECK(err_eps <= 4 * out.eta[q] + 1);
          worst_ratio = std::max(worst_ratio, err_eps / (out.eta[q] + 1));
        }
      }
      ++kept;
    }
  }
  MESSAGE("kept ", kept, " (", widened, " of them widened, ", in_float128, " to float128), handed over ", handed_over,
          ", largest error/(η + 1) ", worst_ratio, ", largest float128 error ", std::to_string(worst_quad), " ε");
  CHECK(kept >= 100);   // measured 219, 134 of them widened, 26 of those to float128
  CHECK(widened >= 50);
  CHECK(in_float128 >= 20);
  CHECK(handed_over == 0);  // the batch takes every point of these scenes itself
  CHECK(worst_ratio <= 1);  // measured 0.42: η bounds the error with room to spare
}

TEST_CASE("the running-error bound keeps most points from double, and still bounds their error") {
  // The benchmark's problem (verify/bench/bench_problem.hpp: p = 1, m = 3, 64
  // elements, particle spacing 1/128, ρ = 3.5 spacings), 4000 points.
  // K = 2: the batch redoes 338 of them in long double (the bound's earlier
  // form, with absolute values at every step of the recursion, redid 2872:
  // 72 %). K = 0, where the kernel tries cheap_error_bound first: 32. On the
  // points it keeps, the error against the exact values of the same rounded
  // problem is at most 0.54 (η + 1) at K = 2 and 0.37 (η + 1) at K = 0
  // (normwise per k, as above).
  const bench::ProblemSpec spec;
  const Problem<double> pb = bench::make_problem<double>(spec);
  const Problem<Rational> pe = bench::make_problem<Rational>(spec);
  const std::vector<double> x = bench::make_points<double>(4000);
  std::vector<Rational> xe;
  for (double v : x) xe.push_back(ScalarTraits<double>::to_rational(v));
  for (const int K : {0, 2}) {
    CAPTURE(K);
    const core::BatchEvaluator fe(pb, K, core::BatchOptions(core::update_error_bound));
    const core::BatchEvaluatorOf<Rational> ee(pe, K);
    core::Batch out;
    core::BatchOf<Rational> exact;
    fe.evaluate(x, out, 1);
    ee.evaluate(xe, exact, 1);
    long redone = 0;
    double worst_ratio = 0;
    for (std::size_t q = 0; q < x.size(); ++q) {
      REQUIRE(!out.singular[q]);
      REQUIRE(out.count[q] == exact.count[q]);
      if (out.widened[q] || out.needs_engine[q]) {
        ++redone;
        continue;
      }
      for (int k = 0; k <= K; ++k) {
        const double err_eps =
            normwise_error_eps(out, q, k, [&](int j) -> const Rational& { return exact.shape(q, j, k); });
        if (err_eps < 0) continue;
        worst_ratio = std::max(worst_ratio, err_eps / (out.eta[q] + 1));
      }
    }
    MESSAGE("K = ", K, ": redone ", redone, " of ", x.size(), ", largest error/(η + 1) ", worst_ratio);
    CHECK(redone <= (K == 2 ? 400 : 40));          // measured 338 and 32
    CHECK(worst_ratio <= (K == 2 ? 0.6 : 0.41));  // measured 0.539 and 0.364
  }
}

TEST_CASE("the running-error bound is the first-order quantity it states, recomputed in rationals") {
  // At every fourth point of the benchmark's problem (K = 1 and 2), η
  // recomputed from the kernel's own M^(k), T_bound, α^(k) and N
  // (BatchOptions::details, evaluate_range: no widening) in rationals: the
  // residual bounds, the adjoint vectors λ_s of each k by their own
  // recursion (the kernel takes them as C(k,s) μ_(k−s)) with the exact M⁻¹,
  // and G_j^(r) from the window's exact derivatives at the kernel's
  // z_j = (x − x_j)/ρ. The kernel tries the cheaper bound first (μ_r
  // through the matrices B_(r,v), absolute values before the sum over the
  // neighbours), recomputed here from its definition, and keeps it where it
  // is within the policy's threshold: η is that bound there and error_bound's
  // elsewhere, and the cheaper one is never below error_bound's. The
  // kernel's μ and B come from its computed M⁻¹ (relative error about κ ε):
  // the two agree within 10⁻⁹ relative (measured 6e-14 at K = 2, 4e-14 at
  // K = 1, for either bound; of the 1 000 points compared, the cheaper bound
  // is kept at 708 at K = 2 and 728 at K = 1, error_bound's at the others).
  const bench::ProblemSpec spec;
  const Problem<double> pb = bench::make_problem<double>(spec);
  const std::vector<double> x = bench::make_points<double>(4000);
  for (const int K : {1, 2}) {
    CAPTURE(K);
    const core::BatchEvaluator fe(pb, K, core::BatchOptions(core::update_alpha | core::update_error_bound | core::update_gram));
    core::Batch out;
    fe.evaluate(x, out, 1);                            // sizes `out`
    fe.evaluate_range(x.data(), 0, x.size(), out);     // the kernel's values, none widened
    const int m1 = pb.m + 1;
    auto exact = [](double v) { return ScalarTraits<double>::to_rational(v); };
    const Rational rho = exact(pb.particles.rho());
    long compared = 0, by_cheap = 0, by_full = 0;
    double worst = 0;
    for (std::size_t q = 0; q < x.size(); ++q) {
      if (q % 4 != 0) continue;
      ++compared;
      std::vector<Matrix<Rational>> M(K + 1, Matrix<Rational>(m1, m1));
      for (int k = 0; k <= K; ++k)
        for (int a = 0; a < m1; ++a)
          for (int b = 0; b < m1; ++b) M[k](a, b) = exact(out.gram[out.gram_index(q, k, a, b)]);
      const Matrix<Rational> inv = Eigen::PartialPivLU<Matrix<Rational>>(M[0]).inverse();
      auto alpha = [&](int k, int a) { return exact(out.alpha_of(q, k, a)); };
      // res^(k) = T_bound^(k) + |M| |α^(k)| + Σ_{s<k} C(k,s) |M^(k−s)| |α^(s)|
      std::vector<std::vector<Rational>> res(K + 1, std::vector<Rational>(m1));
      for (int k = 0; k <= K; ++k)
        for (int a = 0; a < m1; ++a) {
          Rational t = exact(out.T_bound[out.alpha_index(q, k, a)]);
          for (int s = 0; s <= k; ++s)
            for (int b = 0; b < m1; ++b)
              t += Rational(s == k ? 1 : binom(k, s)) * abs(M[k - s](a, b)) * abs(alpha(s, b));
          res[k][a] = t;
        }
      // μ_r = Σ_{v≤r} B_(r,v) G^(v): B_(r,r) = ρ^(−r) M⁻¹, B_(r,v) = −Σ_w C(r,w) M⁻¹ M^(w) B_(r−w,v)
      std::vector<std::vector<Matrix<Rational>>> B(K + 1, std::vector<Matrix<Rational>>(K + 1));
      for (int r = 0; r <= K; ++r) {
        Rational scale_r(1);
        for (int e = 0; e < r; ++e) scale_r /= rho;
        B[r][r] = scale_r * inv;
        for (int v = r - 1; v >= 0; --v) {
          B[r][v] = Matrix<Rational>::Zero(m1, m1);
          for (int w = 1; w <= r - v; ++w) B[r][v] -= Rational(binom(r, w)) * (inv * (M[w] * B[r - w][v]));
        }
      }
      Rational eta(0), eta_cheap(0);
      for (int k = 0; k <= K; ++k) {
        Rational scale(0), worst_d(0), worst_cheap(0);
        for (int j = 0; j < out.count[q]; ++j) scale = std::max(scale, Rational(abs(exact(out.shape(q, j, k)))));
        if (scale == 0) continue;
        for (int j = 0; j < out.count[q]; ++j) {
          const double zd = (x[q] - pb.particles.position(out.first[q] + j)) / pb.particles.rho();
          const Rational z = exact(zd);
          std::vector<Rational> phi(K + 1);
          pb.window.derivatives(z, K, phi.data());
          // G_j^(r)_a = Σ_t C(r,t) φ^(r−t)(z_j) (a)_t z_j^(a−t), and its termwise |·|
          std::vector<Vector<Rational>> G(K + 1, Vector<Rational>(m1)), Gabs(K + 1, Vector<Rational>(m1));
          for (int r = 0; r <= k; ++r)
            for (int a = 0; a < m1; ++a) {
              G[r](a) = Gabs[r](a) = 0;
              for (int t = 0; t <= std::min(r, a); ++t) {
                Rational term = Rational(binom(r, t) * falling(a, t)) * phi[static_cast<std::size_t>(r - t)];
                for (int e = 0; e < a - t; ++e) term *= z;
                G[r](a) += term;
                Gabs[r](a) += abs(term);
              }
            }
          auto coef = [&](int s) {  // C(k,s) ρ^(s−k)
            Rational c(binom(k, s));
            for (int e = s; e < k; ++e) c /= rho;
            return c;
          };
          std::vector<Vector<Rational>> lambda(K + 1);
          Rational d(0);
          for (int s = k; s >= 0; --s) {
            Vector<Rational> rhs = coef(s) * G[k - s];
            for (int u = s + 1; u <= k; ++u) rhs -= Rational(binom(u, s)) * (M[u - s] * lambda[u]);
            lambda[s] = inv * rhs;
            for (int a = 0; a < m1; ++a) d += abs(lambda[s](a)) * res[s][a] + coef(s) * abs(alpha(s, a)) * Gabs[k - s](a);
          }
          worst_d = std::max(worst_d, d);
          // Σ_{v≤k} Gabs^(v)ᵀ e_(k,v), e_(k,v) = Σ_{s≤k−v} C(k,s) |B_(k−s,v)|ᵀ res^(s) + C(k,k−v) ρ^(−v) |α^(k−v)|
          Rational dc(0);
          for (int v = 0; v <= k; ++v)
            for (int b = 0; b < m1; ++b) {
              Rational e_b = coef(k - v) * abs(alpha(k - v, b));
              for (int s = 0; s <= k - v; ++s)
                for (int a = 0; a < m1; ++a) e_b += Rational(binom(k, s)) * abs(B[k - s][v](a, b)) * res[s][a];
              dc += Gabs[v](b) * e_b;
            }
          worst_cheap = std::max(worst_cheap, dc);
        }
        eta = std::max(eta, Rational(worst_d / scale));
        eta_cheap = std::max(eta_cheap, Rational(worst_cheap / scale));
      }
      CHECK(eta_cheap >= eta);
      const double cheap = to_double(eta_cheap), threshold = core::PrecisionPolicy{}.threshold;
      if (std::abs(cheap / threshold - 1) < 1e-6) continue;  // either bound may be the kernel's
      const bool kept_cheap = cheap < threshold;
      (kept_cheap ? by_cheap : by_full) += 1;
      worst = std::max(worst, std::abs(out.eta[q] / to_double(kept_cheap ? eta_cheap : eta) - 1));
    }
    MESSAGE("K = ", K, ": ", compared, " points, η from the cheaper bound at ", by_cheap, ", from error_bound at ",
            by_full, "; largest relative difference ", worst);
    CHECK(compared == 1000);
    CHECK(by_cheap >= 690);  // measured 708 (K = 2) and 728 (K = 1)
    CHECK(by_full >= 250);   // measured 292 and 272
    CHECK(worst <= 1e-9);
  }
}
