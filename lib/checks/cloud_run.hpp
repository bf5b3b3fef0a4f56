// `enrich run` on a point cloud: the consistency (2.5) of N_j and of the GMLS
// coefficients at every sample point and derivative order, in every engine,
// exact in rationals and within the derived round-off allowance in floating
// point, with the forward error in ε against the reference engine (exact for
// a rational window, else MPFR at 256 bits). A point whose M(x) is singular
// is skipped in every engine alike (the reason is `audit`'s); one an engine
// refuses while the reference evaluates it fails that engine's check.
#pragma once

#include "arith/engine_spec.hpp"
#include "checks/runner.hpp"
#include "scene/cloud_scene.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace enrich {

/// engines empty: double and the reference.
SceneReport run_cloud(const CloudSpec& cloud, const std::vector<EngineSpec>& engines);
nlohmann::json cloud_report_json(const CloudSpec& cloud, const SceneReport& report);

}  // namespace enrich
