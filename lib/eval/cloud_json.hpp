// `enrich eval` on a point cloud: N_j and its gradient and Hessian, the GMLS
// coefficients, M(x), and at every point the consistency (2.5) against its
// round-off allowance, or the exact reason of a singular M(x).
#pragma once

#include "arith/engine_spec.hpp"
#include "scene/cloud_scene.hpp"

#include <nlohmann/json.hpp>

namespace enrich {

/// {"engine", "dimension", "m", "basis", "rho", "window", "derivatives",
/// "points": [{"x", "neighbours", "active", "particles": [{"index", "x",
/// "N", "gradient", "hessian", "diffuse"}], "consistency"} or {"x",
/// "singular": {"rank", "size", "reason", "vanishing"}}], "summary"}, values
/// in the engine's format (exact "n/d" strings, round-trip numbers for
/// double, decimal strings for long double and MPFR). Derivatives are in x:
/// "gradient"[i] = ∂N_j/∂x_i, "hessian"[i][k] = ∂²N_j/∂x_i∂x_k.
nlohmann::json cloud_to_json(const CloudSpec& cloud, const std::vector<CloudSamplePoint>& points,
                             const EngineSpec& engine, int K, bool diffuse);

}  // namespace enrich
