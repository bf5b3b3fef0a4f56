// The point evaluator's contract (core/evaluator.hpp): its update flags,
// its precision policy and its GramSolver, against values computed another
// way — exact rational algebra on the matrices it returns, the batch call,
// and the same evaluator with another policy.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "core/evaluator.hpp"
#include "scene/scene.hpp"
#include "test_main.hpp"

#include <limits>
#include <string>

namespace enrich {
namespace {

SceneSpec scene_at(const std::string& relative, const SceneOptions& options = {}) {
  return read_scene(std::string(ENRICH_SOURCE_DIR) + "/" + relative, options);
}

/// The message of the E that f throws ("" if it throws none).
template <class E, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

Rational one_norm(const Matrix<Rational>& A) {
  Rational best(0);
  for (Eigen::Index c = 0; c < A.cols(); ++c) {
    Rational s(0);
    for (Eigen::Index r = 0; r < A.rows(); ++r) s += abs(A(r, c));
    best = std::max(best, s);
  }
  return best;
}

TEST_CASE("GramSolver in rationals: M·M⁻¹ = I exactly, det from the pivots, rcond at least 1/κ₁") {
  const SceneSpec scene = scene_at("data/scenes/p2_m4_quartic_graded_mesh.toml");
  const Problem<Rational> pb = instantiate<Rational>(scene);
  Evaluator<Rational> point(pb, scene.K, core::update_default | core::update_inverse);
  int points = 0;
  for (const auto& sp : scene.points) {
    point.reinit(sp.x, sp.text);
    const GramSolver<Rational>& solver = point.gram_solver();
    const Matrix<Rational>& M = point.gram(0);
    CHECK(solver.info() == Eigen::Success);
    const Matrix<Rational> inv = solver.inverse();
    CHECK((M * inv).eval() == Matrix<Rational>::Identity(M.rows(), M.cols()));
    // α^(0) = M⁻¹ T^(0): the core's LDLᵀ and this LU give the same exact vector.
    CHECK(solver.solve(point.rhs(0)) == point.alpha(0));
    // The determinant by cofactor-free elimination of M itself (FullPivLU), another route.
    CHECK(solver.determinant() == Eigen::FullPivLU<Matrix<Rational>>(M).determinant());
    // Hager's estimate of ‖M⁻¹‖₁ never exceeds it, so rcond ≥ 1/κ₁; on
    // these small SPD matrices it is within a factor m + 1 of it.
    const Rational kappa = one_norm(M) * one_norm(inv);
    CHECK(solver.rcond() * kappa >= 1);
    CHECK(solver.rcond() * kappa <= pb.m + 1);
    // Pᵀ|L̂||Û| bounds |M| entrywise (|M| = |PᵀL̂Û| ≤ Pᵀ|L̂||Û|).
    const Matrix<Rational> scale = solver.backward_scale();
    for (Eigen::Index i = 0; i < M.size(); ++i) CHECK(abs(M.data()[i]) <= scale.data()[i]);
    ++points;
  }
  CHECK(points == static_cast<int>(scene.points.size()));
  CHECK(points > 0);
}

TEST_CASE("GramSolver reports a singular matrix") {
  Matrix<Rational> M(2, 2);
  M << 1, 2, 2, 4;
  CHECK(GramSolver<Rational>(M).info() == Eigen::NumericalIssue);
  CHECK(GramSolver<Rational>(M).determinant() == 0);
}

TEST_CASE("update flags: what was not asked for is refused by name, the rest equals evaluate()") {
  const SceneSpec scene = scene_at("data/scenes/p1_m3_cubic_uniform.toml");
  const Problem<double> pb = instantiate<double>(scene);
  const double x = ScalarTraits<double>::from_rational(scene.points.at(1).x);
  Evaluator<double> shapes(pb, scene.K, core::update_shapes);
  shapes.reinit(x, "x");
  const auto all = evaluate(pb, x, scene.K, "x");
  CHECK(shapes.shapes() == all.N);
  CHECK(shapes.first_particle() == all.first_particle);
  CHECK(shapes.values().gram.empty());
  CHECK(thrown<std::logic_error>([&] { (void)shapes.gram(0); }).find("update_gram") != std::string::npos);
  CHECK(thrown<std::logic_error>([&] { (void)shapes.alpha(0); }).find("update_alpha") != std::string::npos);
  CHECK(thrown<std::logic_error>([&] { (void)shapes.gram_solver(); }).find("update_inverse") != std::string::npos);
  CHECK_THROWS_AS(shapes.error_bound(), std::logic_error);
  Evaluator<double> full(pb, scene.K, core::update_default | core::update_error_bound);
  full.reinit(x, "x");
  for (int k = 0; k <= scene.K; ++k) {
    CHECK(full.gram(k) == all.gram[k]);
    CHECK(full.rhs(k) == all.T[k]);
    CHECK(full.alpha(k) == all.alpha[k]);
  }
  CHECK(full.error_bound() >= 0);
  // Widened exactly where the plain η exceeds the threshold (this point: η ≈ 292 ε).
  CHECK(full.extended() == !(full.error_bound() <= core::PrecisionPolicy{}.threshold));
  // The constructor refuses what the core does not cover.
  CHECK_THROWS_AS(Evaluator<double>(pb, 3), BadInput);
}

TEST_CASE("precision policy: widen redoes a stiff point, none keeps double's arithmetic") {
  const SceneSpec scene = scene_at("data/scenes/stiff/singular_in_double.toml");
  const Problem<double> pb = instantiate<double>(scene);
  Evaluator<double> widen(pb, 1, core::update_default | core::update_error_bound);
  Evaluator<double> plain(pb, 1, core::update_default | core::update_error_bound, {}, core::PrecisionPolicy::plain());
  int widened = 0, kept = 0;
  for (int i = 0; i <= 64; ++i) {
    const double x = i / 64.0;
    widen.reinit(x, "x");
    plain.reinit(x, "x");
    CHECK_FALSE(plain.extended());
    // Both report the plain evaluation's η; the policy decides on it alone.
    CHECK((plain.error_bound() == widen.error_bound() ||
           (std::isnan(plain.error_bound()) && std::isnan(widen.error_bound()))));
    if (widen.extended()) {
      ++widened;
      CHECK_FALSE(plain.error_bound() <= core::PrecisionPolicy{}.threshold);
    } else {
      ++kept;
      CHECK(plain.error_bound() <= core::PrecisionPolicy{}.threshold);
      CHECK(widen.shapes() == plain.shapes());
    }
  }
  CHECK(widened > 0);
  CHECK(kept > 0);
  // A lower threshold widens at least as many points.
  Evaluator<double> strict(pb, 1, core::update_default, {}, {.threshold = 1});
  int strict_widened = 0;
  for (int i = 0; i <= 64; ++i) strict_widened += strict.reinit(i / 64.0, "x").extended;
  CHECK(strict_widened >= widened);
}

TEST_CASE("singular M(x): raised with the point's name, or reported with no values") {
  SceneOptions options;
  options.gram_everywhere = false;
  const SceneSpec scene = scene_at("data/scenes/stiff/singular_one_point.toml", options);
  const Problem<Rational> pb = instantiate<Rational>(scene);
  Evaluator<Rational> raise(pb, 0);
  CHECK(thrown<SingularGram>([&] { (void)raise.reinit(Rational(1, 2), "one half"); }).find("x = one half") != std::string::npos);
  Evaluator<Rational> report(pb, 0, core::update_default, {}, {.singular = core::PrecisionPolicy::Singular::report});
  const auto& ev = report.reinit(Rational(1, 2), "one half");
  CHECK(report.singular());
  CHECK(ev.N.size() == 0);
  CHECK(ev.positive_window == 2);
  report.reinit(Rational(1, 4), "a quarter");
  CHECK_FALSE(report.singular());
  CHECK(report.shapes().rows() > 0);
}

}  // namespace
}  // namespace enrich
