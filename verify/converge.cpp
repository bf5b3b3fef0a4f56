// `enrich converge SCENE [--regime both|h|rho] [--levels L] [--report FILE]
//  [--plot DIR] [--csv FILE]`: the interpolation error of u^h + u^ρ over
// refinement levels built from SCENE, fitted orders against Remark 3.3, and
// the Lemma 3.6 / Theorem 3.1 constants (lib/converge/).
#include "arith/errors.hpp"
#include "commands.hpp"
#include "converge/plot.hpp"
#include "converge/settings.hpp"
#include "converge/sweep.hpp"
#include "converge/sweep_report.hpp"
#include "converge/target.hpp"
#include "output/atomic_write.hpp"

#include <iostream>
#include <limits>
#include <memory>

namespace enrich::cli {

namespace {
// "dir/x.csv" + "-fits" → "dir/x-fits.csv".
std::string sibling(const std::string& path, const std::string& suffix) {
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + suffix + ".csv";
  return path.substr(0, dot) + suffix + path.substr(dot);
}
}  // namespace

Action add_converge(CLI::App& app) {
  struct Options {
    std::string scene, regime, engine, report, plot, csv;
    int levels = 0, fit_levels = 0, per_element = 0, threads = 1;
    std::vector<std::string> targets;
    bool quiet = false, no_times = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "converge", "interpolation error of u^h + u^rho over refinement levels, fitted orders vs Remark 3.3");
  sub->add_option("scene", opt->scene, "scene file (TOML, with an optional [converge] table)")->required();
  sub->add_option("--regime", opt->regime, "both (h and rho together), h (rho fixed), rho (h fixed)");
  sub->add_option("--levels", opt->levels, "number of refinement levels (default: the scene's, else 5)");
  sub->add_option("--fit-levels", opt->fit_levels, "levels in the least-squares fit (default 3)");
  sub->add_option("--per-element", opt->per_element, "sample points per element for the L-infinity norms");
  sub->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  sub->add_option("--target", opt->targets, converge::target_names());
  sub->add_option("--report", opt->report, "write the sweep as JSON to FILE");
  sub->add_option("--plot", opt->plot, "write PNG plots (gnuplot) into DIR");
  sub->add_option("--csv", opt->csv, "write FILE (errors), FILE-constants and FILE-fits (.csv)");
  sub->add_option("--threads", opt->threads, "threads for the sample points (default 1; the figures do not depend on it)");
  sub->add_flag("--quiet", opt->quiet, "no progress lines on stderr");
  sub->add_flag("--no-times", opt->no_times, "leave the run times out of the table and report (byte-identical reruns)");
  return [opt] {
    converge::ConvergeScene cs = converge::read_converge_scene(opt->scene);
    converge::apply_overrides(cs.settings, converge::Overrides{opt->regime, opt->levels, opt->fit_levels,
                                                               opt->per_element, opt->engine, opt->targets,
                                                               opt->threads});
    const auto& s = cs.settings;
    converge::SweepResult r = converge::run_sweep(cs.scene, s, opt->quiet ? nullptr : &std::cerr);
    if (opt->no_times)
      for (auto& l : r.levels) l.seconds = std::numeric_limits<double>::quiet_NaN();
    // Everything is computed before anything is written.
    if (!opt->report.empty()) write_file_atomically(opt->report, converge::sweep_json(r).dump(2) + "\n");
    if (!opt->csv.empty()) {
      write_file_atomically(opt->csv, converge::errors_csv(r));
      write_file_atomically(sibling(opt->csv, "-constants"), converge::constants_csv(r));
      write_file_atomically(sibling(opt->csv, "-fits"), converge::fits_csv(r));
    }
    if (!opt->plot.empty()) converge::plot_sweep(r, opt->plot);
    converge::print_sweep(std::cout, r);
    const bool exact_ok = converge::polynomials_reproduced(r);
    const bool met = converge::expectations_met(r, 0.2);
    const auto stated = std::count_if(r.fits.begin(), r.fits.end(), [](const auto& f) { return f.expected.has_value(); });
    // Without a stated order nothing is judged, and the line says so rather
    // than "met" (an empty pass); the exit code then reflects exactness only.
    if (stated == 0)
      std::cout << "\nno order is stated (converge.expected): the fitted orders are not judged";
    else
      std::cout << "\n" << (met ? "every stated order (" + std::to_string(stated) + ") is met within ±0.2"
                                 : std::string("a stated order is NOT met within ±0.2"));
    if (r.engine == "exact")
      std::cout << "; degree ≤ m polynomials " << (exact_ok ? "reproduced exactly (error 0) at every level"
                                                           : "NOT reproduced exactly");
    std::cout << "\n";
    return met && exact_ok ? exit_ok : exit_check_failed;
  };
}

}  // namespace enrich::cli
