// Error against run time, discretisations: for a smooth target (sin) and a
// steep one (atan50), the interpolation error ‖u − Π u‖∞ (and its first
// derivative where K ≥ 1) on the dense sample against degrees of freedom and
// wall time, for
//   fe-p        FE of order p under h-refinement (2.2) alone,
//   fe-m        FE of order m on the same meshes,
//   fe-p+rho    FE of order p enriched with particles to order m (2.1),
// the meshes and particles refined together (regime both) from the scene.
// Wall time: building the interpolant (nodal values) and evaluating it and
// its derivatives at every sample point, median of repeats.
#pragma once

#include "scene/scene.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace enrich::converge {

struct DiscretisationCost {
  std::string scene, method, target;
  int level = 0;
  long dofs = 0;
  double h = 0;
  std::vector<double> error;  ///< per k
  double seconds = 0;
};

std::vector<DiscretisationCost> discretisation_costs(const SceneSpec& scene, int levels, int per_element,
                                                     int repeats, std::ostream* progress);

void print_discretisation_costs(std::ostream& os, const std::vector<DiscretisationCost>& rows, int per_element,
                                int repeats);
std::string discretisation_costs_csv(const std::vector<DiscretisationCost>& rows);
/// The same rows as JSON: {"rows": [{"scene", "method", "target", "level", "dofs", "h", "error", "seconds"}]}.
nlohmann::json discretisation_costs_json(const std::vector<DiscretisationCost>& rows);
/// DIR/dofs-<target>.png (error against DOFs, slopes −(p+1) and −(m+1)) and
/// DIR/time-<target>.png (error against wall time), k = 0.
void plot_discretisation_costs(const std::vector<DiscretisationCost>& rows, int p, int m, const std::string& dir);

}  // namespace enrich::converge
