#include "converge/refine.hpp"

#include "scene/gram_regularity.hpp"
#include "scene/refinement.hpp"

#include <string>

namespace enrich::converge {

SceneSpec refine(const SceneSpec& base, Regime regime, int level) {
  if (level < 0 || level > 20) throw BadInput("level", std::to_string(level), "must be between 0 and 20");
  const long n = 1L << level;
  const bool mesh = regime != Regime::rho, particles = regime != Regime::h;
  check_refinement_limits(base, level + 1, "level", mesh, particles);
  SceneSpec s = subdivide(base, mesh ? n : 1, particles ? n : 1);
  s.points.clear();
  require_regular_gram(s, base.path + " (regime " + regime_name(regime) + ", level " + std::to_string(level) + ")");
  return s;
}

}  // namespace enrich::converge
