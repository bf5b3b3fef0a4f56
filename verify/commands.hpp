// The `enrich` subcommands: thin layers that parse arguments, call the
// library and print. Each returns an exit code (errors.hpp).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace enrich::cli {

/// Registers a subcommand; `action` runs when it is chosen and returns the exit code.
using Action = std::function<int()>;
Action add_run(CLI::App& app);
Action add_eval(CLI::App& app);
Action add_plot(CLI::App& app);
Action add_golden(CLI::App& app);
Action add_converge(CLI::App& app);
Action add_converge_engines(CLI::App& app);
Action add_converge_cost(CLI::App& app);
Action add_audit(CLI::App& app);
Action add_solve(CLI::App& app);
Action add_prove(CLI::App& app);

}  // namespace enrich::cli
