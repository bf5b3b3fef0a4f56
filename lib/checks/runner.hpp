// `enrich run`: evaluates a scene in each of its engines and runs its checks.
#pragma once

#include "checks/check_result.hpp"
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <vector>

namespace enrich {

struct SceneReport {
  std::string scene;
  std::vector<CheckResult> results;
  bool checks_by_default = false;  ///< the scene lists no checks: every check its sample allows ran
  nlohmann::json to_json(const SceneSpec& spec) const;
  /// No check failed (n/a counts as holding).
  bool all_hold() const;
};

/// Runs every check the scene lists in every engine it lists. Only what the
/// scene asks for is computed: no twin unless two engines are listed, no
/// derivative beyond sample.derivatives, no evaluation for checks not run.
SceneReport run_scene(const SceneSpec& scene);

/// The twin a floating engine is compared with: the exact engine if the
/// scene lists it, else the MPFR engine with the most bits above this one's.
std::optional<EngineSpec> reference_for(const SceneSpec& scene, const EngineSpec& engine);

}  // namespace enrich
