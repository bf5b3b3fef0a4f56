// Refined scenes built directly from a base scene, every number exact: the
// one place that subdivides or tiles a scene.
//
//   subdivide  each element split into `mesh` equal elements and each gap
//              between neighbouring particles into `particles` equal gaps,
//              ρ divided by `particles`: a uniform particle pattern stays
//              uniform, so Λ_x^ρ of Hypothesis 2.1 repeats from level to
//              level (converge's regimes, the solve's levels).
//   tile       the scene tiled by r copies of itself shrunk by 1/r about a
//              (the audit's homothetic refinement): h, the spacing and ρ
//              divided together by r on the same domain.
#pragma once

#include "scene/scene.hpp"

#include <vector>

namespace enrich {

/// Each gap of an ascending sequence split into n equal gaps.
std::vector<Rational> subdivide(const std::vector<Rational>& ascending, long n);

/// The scene with its elements split by `mesh` and its particle gaps by
/// `particles` (ρ divided by `particles`); everything else as in `base`.
SceneSpec subdivide(const SceneSpec& base, long mesh, long particles);

/// The scene tiled by r copies of itself shrunk by 1/r about a: every vertex
/// and particle y becomes a + (y − a)/r + k (b − a)/r, k = 0..r−1 (shared end
/// points merged; particles outside [a, b] are kept only beyond the outer
/// ends, so a uniform scene stays uniform), ρ becomes ρ/r. The scene's own
/// sample points are dropped: the audit makes its own.
SceneSpec tile(const SceneSpec& scene, int r);

}  // namespace enrich
