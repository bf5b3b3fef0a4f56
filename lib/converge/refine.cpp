#include "converge/refine.hpp"

#include <sstream>

namespace enrich::converge {

std::vector<Rational> subdivide(const std::vector<Rational>& v, long n) {
  std::vector<Rational> out;
  out.reserve((v.size() - 1) * static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i + 1 < v.size(); ++i)
    for (long s = 0; s < n; ++s) out.push_back(v[i] + (v[i + 1] - v[i]) * Rational(s, n));
  out.push_back(v.back());
  return out;
}

namespace {
void write_array(std::ostream& os, const std::string& key, const std::vector<Rational>& v) {
  os << key << " = [";
  for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", \"" : "\"") << rational_string(v[i]) << "\"";
  os << "]\n";
}
}  // namespace

SceneSpec refine(const SceneSpec& base, Regime regime, int level) {
  if (level < 0 || level > 20) throw BadInput("level", std::to_string(level), "must be between 0 and 20");
  const long n = 1L << level;
  const bool mesh = regime != Regime::rho, particles = regime != Regime::h;
  const long elements = static_cast<long>(base.vertices.size() - 1) * (mesh ? n : 1);
  const long count = static_cast<long>(base.particles.size() - 1) * (particles ? n : 1) + 1;
  if (elements > SceneLimits{}.max_elements || count > SceneLimits{}.max_particles)
    throw BadInput("levels", std::to_string(level + 1),
                   "level " + std::to_string(level) + " would need " + std::to_string(elements) +
                       " elements and " + std::to_string(count) + " particles (over the scene limits)");
  std::ostringstream toml;
  toml << "[mesh]\n";
  write_array(toml, "nodes", mesh ? subdivide(base.vertices, n) : base.vertices);
  toml << "order = " << base.order << "\n[particles]\n";
  write_array(toml, "positions", particles ? subdivide(base.particles, n) : base.particles);
  toml << "dilation = \"" << rational_string(particles ? Rational(base.rho / n) : base.rho) << "\"\n"
       << "window = \"" << base.window.name() << "\"\n"
       << "[enrichment]\nconsistency = " << base.m << "\n"
       << "[sample]\nderivatives = " << base.K << "\n";
  SceneSpec s = parse_scene(toml.str(), base.path + " (regime " + regime_name(regime) + ", level " +
                                            std::to_string(level) + ")");
  s.path = base.path;
  return s;
}

}  // namespace enrich::converge
