// enrich: finite elements enriched with mesh-less particle shape functions.
// Every failure maps to one exit code and one line on stderr (errors.hpp).
#include "arith/errors.hpp"
#include "commands.hpp"
#include "output/atomic_write.hpp"
#include "suggest.hpp"
#include "output/version.hpp"

#include <iostream>
#include <map>

namespace {

// `--help` stops CLI11's parse before it reads the rest of argv, so an unknown
// command beside it (`enrich frob --help`) would print the top-level help and
// exit 0; it is refused as any other bad command line.
int help_or_refuse(CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  if (const std::string typo = enrich::cli::diagnose(app, argc, argv); !typo.empty()) {
    std::cerr << "enrich: " << typo << "\n";
    return enrich::exit_bad_input;
  }
  return app.exit(e);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace enrich;
  CLI::App app{"enrich: finite elements enriched with mesh-less (EFG/MLS) particle shape functions "
               "(Fernández-Méndez, Díez, Huerta)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("enrich ") + version);
  std::map<CLI::App*, cli::Action> actions;
  auto add = [&](cli::Action (*make)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    cli::Action act = make(app);
    actions[app.get_subcommands({})[before]] = std::move(act);
  };
  add(cli::add_run);
  add(cli::add_eval);
  add(cli::add_plot);
  add(cli::add_golden);
  add(cli::add_converge);
  add(cli::add_converge_engines);
  add(cli::add_converge_cost);
  add(cli::add_audit);
  add(cli::add_solve);
  add(cli::add_prove);
  if (argc == 1) {  // a bare call: the usage, as a bad command line
    std::cerr << app.help();
    return exit_bad_input;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::CallForHelp& e) {
    return help_or_refuse(app, argc, argv, e);
  } catch (const CLI::CallForAllHelp& e) {
    return help_or_refuse(app, argc, argv, e);
  } catch (const CLI::ParseError& e) {
    // A mistyped command or option is named with the nearest known one;
    // other parse errors (a missing value, a bad number) keep CLI11's text.
    const std::string typo = cli::diagnose(app, argc, argv);
    std::cerr << "enrich: " << (typo.empty() ? std::string(e.what()) : typo) << "\n";
    return exit_bad_input;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
    return exit_internal;
  } catch (const BadInput& e) {
    std::cerr << "enrich: bad input: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const WriteFailed& e) {
    std::cerr << "enrich: " << e.what() << "\n";
    return exit_write_failed;
  } catch (const NumericalBreakdown& e) {
    std::cerr << "enrich: numerical breakdown: " << e.what() << "\n";
    return exit_breakdown;
  } catch (const std::exception& e) {
    std::cerr << "enrich: internal error: " << e.what() << "\n";
    return exit_internal;
  }
}
