#include "converge/refine.hpp"

#include "scene/refinement.hpp"

#include <string>

namespace enrich::converge {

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
  SceneSpec s = subdivide(base, mesh ? n : 1, particles ? n : 1);
  s.points.clear();
  require_regular_gram(s, base.path + " (regime " + regime_name(regime) + ", level " + std::to_string(level) + ")");
  return s;
}

}  // namespace enrich::converge
