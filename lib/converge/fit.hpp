// Observed orders of convergence: the least-squares slope of log e against
// log t (t = h or ρ) over chosen levels, and the local order between two
// consecutive levels, log(e_ℓ/e_{ℓ+1}) / log(t_ℓ/t_{ℓ+1}).
#pragma once

#include <optional>
#include <vector>

namespace enrich::converge {

/// Slope of the least-squares line through (log t_i, log e_i); nullopt with
/// fewer than two usable points (e > 0 and t > 0) or equal t's.
std::optional<double> fitted_order(const std::vector<double>& t, const std::vector<double>& e);

/// log(e0/e1) / log(t0/t1); nullopt when either error is 0.
std::optional<double> local_order(double t0, double e0, double t1, double e1);

}  // namespace enrich::converge
