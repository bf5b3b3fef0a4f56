// `enrich converge-engines SCENE... [--points N] [--repeats R] [--csv FILE] [--report FILE]
//  [--plot DIR]`: forward error of α and N_j^ρ against the exact engine and
// time per point, for double, long double, MPFR 64/128/256/512 and exact,
// all timed in the same run (lib/converge/engine_cost.hpp).
#include "arith/errors.hpp"
#include "commands.hpp"
#include "converge/engine_cost.hpp"
#include "output/atomic_write.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_converge_engines(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenes;
    std::string csv, plot, report;
    int points = 24, repeats = 5;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("converge-engines",
                                 "error against run time of the engines: forward error of alpha and N_j^rho vs exact");
  sub->add_option("scenes", opt->scenes, "scene files (TOML)")->required();
  sub->add_option("--points", opt->points, "sample points per scene (default 24)");
  sub->add_option("--repeats", opt->repeats, "timed repeats, the median is reported (default 5)");
  sub->add_option("--csv", opt->csv, "write the table as CSV to FILE");
  sub->add_option("--report", opt->report, "write the table as JSON to FILE (atomically)");
  sub->add_option("--plot", opt->plot, "write DIR/engines-error-vs-time.png (gnuplot)");
  sub->add_flag("--quiet", opt->quiet, "no progress lines on stderr");
  return [opt] {
    if (opt->points < 1 || opt->points > 10000) throw BadInput("--points", std::to_string(opt->points), "must be 1..10000");
    if (opt->repeats < 1 || opt->repeats > 1000) throw BadInput("--repeats", std::to_string(opt->repeats), "must be 1..1000");
    std::vector<SceneSpec> scenes;
    for (const auto& path : opt->scenes) scenes.push_back(read_scene(path));
    std::vector<converge::EngineCost> rows;
    for (const auto& s : scenes) {
      auto r = converge::engine_costs(s, opt->points, opt->repeats, opt->quiet ? nullptr : &std::cerr);
      rows.insert(rows.end(), r.begin(), r.end());
    }
    if (!opt->csv.empty()) write_file_atomically(opt->csv, converge::engine_costs_csv(rows));
    if (!opt->report.empty()) write_file_atomically(opt->report, converge::engine_costs_json(rows).dump(2) + "\n");
    if (!opt->plot.empty()) converge::plot_engine_costs(rows, opt->plot);
    converge::print_engine_costs(std::cout, rows, opt->points, opt->repeats);
    return exit_ok;
  };
}

}  // namespace enrich::cli
