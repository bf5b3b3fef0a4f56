// `enrich eval`: the engine's objects at given points, as JSON.
#pragma once

#include "arith/engine_spec.hpp"
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

namespace enrich {

/// {"engine", "p", "m", "rho", "points": [{"x", "element", "fe", "gram", "T",
/// "alpha", "particles", "lemma33"}]} with values in the engine's format:
/// exact "n/d" strings, round-trip JSON numbers for double, decimal strings
/// with enough digits for long double and MPFR. With diffuse = D ≥ 0 (MLS
/// mode) every particle also gets "diffuse": [c_j^(0), …, c_j^(D)], the
/// diffuse (GMLS) operator coefficients (core/right_hand_side.hpp), and the
/// top level "diffuse": D.
nlohmann::json evaluate_to_json(const SceneSpec& scene, const std::vector<SamplePoint>& points,
                                const EngineSpec& engine, int K, int diffuse = -1);

}  // namespace enrich
