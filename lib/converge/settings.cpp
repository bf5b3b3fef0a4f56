#include "converge/settings.hpp"

#include "arith/errors.hpp"
#include "converge/target.hpp"
#include "scene/scene_toml.hpp"

#include <algorithm>
#include <string>

namespace enrich::converge {

ConvergeScene parse_converge_scene(const std::string& text, const std::string& origin) {
  const toml::table root = parse_toml(text, origin);
  const TomlReader in(root, text, origin);
  ConvergeScene out{parse_scene(in), {}};
  require_enriched(out.scene, "converge");
  require_one_dilation(out.scene, "converge");
  in.allow_table("converge", {"regime", "levels", "fit_levels", "per_element", "targets", "engine", "expected",
                              "expected_targets", "expected_note"});
  Settings& s = out.settings;
  if (const auto r = in.string("converge", "regime")) {
    const auto regime = parse_regime(*r);
    if (!regime) in.fail("converge.regime", in.literal(*in.find("converge", "regime")), "must be \"both\", \"h\" or \"rho\"");
    s.regime = *regime;
  }
  if (const auto n = in.integer("converge", "levels", 2, max_levels)) s.levels = static_cast<int>(*n);
  if (const auto n = in.integer("converge", "fit_levels", 2, max_levels)) s.fit_levels = static_cast<int>(*n);
  if (const auto n = in.integer("converge", "per_element", 1, max_per_element)) s.per_element = static_cast<int>(*n);
  if (const auto* n = in.find("converge", "targets")) {
    s.targets = in.strings(*n, "converge.targets");
    for (std::size_t i = 0; i < s.targets.size(); ++i)
      (void)parse_target(s.targets[i], out.scene.m, origin + ": converge.targets[" + std::to_string(i) + "]");
  }
  if (const auto name = in.string("converge", "engine")) {
    const auto e = EngineSpec::parse(*name);
    if (!e) in.fail("converge.engine", in.literal(*in.find("converge", "engine")), EngineSpec::refusal(*name));
    s.engine = *e;
  }
  if (const auto* n = in.find("converge", "expected")) {
    const auto* a = n->as_array();
    if (!a || a->size() != static_cast<std::size_t>(out.scene.K + 1))
      in.fail("converge.expected", in.literal(*n),
              "must list one order for each k = 0..sample.derivatives = " + std::to_string(out.scene.K));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = (*a)[i].value<double>();
      if (!v) in.fail("converge.expected[" + std::to_string(i) + "]", in.literal((*a)[i]), "must be a number");
      s.expected.push_back(*v);
    }
  }
  if (const auto* n = in.find("converge", "expected_targets")) s.expected_targets = in.strings(*n, "converge.expected_targets");
  for (const auto& name : s.expected_targets)
    if (std::find(s.targets.begin(), s.targets.end(), name) == s.targets.end())
      in.fail("converge.expected_targets", name, "is not one of converge.targets");
  if (const auto note = in.string("converge", "expected_note")) s.expected_note = *note;
  return out;
}

void apply_overrides(Settings& s, const Overrides& o) {
  if (!o.regime.empty()) {
    const auto r = parse_regime(o.regime);
    if (!r) throw BadInput("--regime", o.regime, "must be both, h or rho");
    if (*r != s.regime) s.expected.clear();  // the scene's stated order is for its own regime
    s.regime = *r;
  }
  if (o.levels) s.levels = o.levels;
  if (o.fit_levels) s.fit_levels = o.fit_levels;
  if (o.threads < 1 || o.threads > 256)
    throw BadInput("--threads", std::to_string(o.threads), "must be between 1 and 256");
  s.threads = o.threads;
  if (o.per_element) {
    if (o.per_element < 1 || o.per_element > max_per_element)
      throw BadInput("--per-element", std::to_string(o.per_element),
                     "must be between 1 and " + std::to_string(max_per_element));
    s.per_element = o.per_element;
  }
  if (!o.engine.empty()) {
    s.engine = EngineSpec::parse_or_throw("--engine", o.engine);
  }
  if (!o.targets.empty()) {
    s.targets = o.targets;
    s.expected_targets.erase(std::remove_if(s.expected_targets.begin(), s.expected_targets.end(),
                                            [&](const std::string& t) {
                                              return std::find(s.targets.begin(), s.targets.end(), t) ==
                                                     s.targets.end();
                                            }),
                             s.expected_targets.end());
  }
}

ConvergeScene read_converge_scene(const std::string& path) { return parse_converge_scene(read_scene_text(path), path); }

}  // namespace enrich::converge
