#include "checks/runner.hpp"

#include "arith/engine_dispatch.hpp"
#include "checks/consistency.hpp"
#include "checks/diffuse_consistency.hpp"
#include "checks/hierarchy.hpp"
#include "checks/identity39.hpp"
#include "checks/lemma33.hpp"
#include "checks/lemma34.hpp"
#include "checks/lemma35.hpp"
#include "core/diffuse_operators.hpp"
#include "core/evaluation_convert.hpp"
#include "scene/rounded_scene.hpp"

#include <algorithm>

namespace enrich {

std::optional<EngineSpec> reference_for(const SceneSpec& scene, const EngineSpec& engine) {
  if (engine.exact()) return std::nullopt;
  for (const auto& e : scene.engines)
    if (e.exact()) return e;
  std::optional<EngineSpec> best;
  for (const auto& e : scene.engines)
    if (e.kind == EngineSpec::Kind::mpfr && e.precision() > engine.precision() &&
        (!best || e.precision() > best->precision()))
      best = e;
  return best;
}

namespace {

bool needs_sample_points(const std::string& check) {
  return check != "identity-3.9" && check != "hierarchy";
}

template <class S>
std::vector<PointEvaluation<S>> evaluate_points(const Problem<S>& pb, const SceneSpec& scene,
                                                const std::vector<S>& xs) {
  std::vector<PointEvaluation<S>> evs;
  evs.reserve(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    evs.push_back(evaluate(pb, xs[i], scene.K, scene.points[i].text));
    require_finite(evs.back(), ScalarTraits<S>::name(), scene.points[i].text);
  }
  return evs;
}

template <class S>
std::vector<S> round_points(const SceneSpec& scene) {
  std::vector<S> xs;
  for (const auto& pt : scene.points) xs.push_back(ScalarTraits<S>::from_rational(pt.x));
  return xs;
}

template <class S>
CheckResult run_check(const std::string& name, const CheckContext<S>& ctx) {
  if (name == "consistency") return check_consistency(ctx);
  if (name == "diffuse-consistency") return check_diffuse_consistency(ctx);
  if (name == "hierarchy") return check_hierarchy(ctx);
  if (name == "lemma-3.3") return check_lemma33(ctx);
  if (name == "lemma-3.4") return check_lemma34(ctx);
  if (name == "lemma-3.5") return check_lemma35(ctx);
  return check_identity39(ctx);
}

// All checks of one engine with scalar S.
template <class S>
void run_engine(const SceneSpec& scene, const EngineSpec& engine, std::vector<CheckResult>& out) {
  const Problem<S> pb = instantiate<S>(scene);
  const bool points = std::any_of(scene.checks.begin(), scene.checks.end(), needs_sample_points);
  const std::vector<S> xs = points ? round_points<S>(scene) : std::vector<S>{};
  const auto evs = evaluate_points(pb, scene, xs);

  // The twin evaluates the problem exactly as this engine rounded it.
  std::optional<Problem<Rational>> ref_pb;
  std::vector<PointEvaluation<Rational>> ref;
  std::vector<std::vector<PointEvaluation<Rational>>> diffuse_ref;
  const auto ref_engine = points ? reference_for(scene, engine) : std::nullopt;
  const bool diffuse = std::find(scene.checks.begin(), scene.checks.end(), "diffuse-consistency") != scene.checks.end();
  if (ref_engine) {
    const SceneSpec rounded = rounded_scene(scene, pb);
    ref_pb = instantiate<Rational>(rounded);
    with_engine(*ref_engine, [&](auto tag) {
      using R = typename decltype(tag)::type;
      const Problem<R> rpb = instantiate<R>(rounded);
      std::vector<R> rxs;
      for (const auto& x : xs) rxs.push_back(ScalarTraits<R>::from_rational(ScalarTraits<S>::to_rational(x)));
      for (const auto& ev : evaluate_points(rpb, scene, rxs)) ref.push_back(to_rational_evaluation(ev));
      if (!diffuse) return;
      core::DiffuseOperators<R> operators(rpb, scene.diffuse);
      for (std::size_t i = 0; i < rxs.size(); ++i) {
        diffuse_ref.emplace_back();
        for (const auto& ev : operators.reinit(rxs[i], scene.points[i].text)) diffuse_ref.back().push_back(to_rational_evaluation(ev));
      }
    });
  }
  CheckContext<S> ctx{scene, pb, evs, engine.name(), ref_pb ? &*ref_pb : nullptr,
                      ref_engine ? &ref : nullptr, ref_engine ? ref_engine->name() : "",
                      ref_engine && diffuse ? &diffuse_ref : nullptr};
  for (const auto& name : scene.checks) out.push_back(run_check(name, ctx));
}

}  // namespace

SceneReport run_scene(const SceneSpec& scene) {
  SceneReport report{scene.path, {}, scene.checks_by_default};
  std::vector<std::vector<CheckResult>> per_engine;
  for (const auto& engine : scene.engines) {
    per_engine.emplace_back();
    with_engine(engine, [&](auto tag) {
      run_engine<typename decltype(tag)::type>(scene, engine, per_engine.back());
    });
  }
  // Report order: check by check, engines in scene order.
  for (std::size_t c = 0; c < scene.checks.size(); ++c)
    for (auto& results : per_engine) report.results.push_back(std::move(results[c]));
  return report;
}

bool SceneReport::all_hold() const {
  return std::none_of(results.begin(), results.end(),
                      [](const auto& r) { return r.status == CheckStatus::fail; });
}

nlohmann::json SceneReport::to_json(const SceneSpec& spec) const {
  nlohmann::json engines = nlohmann::json::array();
  for (const auto& e : spec.engines) engines.push_back(e.name());
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& r : results) checks.push_back(r.to_json());
  return {{"scene", scene},
          {"p", spec.order},
          {"m", spec.m},
          {"rho", spec.per_target() ? nlohmann::json() : nlohmann::json(rational_string(spec.rho))},
          {"window", spec.window.name()},
          {"elements", spec.vertices.size() - 1},
          {"particles", spec.particles.size()},
          {"points", spec.points.size()},
          {"checks_by_default", checks_by_default},
          {"derivatives", spec.K},
          {"engines", engines},
          {"results", checks}};
}

}  // namespace enrich
