// Error against run time, engines: for fixed scenes, the forward error of
// α^(k) (2.7) and d^k N_j^ρ (2.4), (3.24) of each engine against the exact
// engine, and the time per point of evaluate() — every engine timed in the
// same run on the same points, the median of repeats.
#pragma once

#include "arith/engine_spec.hpp"
#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace enrich::converge {

struct EngineCost {
  std::string scene, engine;
  double alpha_error = 0;  ///< max_x max_k ‖α_S^(k) − α^(k)‖∞ / ‖α^(k)‖∞ (exact: 0, the reference)
  double N_error = 0;      ///< max_x max_k max_j |N_S − N| / max_j |N|
  double seconds_per_point = 0;
  double ratio_to_double = 0;
  double condition = 0;    ///< max_x κ_∞(M(x)) from the exact M and M⁻¹
};

/// The engines of the table: double, long double, MPFR 64/128/256/512, exact.
std::vector<EngineSpec> cost_engines();

/// `points` equispaced sample points of the scene's mesh (dense_sample,
/// thinned), derivative orders 0..scene.K, `repeats` timed repeats.
std::vector<EngineCost> engine_costs(const SceneSpec& scene, int points, int repeats, std::ostream* progress);

void print_engine_costs(std::ostream& os, const std::vector<EngineCost>& rows, int points, int repeats);
std::string engine_costs_csv(const std::vector<EngineCost>& rows);
/// The same rows as JSON: {"rows": [{"scene", "engine", "condition_M", ...}]}.
nlohmann::json engine_costs_json(const std::vector<EngineCost>& rows);
/// DIR/engines-error-vs-time.png: forward error of N_j^ρ against time per point.
void plot_engine_costs(const std::vector<EngineCost>& rows, const std::string& dir);

}  // namespace enrich::converge
