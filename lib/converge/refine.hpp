// Refinement levels built from a base scene (Remark 3.3, Hypothesis 2.1).
//
// Level ℓ divides every element into 2^ℓ equal elements (regimes both, h)
// and/or every gap between neighbouring particles into 2^ℓ equal gaps with
// ρ divided by 2^ℓ (regimes both, rho). Uniform particles stay uniform, so
// the normalised pattern Λ_x^ρ of Hypothesis 2.1 repeats from level to level.
// The refined scene is written out as scene TOML and read back through
// parse_scene, so it passes every check a scene file passes — M(x) regular
// everywhere (Remark 2.3) included.
#pragma once

#include "converge/regime.hpp"
#include "scene/scene.hpp"

namespace enrich::converge {

SceneSpec refine(const SceneSpec& base, Regime regime, int level);

/// Each gap of an ascending sequence split into n equal gaps.
std::vector<Rational> subdivide(const std::vector<Rational>& v, long n);

}  // namespace enrich::converge
