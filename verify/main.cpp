// enrich: finite elements enriched with mesh-less particle shape functions.
// Every failure maps to one exit code and one line on stderr (errors.hpp).
#include "commands.hpp"
#include "errors.hpp"
#include "report.hpp"

#include <iostream>
#include <map>

int main(int argc, char** argv) {
  using namespace enrich;
  CLI::App app{"enrich: finite elements enriched with mesh-less (EFG/MLS) particle shape functions "
               "(Fernández-Méndez, Díez, Huerta)"};
  app.require_subcommand(1);
  std::map<CLI::App*, cli::Action> actions;
  auto add = [&](cli::Action (*make)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    cli::Action act = make(app);
    actions[app.get_subcommands({})[before]] = std::move(act);
  };
  add(cli::add_run);
  add(cli::add_eval);
  add(cli::add_golden);
  add(cli::add_converge);
  add(cli::add_converge_engines);
  add(cli::add_converge_cost);
  add(cli::add_audit);
  add(cli::add_solve);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "enrich: " << e.what() << "\n";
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
