// The solve report drawn from its JSON: a table for the terminal, CSV, and a
// gnuplot convergence plot; and the expected-order checks.
#pragma once

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>

namespace enrich::solve {

void print_solve_table(std::ostream& os, const nlohmann::json& report);
/// Removes the run times ("seconds", at every depth) and the memory
/// ("peak_rss_mib") from a report (`solve --no-times`): what is left is the
/// same bytes on every run of the same build.
void drop_times(nlohmann::json& report);
std::string solve_csv(const nlohmann::json& report);

/// Writes DIR/convergence.dat, DIR/convergence.gp and DIR/convergence.png
/// (errors against DOFs, log–log) through the gnuplot runner. Throws
/// WriteFailed when gnuplot is missing or fails: a plot asked for and not
/// drawn is a failed write, not a note.
void write_solve_plot(const std::string& dir, const nlohmann::json& report);
/// The PNG that write_solve_plot draws in `dir`.
std::string solve_plot_png(const std::string& dir, const nlohmann::json& report);

/// Adds report["checks"]: the quadrature (every level's status "met" or
/// "round-off", quadrature_choice.hpp) and each expected order against the
/// last observed order, holding when observed ≥ expected − order_slack.
/// True if all hold.
bool check_solve_report(nlohmann::json& report);
inline constexpr double order_slack = 0.2;  ///< asymptotic orders are approached, not met exactly

}  // namespace enrich::solve
