// `enrich converge-cost SCENE [--levels L] [--per-element N] [--repeats R]
//  [--csv FILE] [--report FILE] [--plot DIR]`: interpolation error against DOFs and wall time
// for FE of order p, FE of order m and FE p + particles to order m, for a
// smooth (sin) and a steep (atan50) target (lib/converge/discretisation_cost.hpp).
#include "arith/errors.hpp"
#include "commands.hpp"
#include "converge/discretisation_cost.hpp"
#include "output/atomic_write.hpp"

#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_converge_cost(CLI::App& app) {
  struct Options {
    std::string scene, csv, plot, report;
    int levels = 7, per_element = 16, repeats = 5;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("converge-cost",
                                 "error against DOFs and wall time: FE order p, FE order m, FE p + particles to m");
  sub->add_option("scene", opt->scene, "base scene (TOML); refined with h and rho together")->required();
  sub->add_option("--levels", opt->levels, "refinement levels (default 7)");
  sub->add_option("--per-element", opt->per_element, "sample points per element (default 16)");
  sub->add_option("--repeats", opt->repeats, "timed repeats, the median is reported (default 5)");
  sub->add_option("--csv", opt->csv, "write the table as CSV to FILE");
  sub->add_option("--report", opt->report, "write the table as JSON to FILE (atomically)");
  sub->add_option("--plot", opt->plot, "write DIR/dofs-*.png and DIR/time-*.png (gnuplot)");
  sub->add_flag("--quiet", opt->quiet, "no progress lines on stderr");
  return [opt] {
    if (opt->levels < 1 || opt->levels > 16) throw BadInput("--levels", std::to_string(opt->levels), "must be 1..16");
    if (opt->per_element < 1 || opt->per_element > 4096)
      throw BadInput("--per-element", std::to_string(opt->per_element), "must be 1..4096");
    if (opt->repeats < 1 || opt->repeats > 1000) throw BadInput("--repeats", std::to_string(opt->repeats), "must be 1..1000");
    const SceneSpec scene = read_scene(opt->scene);
    require_enriched(scene, "converge-cost");
    require_one_dilation(scene, "converge-cost");
    const auto rows = converge::discretisation_costs(scene, opt->levels, opt->per_element, opt->repeats,
                                                     opt->quiet ? nullptr : &std::cerr);
    if (!opt->csv.empty()) write_file_atomically(opt->csv, converge::discretisation_costs_csv(rows));
    if (!opt->report.empty()) write_file_atomically(opt->report, converge::discretisation_costs_json(rows).dump(2) + "\n");
    if (!opt->plot.empty()) converge::plot_discretisation_costs(rows, scene.order, scene.m, opt->plot);
    converge::print_discretisation_costs(std::cout, rows, opt->per_element, opt->repeats);
    return exit_ok;
  };
}

}  // namespace enrich::cli
