// The audit's outputs: the JSON report (keys C_M, worst_x, kappa_max,
// singular_points, levels, double_error_eps_max, ...) and the text tables.
#pragma once

#include "audit/scene_audit.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace enrich::audit {

nlohmann::json to_json(const SceneAudit& audit);

/// The readable summary of one scene.
void print_audit(std::ostream& os, const SceneAudit& audit);

/// One row per scene: κ∞ max beside the largest N_j^ρ error of the plain
/// LU, weighted QR and engine solves (the README table).
void print_error_table(std::ostream& os, const std::vector<SceneAudit>& audits);

/// A figure for reports: a JSON number when it fits a double, else a string
/// "~1eN" (κ of the unscaled basis can exceed 1e308).
nlohmann::json approx(const Rational& q);
std::string approx_text(const Rational& q);

}  // namespace enrich::audit
