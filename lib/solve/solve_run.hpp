// `enrich solve`: every refinement level of a solve scene, in the primary
// engine with the double diagnostics (exact nullity, SuiteSparseQR's rank,
// condition estimates) and, on small levels, the twin engine and the FE-only
// comparison at equal DOFs. The result is the JSON report; the table, CSV
// and plots are drawn from it (solve_output.hpp).
#pragma once

#include "arith/engine_spec.hpp"
#include "solve/solve_spec.hpp"

#include <nlohmann/json.hpp>

#include <optional>

namespace enrich::solve {

struct SolveRunOptions {
  std::optional<int> levels;        ///< overrides solve.levels
  EngineSpec engine;                ///< primary engine (default double)
  bool verbose = true;              ///< progress on stderr
};

nlohmann::json run_solve(const SolveSpec& spec, const SolveRunOptions& options);

/// Observed order log(e_{l−1}/e_l)/log(h_{l−1}/h_l); nullopt if undefined.
std::optional<double> observed_order(double e_prev, double e, double h_prev, double h);

/// Peak resident memory of the process so far, MiB (getrusage).
double peak_rss_mib();

}  // namespace enrich::solve
