// Refinement levels built from a base scene (Remark 3.3, Hypothesis 2.1).
//
// Level ℓ divides every element into 2^ℓ equal elements (regimes both, h)
// and/or every gap between neighbouring particles into 2^ℓ equal gaps with
// ρ divided by 2^ℓ (regimes both, rho). Uniform particles stay uniform, so
// the normalised pattern Λ_x^ρ of Hypothesis 2.1 repeats from level to level.
// The level is built directly (scene/refinement.hpp) and held to the scene
// reader's limits and to M(x) regular everywhere (Remark 2.3), as a scene
// file would be.
#pragma once

#include "converge/regime.hpp"
#include "scene/scene.hpp"

namespace enrich::converge {

SceneSpec refine(const SceneSpec& base, Regime regime, int level);

}  // namespace enrich::converge
