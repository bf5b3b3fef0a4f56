#include "eval/cloud_json.hpp"

#include "arith/engine_dispatch.hpp"
#include "core/cloud_degeneracy.hpp"
#include "core/cloud_evaluator.hpp"

#include <optional>

namespace enrich {

namespace {

template <class S>
nlohmann::json values_json(const CloudEvaluator<S>& point, int q, int K, bool of_diffuse) {
  using T = ScalarTraits<S>;
  const int d = point.cloud().d;
  auto at = [&](int s) { return T::to_json(of_diffuse ? point.diffuse(q, s) : point.shape(q, s)); };
  nlohmann::json out{{"N", at(0)}};
  const int top = of_diffuse ? std::min(K, point.cloud().m) : K;
  if (top >= 1) {
    nlohmann::json g = nlohmann::json::array();
    for (int i = 0; i < d; ++i) g.push_back(at(gradient_slot(i)));
    out["gradient"] = g;
  }
  if (top >= 2) {
    nlohmann::json h = nlohmann::json::array();
    for (int i = 0; i < d; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int k = 0; k < d; ++k) row.push_back(at(hessian_slot(d, i, k)));
      h.push_back(row);
    }
    out["hessian"] = h;
  }
  return out;
}

nlohmann::json degeneracy_json(const CloudDegeneracy& why) {
  nlohmann::json vanishing = nlohmann::json::array();
  for (const auto& f : why.kernel) vanishing.push_back({{"equation", f.equation}, {"curve", f.curve}, {"degree", f.degree}});
  return {{"rank", why.rank}, {"size", why.size}, {"active", why.active}, {"reason", why.reason}, {"vanishing", vanishing}};
}

}  // namespace

nlohmann::json cloud_to_json(const CloudSpec& spec, const std::vector<CloudSamplePoint>& points, const EngineSpec& engine,
                             int K, bool diffuse) {
  // The exact cloud explains a singular point; built at the first one.
  std::optional<Cloud<Rational>> exact;
  std::optional<CloudSearch> exact_search;
  return with_engine(engine, [&](auto tag) {
    using S = typename decltype(tag)::type;
    using T = ScalarTraits<S>;
    const Cloud<S> cloud = instantiate_cloud<S>(spec);
    CloudEvaluator<S> point(cloud, K, diffuse);
    nlohmann::json pts = nlohmann::json::array();
    int singular = 0, failed = 0;
    for (const auto& pt : points) {
      std::vector<S> x;
      nlohmann::json xs = nlohmann::json::array();
      for (const auto& c : pt.x) {
        x.push_back(T::from_rational(c));
        xs.push_back(T::to_json(x.back()));
      }
      nlohmann::json out{{"x", xs}, {"text", pt.text}};
      if (!point.reinit(x.data())) {
        // The reason, exactly, at the exact point of the scene.
        if (!exact) {
          exact.emplace(instantiate_cloud<Rational>(spec));
          exact_search.emplace(CloudSearch::of(*exact));
        }
        out["singular"] = degeneracy_json(cloud_degeneracy(*exact, *exact_search, pt.x.data()));
        out["neighbours"] = point.neighbours().size();
        ++singular;
        pts.push_back(out);
        continue;
      }
      nlohmann::json particles = nlohmann::json::array();
      int active = 0;
      for (std::size_t q = 0; q < point.neighbours().size(); ++q) {
        const int j = point.neighbours()[q];
        if (point.windows()(static_cast<Eigen::Index>(q), 0) > S(0)) ++active;
        nlohmann::json pos = nlohmann::json::array();
        for (int i = 0; i < cloud.d; ++i) pos.push_back(T::to_json(cloud.point(j)[i]));
        nlohmann::json p{{"index", j}, {"x", pos}};
        p.update(values_json(point, static_cast<int>(q), K, false));
        if (diffuse) p["diffuse"] = values_json(point, static_cast<int>(q), K, true);
        particles.push_back(p);
      }
      // (2.5) at every slot, for N_j and the GMLS coefficients: the worst
      // residual against its allowance.
      const auto [residual, allowance, holds] = point.consistency();
      if (!holds) ++failed;
      out["neighbours"] = point.neighbours().size();
      out["active"] = active;
      out["particles"] = particles;
      out["consistency"] = {{"residual", T::to_json(residual)}, {"allowance", T::to_json(allowance)},
                            {"status", holds ? "pass" : "FAILS"}};
      pts.push_back(out);
    }
    return nlohmann::json{{"engine", T::name()},
                          {"dimension", spec.d},
                          {"m", spec.m},
                          {"basis", MultiIndices(spec.d, spec.m).size()},
                          {"rho", rational_string(spec.rho)},
                          {"window", spec.window.name()},
                          {"derivatives", K},
                          {"points", pts},
                          {"summary", {{"points", points.size()}, {"singular", singular}, {"consistency_fails", failed}}}};
  });
}

int cloud_derivatives(const CloudSpec& cloud, int K_asked, const std::string& field) {
  const int K = K_asked < 0 ? cloud.K : K_asked;
  if (K > 2 || K > cloud.window.derivative_limit())
    throw BadInput(field, std::to_string(K),
                   "a point cloud gives orders 0..2 (gradient, Hessian), at most the window's smoothness " +
                       std::to_string(cloud.window.window().smoothness()));
  return K;
}

nlohmann::json evaluate_cloud_request(const CloudSpec& cloud, const std::vector<std::string>& xs,
                                      const std::string& engine_name, int K_asked, int diffuse_asked) {
  const auto engine = EngineSpec::parse_or_throw("--engine", engine_name);
  check_cloud_engine(cloud, engine, "--engine");
  const int K = cloud_derivatives(cloud, K_asked, "--derivatives");
  if (diffuse_asked < -2 || diffuse_asked > 2) throw BadInput("--diffuse", std::to_string(diffuse_asked), "outside -1..2");
  const bool diffuse = diffuse_asked == -2 ? cloud.diffuse : diffuse_asked >= 0;
  std::vector<CloudSamplePoint> points;
  for (const auto& x : xs) points.push_back(parse_cloud_point(cloud, x, "--x"));
  if (points.empty()) points = cloud.points;
  if (points.empty()) throw BadInput("--x", "(none)", "the scene has no sample points: give --x \"x,y\"");
  return cloud_to_json(cloud, points, engine, K, diffuse);
}

}  // namespace enrich
