// Output of a convergence sweep: a readable report, JSON, and CSV tables.
#pragma once

#include "converge/sweep.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace enrich::converge {

/// Error table per target, fitted orders against Remark 3.3 (and the
/// scene's stated order), and the Lemma 3.6 / Theorem 3.1 constant table.
void print_sweep(std::ostream& os, const SweepResult& r);

nlohmann::json sweep_json(const SweepResult& r);

/// One row per level, target and k: the errors and local orders.
std::string errors_csv(const SweepResult& r);
/// One row per level and k: sup‖α^(k)‖, sup|N_j^ρ(k)| and the scaled constants.
std::string constants_csv(const SweepResult& r);
/// One row per target and k: the fitted order, the prediction, the stated order.
std::string fits_csv(const SweepResult& r);

/// True when every stated expectation is met within `tolerance`.
bool expectations_met(const SweepResult& r, double tolerance);

}  // namespace enrich::converge

namespace enrich::converge {
/// In the exact engine: true when every polynomial target of degree ≤ m has
/// error exactly 0 at every level and every k (the m-consistency (2.6)).
/// Always true in the floating engines (nothing is claimed exactly there).
bool polynomials_reproduced(const SweepResult& r);
}  // namespace enrich::converge
