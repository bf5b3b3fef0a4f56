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
#include "core/evaluation_convert.hpp"
#include "scene/rounded_scene.hpp"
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
    const CheckContext<S> ctx{s, pb, evs, ScalarTraits<S>::name(), nullptr, nullptr, {}};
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
  const CheckContext<S> ctx{s, pb, evs, ScalarTraits<S>::name(), nullptr, nullptr, {}};
  const auto r = check_consistency(ctx);
  CHECK(r.status == CheckStatus::fail);
  CHECK(r.worst_x == "5/9");
  evs = evaluate_all(pb, s);
  evs[0].fe.d(1, 0) *= tweak;
  const auto r33 = check_lemma33(CheckContext<S>{s, pb, evs, ScalarTraits<S>::name(), nullptr, nullptr, {}, nullptr});
  CHECK(r33.status == CheckStatus::fail);
  CHECK(r33.worst_x == "3/7");
}

// The double engine against its exact twin on the same rounded inputs, at
// every point of every default scene with a rational window. The engine
// certifies 128 ε (its running-error bound η, lib/core/phases.hpp); the
// documented figure (the consistency check's forward error, `enrich run`) is
// at most 40 ε in N_j^ρ, measured max 39.2 ε (p2_m4_quartic_graded_mesh, a
// point that the linear bound certifies), so a larger error
// fails. Where the exact N_j^ρ^(k) are all zero (an FE node, k = 0: Remark
// 2.4) there is no relative figure: there the double values must be within
// 10 ε of 0 relative to the scene's largest |N_j^ρ^(k)| (114 of 514 pairs).
// α^(k) is solved from M with κ∞(M) up to 5·10¹², each derivative order
// reusing M: the backward-stable bound is of order κ∞(M) ε (k + 1); measured
// at most 0.018 of it, asserted at 0.04.
TEST_CASE("double agrees with exact within 40 ε in N_j^ρ on every default scene") {
  double worst_N = 0, worst_alpha = 0;
  int compared = 0, zero_references = 0;
  for (const auto& entry : std::filesystem::directory_iterator("data/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    const SceneSpec s = read_scene(entry.path().string());
    if (!s.window.is_rational()) continue;
    INFO(entry.path().string());
    const auto pd = instantiate<double>(s);
    const SceneSpec exact_inputs = rounded_scene(s, pd);  // the same rounded data
    const auto pe = instantiate<Rational>(exact_inputs);
    std::vector<PointEvaluation<double>> eds;
    std::vector<PointEvaluation<Rational>> ees;
    double scale = 0;  // max |N_j^ρ^(k)| over the scene
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      eds.push_back(evaluate(pd, round_to_double(s.points[i].x), s.K, s.points[i].text));
      ees.push_back(evaluate(pe, exact_inputs.points[i].x, s.K, s.points[i].text));
      scale = std::max(scale, eds.back().N.cwiseAbs().maxCoeff());
    }
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const auto& ed = eds[i];
      const auto& ee = ees[i];
      INFO("x = " << s.points[i].text);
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
        INFO("k = " << k << ", kappa = " << kappa);
        ++compared;
        if (const auto err = particle_error_eps(ed, ee, k)) {
          CHECK(*err <= 40);
          worst_N = std::max(worst_N, *err);
        } else {
          ++zero_references;
          CHECK(ed.N.col(k).cwiseAbs().maxCoeff() <= 10 * DBL_EPSILON * scale);
        }
        if (const auto erra = normwise_error_eps<double>(ed.alpha[k], ee.alpha[k])) {
          CHECK(*erra <= 0.04 * kappa * (k + 1));
          worst_alpha = std::max(worst_alpha, *erra / (kappa * (k + 1)));
        }
      }
    }
  }
  CHECK(compared > 100);
  MESSAGE(compared << " (point, k) pairs, " << zero_references << " with N_j^rho = 0 exactly; worst N error "
                   << worst_N << " eps, worst alpha error " << worst_alpha << " of kappa eps (k + 1)");
}

TEST_CASE("interior FE nodes are the correctly rounded exact nodes: N_i^h = δ_il and N_j^ρ = 0 exactly there") {
  // A floating engine rounds each derived input once from its exact value
  // (instantiate<S>), so a sample point the scene gives exactly at a node is
  // the engine's node. Computing the node in double instead,
  // v_e + h_e·l/p, misses the correctly rounded value at some nodes (counted
  // below: the test sees the difference it guards).
  int naive_misses = 0, nodes_checked = 0;
  for (int p = 2; p <= 4; ++p)
    for (const char* domain : {"[0.1, 0.7]", "[-0.3, 1.9]", "[1000.1, 1003.7]"}) {
      test::SceneParams params;
      params.p = p;
      params.m = p + 1;
      params.elements = 7;
      params.domain = domain;
      params.spacing = "0.05";
      params.rho = "0.27";
      SceneSpec s = test::make_scene(params);
      const Problem<double> pb = instantiate<double>(s);
      const FeMesh<Rational> exact(s.vertices, p);
      const FeMesh<double> naive(pb.mesh.vertices(), p);
      for (int e = 0; e < exact.elements(); ++e)
        for (int l = 1; l < p; ++l) {
          const int node = exact.first_node(e) + l;
          const double x = ScalarTraits<double>::from_rational(exact.node(node));
          CHECK(pb.mesh.node(node) == x);
          if (naive.node(node) != x) ++naive_misses;
          const PointEvaluation<double> ev = evaluate(pb, x, 0, "node");
          REQUIRE(ev.fe.element == e);
          for (int i = 0; i <= p; ++i) CHECK(ev.fe.d(i, 0) == (i == l ? 1.0 : 0.0));
          for (int j = 0; j < ev.N.rows(); ++j) CHECK(ev.N(j, 0) == 0.0);
          ++nodes_checked;
        }
    }
  MESSAGE(nodes_checked << " interior nodes; the naive computation misses " << naive_misses);
  CHECK(nodes_checked == 7 * (1 + 2 + 3) * 3);
  CHECK(naive_misses > 0);
}
