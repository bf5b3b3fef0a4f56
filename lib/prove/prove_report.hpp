// What `enrich prove` prints: a table per scene and the JSON report
// (verify/README.md "prove"). Numbers are decimal strings with `digits`
// significant digits, rounded outwards so that a printed enclosure still
// encloses; exact points are reduced "n/d".
#pragma once

#include "prove/prove_scene.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace enrich::prove {

/// `times` false leaves the run time out (deterministic output for data/reports/).
void print_table(std::ostream& out, const SceneProof& proof, int digits, bool times = true);
nlohmann::json to_json(const SceneProof& proof, int digits);

}  // namespace enrich::prove
