#include "converge/settings.hpp"

#include "arith/errors.hpp"
#include "converge/target.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

namespace enrich::converge {

namespace {

std::string shown(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

long integer(const toml::node& n, const std::string& field, long lo, long hi) {
  const auto v = n.value<int64_t>();
  if (!n.is_integer() || !v) throw BadInput(field, shown(n), "must be an integer");
  if (*v < lo || *v > hi)
    throw BadInput(field, shown(n), "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<long>(*v);
}

std::string string(const toml::node& n, const std::string& field) {
  if (!n.is_string()) throw BadInput(field, shown(n), "must be a string");
  return std::string(*n.value<std::string_view>());
}

std::vector<std::string> strings(const toml::node& n, const std::string& field) {
  const auto* a = n.as_array();
  if (!a) throw BadInput(field, shown(n), "must be an array of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) out.push_back(string((*a)[i], field + "[" + std::to_string(i) + "]"));
  return out;
}

}  // namespace

ConvergeScene parse_converge_scene(const std::string& text, const std::string& origin) {
  ConvergeScene out{parse_scene(text, origin), {}};
  require_enriched(out.scene, "converge");
  const toml::table root = toml::parse(text, std::string_view(origin));  // parse_scene accepted it
  const auto* t = root["converge"].as_table();
  if (!t) return out;
  static const std::set<std::string> keys{"regime", "levels", "fit_levels", "per_element", "targets",
                                          "engine", "expected", "expected_targets", "expected_note"};
  const std::string at = origin + ": converge.";
  for (const auto& [key, value] : *t)
    if (!keys.count(std::string(key.str())))
      throw BadInput(at + std::string(key.str()), shown(value), "unknown field");
  Settings& s = out.settings;
  if (const auto* n = t->get("regime")) {
    const auto r = parse_regime(string(*n, at + "regime"));
    if (!r) throw BadInput(at + "regime", shown(*n), "must be \"both\", \"h\" or \"rho\"");
    s.regime = *r;
  }
  if (const auto* n = t->get("levels")) s.levels = static_cast<int>(integer(*n, at + "levels", 2, max_levels));
  if (const auto* n = t->get("fit_levels")) s.fit_levels = static_cast<int>(integer(*n, at + "fit_levels", 2, max_levels));
  if (const auto* n = t->get("per_element"))
    s.per_element = static_cast<int>(integer(*n, at + "per_element", 1, max_per_element));
  if (const auto* n = t->get("targets")) {
    s.targets = strings(*n, at + "targets");
    for (std::size_t i = 0; i < s.targets.size(); ++i)
      (void)Target::parse(s.targets[i], out.scene.m, at + "targets[" + std::to_string(i) + "]");
  }
  if (const auto* n = t->get("engine")) {
    const std::string name = string(*n, at + "engine");
    const auto e = EngineSpec::parse(name);
    if (!e) throw BadInput(at + "engine", shown(*n), EngineSpec::refusal(name));
    s.engine = *e;
  }
  if (const auto* n = t->get("expected")) {
    const auto* a = n->as_array();
    if (!a || a->size() != static_cast<std::size_t>(out.scene.K + 1))
      throw BadInput(at + "expected", shown(*n),
                     "must list one order for each k = 0..sample.derivatives = " + std::to_string(out.scene.K));
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto v = (*a)[i].value<double>();
      if (!v) throw BadInput(at + "expected[" + std::to_string(i) + "]", shown((*a)[i]), "must be a number");
      s.expected.push_back(*v);
    }
  }
  if (const auto* n = t->get("expected_targets")) s.expected_targets = strings(*n, at + "expected_targets");
  for (const auto& name : s.expected_targets)
    if (std::find(s.targets.begin(), s.targets.end(), name) == s.targets.end())
      throw BadInput(at + "expected_targets", name, "is not one of converge.targets");
  if (const auto* n = t->get("expected_note")) s.expected_note = string(*n, at + "expected_note");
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

ConvergeScene read_converge_scene(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw BadInput("scene", path, "cannot be opened");
  std::ostringstream text;
  text << f.rdbuf();
  if (text.str().size() > (64u << 20)) throw BadInput("scene", path, "is more than the limit of 64 MiB");
  return parse_converge_scene(text.str(), path);
}

}  // namespace enrich::converge
