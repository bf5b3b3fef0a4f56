// The points an audit visits (`enrich audit`, issue "Conditioning audit"):
// `samples` points per element, every breakpoint where the pattern Λ_x^ρ of
// Hypothesis 2.1 or the data change — FE nodes, the support edges x_j ± ρ,
// the window's own breakpoints x_j ± r ρ, the domain ends — and the scene's
// own sample points. Each point says what it is.
#pragma once

#include "scene/scene.hpp"

#include <string>
#include <vector>

namespace enrich::audit {

struct AuditPoint {
  SamplePoint point;
  std::string kind;  ///< "sample", "fe-node", "support-edge", "window-break", "domain-end", "scene"
};

/// Ascending, without repeats (a point that is several things keeps the
/// most specific kind: domain-end, fe-node, support-edge, window-break,
/// scene, sample). Throws BadInput beyond SceneLimits::max_points.
std::vector<AuditPoint> audit_points(const SceneSpec& scene, int samples);

}  // namespace enrich::audit
