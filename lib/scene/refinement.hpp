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

/// Refuses (BadInput naming `field` = `levels`, after the scene's path) a
/// study of `levels` levels l = 0..levels − 1 of subdivide(base, 2^l, 2^l)
/// — the mesh alone or the particles alone when `particles` or `mesh` is
/// false — whose last level would exceed the scene limits on elements or
/// particles: called before any level is computed.
void check_refinement_limits(const SceneSpec& base, int levels, const std::string& field, bool mesh = true,
                             bool particles = true);

}  // namespace enrich
