// Homothetic refinement of a scene (Hypothesis 2.1): h, the particle
// spacing and ρ divided together by the level r, on the same domain.
#pragma once

#include "scene/scene.hpp"

namespace enrich::audit {

/// The scene tiled by r copies of itself shrunk by 1/r about a: every
/// vertex and particle y becomes a + (y − a)/r + k (b − a)/r, k = 0..r−1
/// (shared end points merged; particles outside [a, b] are kept only
/// beyond the outer ends, so a uniform scene stays uniform), ρ becomes ρ/r.
/// The scene's own sample points are dropped; the audit makes its own.
SceneSpec refine(const SceneSpec& scene, int r);

}  // namespace enrich::audit
