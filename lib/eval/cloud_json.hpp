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

/// The derivative order asked of a cloud (K < 0: the scene's), refused with
/// BadInput naming `field` above 2 or above the window's smoothness.
int cloud_derivatives(const CloudSpec& cloud, int K, const std::string& field);

/// `enrich eval`'s request on a cloud, validated (BadInput naming --x,
/// --engine, --derivatives, --diffuse): the points `xs` ("x,y[,z]", exact),
/// or the scene's sample points when there are none; K < 0 the scene's
/// derivatives; diffuse −2 the scene's sample.diffuse, −1 none, D ≥ 0 the
/// GMLS coefficients of the orders K asks for. The Python module's too.
nlohmann::json evaluate_cloud_request(const CloudSpec& cloud, const std::vector<std::string>& xs,
                                      const std::string& engine, int K, int diffuse);

}  // namespace enrich
