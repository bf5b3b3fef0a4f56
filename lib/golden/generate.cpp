#include "golden/generate.hpp"

#include "golden/entries.hpp"
#include "golden/sha256.hpp"
#include "scene/scene.hpp"

#include <filesystem>

namespace enrich::golden {

namespace {

nlohmann::ordered_json rationals(const std::vector<Rational>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& q : v) out.push_back(rational_string(q));
  return out;
}

}  // namespace

GoldenFile generate_golden(const std::string& scene_path, const std::string& version) {
  const std::string bytes = read_bytes(scene_path);
  const SceneSpec scene = parse_scene(bytes, scene_path);
  check_engine_allowed(scene, EngineSpec{EngineSpec::Kind::exact, 0});
  if (scene.points.empty())
    throw BadInput(scene_path + ": sample", "(no points)", "a golden scene needs sample.points or sample.per_element");

  GoldenFile g;
  const std::filesystem::path path(scene_path);
  g.scene = path.lexically_normal().generic_string();
  g.name = path.stem().string();
  g.scene_sha256 = sha256_hex(bytes);
  g.generator = "enrich golden generate " + g.scene;
  g.version = version;
  if (scene.mode == Mode::mls) g.problem["mode"] = mode_name(scene.mode);  // enriched files keep their bytes
  g.problem["p"] = scene.order;
  g.problem["m"] = scene.m;
  g.problem["window"] = scene.window.name();
  if (scene.per_target()) {  // at each point ρ = ε(x) = factor · d_k(x)
    g.problem["target_factor"] = rational_string(scene.target_factor);
    g.problem["target_neighbour"] = scene.target_neighbour;
  } else {
    g.problem["rho"] = rational_string(scene.rho);
  }
  if (scene.per_particle()) g.problem["dilations"] = rationals(scene.dilations);  // ρ is the largest
  g.problem["derivatives"] = scene.K;
  if (scene.diffuse >= 0) g.problem["diffuse"] = scene.diffuse;
  g.problem["vertices"] = rationals(scene.vertices);
  g.problem["particles"] = rationals(scene.particles);

  const Problem<Rational> pb = instantiate<Rational>(scene);
  for (const auto& sp : scene.points) {
    const auto ev = evaluate(pb, sp.x, scene.K, sp.text);
    GoldenPoint pt{sp.x, ev.fe.element, {}};
    auto entries = point_entries<Rational>(pb, ev, nullptr);
    std::vector<PointEvaluation<Rational>> ops;
    for (int k = 0; k <= scene.diffuse; ++k) ops.push_back(evaluate(pb, sp.x, 0, sp.text, EvalOptions{.diffuse = k}));
    for (auto& e : diffuse_entries<Rational>(ops, nullptr)) entries.push_back(std::move(e));
    for (auto& e : entries)
      pt.values.push_back({e.quantity, e.indices, e.value, ScalarTraits<double>::from_rational(e.value)});
    g.points.push_back(std::move(pt));
  }
  return g;
}

}  // namespace enrich::golden
