// A per-target support (scene fields `target_factor`, `target_neighbour`):
// at each x the one dilation ε(x) = c · d_k(x). Its values and diffuse
// coefficients against the direct MLS of direct_mls.hpp with ρ = ε(x) taken
// from a brute-force sort of the distances (exact in rationals, double and
// MPFR within round-off), ε(x) and its one-sided slopes against the sort at
// every point and every tie, the true derivatives d^k N_j/dx^k (k ≤ 2, from
// the right at a kink of ε) against one-sided differences of the direct MLS
// in rationals, and the refusals (enriched mode, c ≤ 1, k ≤ m, the batch
// sweeps).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "core/batch_evaluator.hpp"
#include "core/evaluator.hpp"
#include "core/sweep_points.hpp"
#include "direct_mls.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <string>
#include <vector>

using namespace enrich;

namespace {

const char* positions = R"(["0", "1/16", "3/16", "5/16", "3/8", "1/2", "5/8", "3/4", "13/16", "15/16", "1"])";

std::string scene_text(const std::string& support_lines, const std::string& window, int m,
                       const std::string& extra = "", const std::string& mode = "mls") {
  return std::string("[mesh]\ndomain = [0, 1]\nelements = 4\norder = 1\n[particles]\npositions = ") + positions + "\n" +
         support_lines + "\nwindow = \"" + window + "\"\n[enrichment]\nmode = \"" + mode +
         "\"\nconsistency = " + std::to_string(m) + "\n[sample]\npoints = [\"0\"]\n" + extra;
}

/// c times the k-th smallest |x − x_j|, by sorting.
Rational brute_support(const SceneSpec& s, const Rational& x) {
  std::vector<Rational> d;
  for (const auto& xj : s.particles) d.push_back(abs(Rational(x - xj)));
  std::sort(d.begin(), d.end());
  return s.target_factor * d[static_cast<std::size_t>(s.target_neighbour - 1)];
}

/// The slope of d_k at x from one side, by sorting (distance, slope): a
/// particle left of x moves away as x grows (+1), one right of it comes
/// nearer (−1), one at x moves away on either side (+1 from the right, −1
/// from the left); at equal distance the one nearer just beside x comes
/// first (from the right: the right-hand one).
int brute_slope(const SceneSpec& s, const Rational& x, int k, bool from_right) {
  std::vector<std::pair<Rational, int>> d;
  for (const auto& xj : s.particles) {
    const int slope = (from_right ? xj <= x : xj < x) ? 1 : -1;
    d.emplace_back(abs(Rational(x - xj)), from_right ? slope : -slope);
  }
  std::sort(d.begin(), d.end());
  const int key = d[static_cast<std::size_t>(k - 1)].second;
  return from_right ? key : -key;
}

/// Every midpoint of two particles (where the k-th nearest changes) and the 1/64 grid.
std::vector<Rational> points(const SceneSpec& s) {
  std::vector<Rational> xs;
  for (int i = 0; i <= 64; ++i) xs.emplace_back(i, 64);
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t j = i + 1; j < s.particles.size(); ++j) xs.push_back((s.particles[i] + s.particles[j]) / 2);
  return xs;
}

template <class S>
long against_direct(const SceneSpec& scene, double tolerance) {
  const Problem<S> pb = instantiate<S>(scene);
  REQUIRE(pb.particles.per_target());
  Evaluator<S> ev(pb, 0, core::update_alpha);
  long compared = 0;
  for (const auto& x : points(scene)) {
    CAPTURE(x);
    const S xs = ScalarTraits<S>::from_rational(x);
    const Rational eps = brute_support(scene, x);
    if constexpr (is_exact_v<S>) CHECK(pb.particles.support_at(xs) == eps);
    const auto& got = ev.reinit(xs, rational_string(x));
    const auto d = test::direct_mls(scene.window, scene.particles, std::vector<Rational>(scene.particles.size(), eps),
                                    eps, scene.m, x, 0);
    REQUIRE(static_cast<long>(d.index.size()) == got.N.rows());
    for (std::size_t i = 0; i < d.index.size(); ++i) {
      REQUIRE(got.first_particle + static_cast<int>(i) == d.index[i]);
      const Rational value = ScalarTraits<S>::to_rational(got.N(static_cast<int>(i), 0));
      if constexpr (is_exact_v<S>)
        CHECK(value == d.N[i]);
      else
        CHECK(to_double(Rational(abs(Rational(value - d.N[i])))) <= tolerance * (1 + to_double(Rational(abs(d.N[i])))));
      ++compared;
    }
  }
  return compared;
}

}  // namespace

TEST_CASE("per-target support: ε(x) and the values equal the direct MLS with ρ = ε(x), exact, double and MPFR") {
  for (const char* window : {"wendland-c2", "cubic-spline"}) {
    CAPTURE(window);
    const SceneSpec scene = parse_scene(scene_text("target_factor = \"5/4\"\ntarget_neighbour = 4", window, 2), "target");
    CHECK(against_direct<Rational>(scene, 0) > 500);
    // κ∞(M) stays below 10⁴ (k = 4 nearest inside 5/4 of their distance):
    // 10⁻¹¹ is 5·10⁴ ε, far below a support off by one neighbour.
    against_direct<double>(scene, 1e-11);
    const MpfrPrecisionScope scope(128);
    against_direct<Mpfr>(scene, 1e-30);
  }
}

TEST_CASE("per-target support: the diffuse coefficients are those of the one-ρ problem at ε(x)") {
  const SceneSpec scene = parse_scene(scene_text("target_factor = \"3/2\"\ntarget_neighbour = 5", "cubic-spline", 2), "target");
  const Problem<Rational> pb = instantiate<Rational>(scene);
  for (int k = 0; k <= 2; ++k) {
    EvalOptions options;
    options.diffuse = k;
    Evaluator<Rational> target(pb, 0, core::update_alpha, options);
    for (const auto& x : points(scene)) {
      SceneSpec one = scene;
      one.target_factor = 0;
      one.target_neighbour = 0;
      one.rho = brute_support(scene, x);
      const auto want = evaluate(instantiate<Rational>(one), x, 0, "x", options);
      const auto& got = target.reinit(x, "x");
      REQUIRE(got.N.rows() == want.N.rows());
      CHECK(got.N == want.N);
    }
  }
}

// The commands' sweep (plot, converge-engines, Python's arrays) takes a
// per-target support point by point through the point evaluator: its values
// are those of evaluate() at each point, bit for bit, on two threads too.
TEST_CASE("per-target support: the commands' sweep gives evaluate()'s values at every point") {
  const SceneSpec scene = parse_scene(scene_text("target_factor = \"3/2\"\ntarget_neighbour = 4", "wendland-c4", 2,
                                                 "derivatives = 2\n"), "target");
  const Problem<double> pb = instantiate<double>(scene);
  std::vector<double> xs;
  for (int i = 0; i <= 9000; ++i) xs.push_back(i / 9000.0);
  const int stride = core::sweep_stride<double>(pb, 2, xs);
  CHECK(stride >= 5);
  long visited = 0;
  std::vector<int> seen(xs.size(), 0);  // written by the part that owns point i: no doctest macro on the threads
  core::sweep_points<double>(
      pb, 2, std::span<const double>(xs), [](std::size_t) { return std::string("x"); },
      [&](int, std::size_t i, const core::PointValues<double>& v) {
        const auto want = evaluate(pb, xs[i], 2, "x");
        seen[i] = v.first_particle() == want.first_particle && v.count() == want.N.rows() && v.count() <= stride;
        for (int j = 0; seen[i] && j < v.count(); ++j)
          for (int k = 0; k <= 2; ++k) seen[i] = seen[i] && v.N(j, k) == want.N(j, k);
      },
      2);
  for (int s : seen) visited += s;
  CHECK(visited == static_cast<long>(xs.size()));
}

TEST_CASE("per-target support: bad fields and the commands that sweep with one support are refused") {
  auto field_of = [](const std::string& text) -> std::string {
    try {
      const SceneSpec s = parse_scene(text, "bad");
      const Problem<double> pb = instantiate<double>(s);
      core::BatchEvaluatorOf<double> batch(pb, 0);
    } catch (const BadInput& e) {
      return e.field;
    }
    return "(accepted)";
  };
  const std::string ok = "target_factor = \"5/4\"\ntarget_neighbour = 4";
  CHECK(field_of(scene_text(ok, "wendland-c2", 2)) == "particles.target_factor");  // the batch sweep
  CHECK(field_of(scene_text(ok, "wendland-c2", 2, "", "enriched")) == "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = 1\ntarget_neighbour = 4", "wendland-c2", 2)) == "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = \"1/2\"\ntarget_neighbour = 4", "gaussian", 2, "[window]\nshifted = false\n")) ==
        "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = 1\ntarget_neighbour = 4", "gaussian", 2)) == "bad: particles.target_factor");  // shifted: 0 at the edge
  CHECK(field_of(scene_text("target_factor = 1\ntarget_neighbour = 4", "gaussian", 2, "[window]\nshifted = false\nsupport = \"open\"\n")) ==
        "bad: particles.target_factor");
  CHECK(field_of(scene_text("target_factor = 2\ntarget_neighbour = 2", "wendland-c2", 2)) == "bad: particles.target_neighbour");
  CHECK(field_of(scene_text("target_factor = 2", "wendland-c2", 2)) == "bad: particles.target_neighbour");
  CHECK(field_of(scene_text(ok + "\ndilation = \"1/4\"", "wendland-c2", 2)) == "bad: particles");
}

// Medusa's convention: the k nearest particles, scaled to the farthest of
// them (c = 1), a Gaussian that is positive on the closed edge. Off the
// kinks exactly k particles are in I_x, each with φ > 0 (the k-th on the
// edge), and they reproduce the quadratics (Σ_j (x_j − x)^r N_j = δ_r0,
// r ≤ 2) in MPFR-160 to 10⁻⁴⁰.
TEST_CASE("per-target support: c = 1 with a Gaussian cut at the edge weighs the k nearest, the k-th on the edge") {
  const SceneSpec scene = parse_scene(scene_text("target_factor = 1\ntarget_neighbour = 4", "gaussian", 2,
                                                 "[window]\ndecay = 2\nshifted = false\n"), "medusa");
  const MpfrPrecisionScope scope(160);
  const Problem<Mpfr> pb = instantiate<Mpfr>(scene);
  Evaluator<Mpfr> ev(pb, 0, core::update_alpha);
  int compared = 0;
  for (int i = 1; i < 64; i += 2) {
    const Rational x(i, 64);
    CAPTURE(x);
    const Mpfr xs = ScalarTraits<Mpfr>::from_rational(x);
    const auto& got = ev.reinit(xs, rational_string(x));
    if (pb.particles.support_near(xs).kink()) continue;
    CHECK(ScalarTraits<Mpfr>::to_rational(pb.particles.support_at(xs)) == brute_support(scene, x));
    CHECK(got.N.rows() == 4);
    CHECK(got.positive_window == 4);
    for (int r = 0; r <= 2; ++r) {
      Mpfr sum(0);
      for (int j = 0; j < got.N.rows(); ++j) sum += pow(Mpfr(pb.particles.position(got.first_particle + j) - xs), r) * got.N(j, 0);
      CHECK(abs(Mpfr(sum - (r == 0 ? 1 : 0))) < Mpfr(1e-40));
    }
    ++compared;
  }
  CHECK(compared > 20);
}

TEST_CASE("per-target support: d_k(x) and its one-sided slopes equal the sorted distances, at every tie") {
  const SceneSpec scene = parse_scene(scene_text("target_factor = \"5/4\"\ntarget_neighbour = 4", "wendland-c2", 2), "target");
  int kinks = 0;
  for (const auto& x : points(scene))
    for (int k = 1; k <= static_cast<int>(scene.particles.size()); ++k) {
      CAPTURE(x);
      CAPTURE(k);
      const auto at = kth_nearest(scene.particles, x, k);
      SceneSpec one = scene;
      one.target_factor = 1;
      one.target_neighbour = k;
      CHECK(at.distance == brute_support(one, x));
      CHECK(at.slope_right == brute_slope(scene, x, k, true));
      CHECK(at.slope_left == brute_slope(scene, x, k, false));
      kinks += at.kink();
    }
  CHECK(kinks > 40);  // the midpoints of pairs are kinks of some d_k
}

// Forward differences of the direct MLS at x, x + h, x + 2h, x + 3h (ε at
// each from the sort): N′ ≈ (−3N₀ + 4N₁ − N₂)/(2h), N″ ≈ (2N₀ − 5N₁ + 4N₂ −
// N₃)/h², both O(h) or better on the piece right of x; in rationals there is
// no cancellation, so h = 2⁻⁴⁰ leaves errors near 10⁻¹¹ relative (where
// N‴ jumps, at x = x_j) and the tolerance 10⁻⁹ is far below the error of a
// window derivative that ignored the moving support (relative 1/c and more).
TEST_CASE("per-target support: true derivatives to order 2 equal differences of the direct MLS, from the right") {
  for (const char* window : {"wendland-c4", "wendland-c2"}) {
    CAPTURE(window);
    const SceneSpec scene = parse_scene(scene_text("target_factor = \"3/2\"\ntarget_neighbour = 4", window, 2,
                                                   "derivatives = 2\n"), "target");
    const Problem<Rational> pb = instantiate<Rational>(scene);
    Evaluator<Rational> ev(pb, 2, core::update_alpha);
    const Rational step = Rational(1) / Rational(1099511627776LL);  // 2⁻⁴⁰
    long compared = 0, moving = 0;
    for (const auto& x : points(scene)) {
      if (x + 3 * step > 1) continue;
      CAPTURE(x);
      const auto& got = ev.reinit(x, rational_string(x));
      std::vector<std::vector<Rational>> values(4, std::vector<Rational>(scene.particles.size(), Rational(0)));
      for (int i = 0; i < 4; ++i) {
        const Rational xi = x + i * step, eps = brute_support(scene, xi);
        const auto d = test::direct_mls(scene.window, scene.particles,
                                        std::vector<Rational>(scene.particles.size(), eps), eps, scene.m, xi, 0);
        for (std::size_t q = 0; q < d.index.size(); ++q) values[static_cast<std::size_t>(i)][static_cast<std::size_t>(d.index[q])] = d.N[q];
      }
      for (int r = 0; r < got.N.rows(); ++r) {
        const auto j = static_cast<std::size_t>(got.first_particle + r);
        const Rational& n0 = values[0][j];
        const Rational& n1 = values[1][j];
        const Rational& n2 = values[2][j];
        const Rational& n3 = values[3][j];
        CHECK(got.N(r, 0) == n0);
        const Rational d1 = (-3 * n0 + 4 * n1 - n2) / (2 * step), d2 = (2 * n0 - 5 * n1 + 4 * n2 - n3) / (step * step);
        CHECK(to_double(Rational(abs(Rational(got.N(r, 1) - d1)))) <= 1e-9 * (1 + to_double(Rational(abs(d1)))));
        CHECK(to_double(Rational(abs(Rational(got.N(r, 2) - d2)))) <= 1e-9 * (1 + to_double(Rational(abs(d2)))));
        ++compared;
      }
      moving += pb.particles.support_near(x).kink();
    }
    CHECK(compared > 400);
    CHECK(moving > 10);  // kinks of ε among the points, where only the right derivative exists
  }
}
