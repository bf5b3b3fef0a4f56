// `enrich solve SCENE [--levels L] [--engine E] [--report FILE] [--plot DIR] [--csv FILE]`:
// the enriched Galerkin solve of −(κu′)′ + cu = f on every refinement level;
// a table on stdout, JSON / CSV / plot on request (written atomically).
// Exit 0, or 1 when an expected order of the scene is not reached; 3 when a
// file cannot be written, the plot included (gnuplot missing or failing).
#include "arith/errors.hpp"
#include "commands.hpp"
#include "output/atomic_write.hpp"
#include "solve/solve_output.hpp"
#include "solve/solve_run.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_solve(CLI::App& app) {
  struct Options {
    std::string scene, engine = "double", report, plot, csv;
    int levels = 0;
    bool quiet = false, no_times = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("solve", "enriched Galerkin solve of -(k u')' + c u = f with the scene's manufactured solution");
  sub->add_option("scene", opt->scene, "solve scene (TOML with [problem] and [solve])")->required();
  sub->add_option("--levels", opt->levels, "number of refinement levels (default: solve.levels)")->check(CLI::Range(1, 20));
  sub->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  sub->add_option("--report", opt->report, "write the JSON report to FILE");
  sub->add_option("--plot", opt->plot, "write convergence.{dat,gp,png} into DIR");
  sub->add_option("--csv", opt->csv, "write one CSV row per level to FILE");
  sub->add_flag("--quiet", opt->quiet, "no progress on stderr");
  sub->add_flag("--no-times", opt->no_times,
                "leave run times and memory out of the table, CSV and report (byte-identical reruns)");
  return [opt] {
    const solve::SolveSpec spec = solve::read_solve_scene(opt->scene);
    const auto engine = EngineSpec::parse_or_throw("--engine", opt->engine);
    solve::SolveRunOptions run{opt->levels > 0 ? std::optional<int>(opt->levels) : std::nullopt, engine, !opt->quiet};
    nlohmann::json report = solve::run_solve(spec, run);
    if (opt->no_times) solve::drop_times(report);
    const bool holds = solve::check_solve_report(report);
    solve::print_solve_table(std::cout, report);
    if (!opt->report.empty()) write_file_atomically(opt->report, report.dump(2) + "\n");
    if (!opt->csv.empty()) write_file_atomically(opt->csv, solve::solve_csv(report));
    if (!opt->plot.empty()) {
      solve::write_solve_plot(opt->plot, report);
      std::cout << "wrote " << solve::solve_plot_png(opt->plot, report) << "\n";
    }
    return holds ? exit_ok : exit_check_failed;
  };
}

}  // namespace enrich::cli
