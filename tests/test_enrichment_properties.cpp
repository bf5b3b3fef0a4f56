// Property tests of the enrichment, rerun on double, exact rationals and MPFR
// at 256 bits: Lemma 3.1 consistency, Remark 2.4 hierarchy, Lemma 3.3 and
// Lemma 3.4 identities at random rational points; the checks catch a
// perturbed value; double agrees with exact on well-conditioned scenes.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include "test_main.hpp"

#include "checks/consistency.hpp"
#include "checks/hierarchy.hpp"
#include "checks/lemma33.hpp"
#include "checks/lemma34.hpp"
#include "evaluation_convert.hpp"
#include "scene_builder.hpp"

#include <filesystem>

using namespace enrich;

namespace {

// Random rational sample points, plus the ends and an interface.
std::vector<SamplePoint> random_points(const SceneSpec& s, unsigned seed, int n) {
  std::mt19937 gen(seed);
  std::vector<SamplePoint> pts{{s.a(), "a"}, {s.b(), "b"}, {s.vertices[1], "x_1"}};
  for (int i = 0; i < n; ++i) {
    const Rational x = test::random_rational(gen, s.a(), s.b());
    pts.push_back({x, rational_string(x)});
  }
  return pts;
}

template <class S>
std::vector<PointEvaluation<S>> evaluate_all(const Problem<S>& pb, const SceneSpec& s) {
  std::vector<PointEvaluation<S>> evs;
  for (const auto& pt : s.points) evs.push_back(evaluate(pb, ScalarTraits<S>::from_rational(pt.x), s.K, pt.text));
  return evs;
}

}  // namespace

TEST_CASE_TEMPLATE("Lemma 3.1, Remark 2.4, Lemma 3.3 and Lemma 3.4 hold at random rational points", S,
                   double, Rational, Mpfr) {
  unsigned seed = 11;
  for (const auto& params : test::property_scenes()) {
    SceneSpec s = test::make_scene(params);
    s.points = random_points(s, seed++, 6);
    const Problem<S> pb = instantiate<S>(s);
    const auto evs = evaluate_all(pb, s);
    const CheckContext<S> ctx{s, pb, evs, ScalarTraits<S>::name()};
    INFO("p = " << params.p << ", m = " << params.m << ", " << params.window << ", K = " << params.K);
    for (const auto& r : {check_consistency(ctx), check_hierarchy(ctx), check_lemma33(ctx), check_lemma34(ctx)}) {
      INFO(r.check << " worst at " << r.worst_x << " " << r.worst_at);
      CHECK(r.status == CheckStatus::pass);
      CHECK(r.values > 0);
      if (is_exact_v<S>) CHECK(r.residual == 0.0);
    }
  }
}

TEST_CASE_TEMPLATE("the checks are not vacuous: a perturbed N_j^ρ or N_i^h fails, naming the point", S,
                   double, Rational, Mpfr) {
  SceneSpec s = test::make_scene(test::property_scenes()[2]);
  s.points = {{Rational(3, 7), "3/7"}, {Rational(5, 9), "5/9"}};
  const Problem<S> pb = instantiate<S>(s);
  auto evs = evaluate_all(pb, s);
  // A relative change of 2^-30 is far above double round-off and far below
  // any real error, and nonzero in every scalar.
  const S tweak = S(1) + S(1) / S(1LL << 30);
  evs[1].N(2, s.K) *= tweak;
  const CheckContext<S> ctx{s, pb, evs, ScalarTraits<S>::name()};
  const auto r = check_consistency(ctx);
  CHECK(r.status == CheckStatus::fail);
  CHECK(r.worst_x == "5/9");
  evs = evaluate_all(pb, s);
  evs[0].fe.d(1, 0) *= tweak;
  const auto r33 = check_lemma33(CheckContext<S>{s, pb, evs, ScalarTraits<S>::name()});
  CHECK(r33.status == CheckStatus::fail);
  CHECK(r33.worst_x == "3/7");
}

TEST_CASE("double agrees with exact to 1e-12 relative where M is well conditioned, and within 8 κ∞(M) ε elsewhere") {
  // κ∞(M(x)) = ‖M‖∞ ‖M⁻¹‖∞ in exact arithmetic on the double-rounded problem.
  // The forward error of a backward-stable solve is ≲ κ ε; the factor 8 and
  // the derivative orders (each α^(k) solve reuses M, so its error grows by
  // about κ per order: allowed as 8 κ ε (k + 1)) are this test's statement.
  for (const auto& entry : std::filesystem::directory_iterator("data/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    const SceneSpec s = read_scene(entry.path().string());
    if (!s.window.is_rational()) continue;
    INFO(entry.path().string());
    const auto pd = instantiate<double>(s);
    const SceneSpec exact_inputs = rounded_scene(s, pd);  // the same rounded data
    const auto pe = instantiate<Rational>(exact_inputs);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      INFO("x = " << s.points[i].text);
      const auto ed = evaluate(pd, round_to_double(s.points[i].x), s.K, s.points[i].text);
      const auto ee = evaluate(pe, exact_inputs.points[i].x, s.K, s.points[i].text);
      const Matrix<Rational> inv = Eigen::PartialPivLU<Matrix<Rational>>(ee.gram[0]).inverse();
      auto norm_inf = [](const Matrix<Rational>& A) {
        Rational best(0);
        for (Eigen::Index r = 0; r < A.rows(); ++r) {
          Rational row(0);
          for (Eigen::Index c = 0; c < A.cols(); ++c) row += abs(A(r, c));
          best = std::max(best, row);
        }
        return best;
      };
      const double kappa = to_double(Rational(norm_inf(ee.gram[0]) * norm_inf(inv)));
      for (int k = 0; k <= s.K; ++k) {
        const double allowed = std::max(1e-12 / DBL_EPSILON, 8 * kappa * (k + 1));
        INFO("k = " << k << ", kappa = " << kappa);
        const auto err = particle_error_eps(ed, ee, k);
        if (err) CHECK(*err <= allowed);
        const auto erra = normwise_error_eps<double>(ed.alpha[k], ee.alpha[k]);
        if (erra) CHECK(*erra <= allowed);
      }
    }
  }
}
