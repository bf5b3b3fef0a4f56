#include "audit/audit_points.hpp"

#include <algorithm>
#include <map>

namespace enrich::audit {

std::vector<AuditPoint> audit_points(const SceneSpec& s, int samples) {
  // Lower rank wins when one point is several things.
  static const std::map<std::string, int> rank{{"domain-end", 0}, {"fe-node", 1}, {"support-edge", 2},
                                               {"window-break", 3}, {"scene", 4}, {"sample", 5}};
  std::vector<AuditPoint> pts;
  auto add = [&](const Rational& x, const std::string& kind) {
    if (x < s.a() || x > s.b()) return;
    pts.push_back({{x, rational_string(x)}, kind});
    if (pts.size() > static_cast<std::size_t>(SceneLimits{}.max_points))
      throw BadInput(s.path + ": audit points", "more than " + std::to_string(SceneLimits{}.max_points),
                     "lower --samples or audit a smaller scene");
  };
  add(s.a(), "domain-end");
  add(s.b(), "domain-end");
  for (std::size_t e = 0; e + 1 < s.vertices.size(); ++e) {
    const Rational h = s.vertices[e + 1] - s.vertices[e];
    for (int l = 0; l <= s.order; ++l) add(s.vertices[e] + h * Rational(l, s.order), "fe-node");
    for (int i = 1; i < samples; ++i) add(s.vertices[e] + h * Rational(i, samples), "sample");
  }
  std::vector<Rational> window_breaks;
  for (const auto& r : s.window.breakpoints())
    if (r != "1") window_breaks.push_back(*parse_rational(r));
  for (std::size_t j = 0; j < s.particles.size(); ++j) {
    const Rational& xj = s.particles[j];
    const Rational& rho = s.per_particle() ? s.dilations[j] : s.rho;
    add(xj - rho, "support-edge");
    add(xj + rho, "support-edge");
    for (const auto& r : window_breaks) {
      add(xj - r * rho, "window-break");
      add(xj + r * rho, "window-break");
    }
  }
  for (const auto& p : s.points) pts.push_back({p, "scene"});
  std::stable_sort(pts.begin(), pts.end(), [&](const AuditPoint& u, const AuditPoint& v) {
    return u.point.x < v.point.x || (u.point.x == v.point.x && rank.at(u.kind) < rank.at(v.kind));
  });
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](const AuditPoint& u, const AuditPoint& v) { return u.point.x == v.point.x; }),
            pts.end());
  return pts;
}

}  // namespace enrich::audit
