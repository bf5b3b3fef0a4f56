#include "eval/eval_json.hpp"

#include "arith/engine_dispatch.hpp"
#include "core/diffuse_operators.hpp"
#include "core/evaluation_convert.hpp"
#include "core/lemmas.hpp"

#include <stdexcept>

namespace enrich {

namespace {

/// `diffuse[k]`: the evaluation of the diffuse operator of order k at the same point.
template <class S>
nlohmann::json point_json(const Problem<S>& pb, const PointEvaluation<S>& ev,
                          const std::vector<PointEvaluation<S>>& diffuse) {
  using T = ScalarTraits<S>;
  const int K = ev.K, m = pb.m;
  nlohmann::json fe = nlohmann::json::array();
  for (int l = 0; l < ev.fe.d.rows(); ++l) {
    nlohmann::json d = nlohmann::json::array();
    for (int k = 0; k <= K; ++k) d.push_back(T::to_json(ev.fe.d(l, k)));
    fe.push_back({{"node", ev.fe.first_node + l}, {"x", T::to_json(pb.mesh.node(ev.fe.first_node + l))}, {"d", d}});
  }
  nlohmann::json gram = nlohmann::json::array();
  for (int a = 0; a <= m; ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (int b = 0; b <= m; ++b) row.push_back(T::to_json(ev.gram[0](a, b)));
    gram.push_back(row);
  }
  auto vectors = [&](const std::vector<Vector<S>>& vs) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : vs) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index i = 0; i < v.size(); ++i) row.push_back(T::to_json(v(i)));
      out.push_back(row);
    }
    return out;
  };
  nlohmann::json particles = nlohmann::json::array();
  for (int j = 0; j < ev.N.rows(); ++j) {
    nlohmann::json d = nlohmann::json::array();
    for (int k = 0; k <= K; ++k) d.push_back(T::to_json(ev.N(j, k)));
    particles.push_back({{"index", ev.first_particle + j},
                         {"x", T::to_json(pb.particles.position(ev.first_particle + j))},
                         {"d", d}});
    if (diffuse.empty()) continue;
    nlohmann::json c = nlohmann::json::array();
    for (const auto& op : diffuse) {
      // The same I_x^ρ: the same point, the same membership tests (a widened
      // point keeps the plain numbering, evaluator.hpp).
      if (op.first_particle != ev.first_particle || op.N.rows() != ev.N.rows())
        throw std::logic_error("eval: the diffuse operator's particle set differs at x = " + T::to_json(ev.x).dump());
      c.push_back(T::to_json(op.N(j, 0)));
    }
    particles.back()["diffuse"] = c;
  }
  nlohmann::json out = {{"x", T::to_json(ev.x)}, {"element", ev.fe.element}, {"gram", gram},
                        {"T", vectors(ev.T)},    {"alpha", vectors(ev.alpha)}, {"particles", particles}};
  if (pb.particles.per_target()) {  // ε(x), the point's ρ, and its slopes: the derivatives take the right one
    const auto at = pb.particles.support_near(ev.x);
    out["support"] = T::to_json(at.distance);
    out["support_slope"] = T::to_json(S(pb.particles.target()->factor * at.slope_right));
    out["support_kink"] = at.kink();
  }
  if (pb.mls()) return out;  // no FE part: no N_i^h, no Lemma 3.3 sums
  const auto sums = fe_moment_sums(pb.mesh, ev.fe, ev.x, m + 1);
  nlohmann::json lemma33 = nlohmann::json::array();
  for (int r = 0; r <= m + 1; ++r)
    for (int k = 0; k <= K; ++k) lemma33.push_back({{"r", r}, {"k", k}, {"value", T::to_json(sums.value(r, k))}});
  out["fe"] = fe;
  out["lemma33"] = lemma33;
  return out;
}

}  // namespace

nlohmann::json evaluate_to_json(const SceneSpec& scene, const std::vector<SamplePoint>& points,
                                const EngineSpec& engine, int K, int diffuse) {
  return with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    const Problem<S> pb = instantiate<S>(scene);
    core::DiffuseOperators<S> operators(pb, diffuse, core::update_alpha);
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& pt : points) {
      const S x = ScalarTraits<S>::from_rational(pt.x);
      const auto ev = evaluate(pb, x, K, pt.text);
      require_finite(ev, ScalarTraits<S>::name(), pt.text);
      pts.push_back(point_json(pb, ev, operators.reinit(x, pt.text)));
    }
    nlohmann::json out{{"engine", ScalarTraits<S>::name()},
                       {"mode", mode_name(scene.mode)},
                       {"p", scene.order},
                       {"m", scene.m},
                       {"rho", pb.particles.per_target() ? nlohmann::json() : ScalarTraits<S>::to_json(pb.particles.rho())},
                       {"window", scene.window.name()}};
    if (diffuse >= 0) out["diffuse"] = diffuse;
    if (pb.particles.per_target())
      out["target_support"] = {{"factor", ScalarTraits<S>::to_json(pb.particles.target()->factor)},
                               {"neighbour", pb.particles.target()->neighbour}};
    if (pb.particles.per_particle()) {  // ρ is then the largest ρ_j (the basis scale)
      nlohmann::json d = nlohmann::json::array();
      for (const auto& r : pb.particles.dilations()) d.push_back(ScalarTraits<S>::to_json(r));
      out["dilations"] = d;
    }
    out["points"] = pts;
    return out;
  });
}

}  // namespace enrich
