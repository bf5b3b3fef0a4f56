// `enrich golden generate SCENE... [--out DIR]`: exact golden values (JSON + CSV).
// `enrich golden check [GOLDEN...] [--engine E]`: recompute and compare (exit 1 over an allowance).
// `enrich golden compare GOLDEN THEIRS.csv`: another code's values against the golden ones.
#include "arith/errors.hpp"
#include "commands.hpp"
#include "golden/check.hpp"
#include "golden/generate.hpp"
#include "output/atomic_write.hpp"
#include "output/version.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_golden(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenes, goldens;
    std::string out = "data/golden", engine = "double", golden, theirs, report;
    bool update = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("golden", "golden values: generate (exact), check an engine, compare another code's CSV");
  sub->require_subcommand(1);
  auto* gen = sub->add_subcommand("generate", "evaluate scenes in the exact engine and write DIR/<scene>.json and .csv");
  gen->add_option("scenes", opt->scenes, "scene files (TOML)")->required();
  gen->add_option("--out", opt->out, "output directory (default data/golden)");
  gen->add_flag("--update", opt->update, "overwrite golden files whose content differs (default: refuse, exit 2)");
  auto* chk = sub->add_subcommand("check", "recompute every golden value; exit 1 when one exceeds its allowance");
  chk->add_option("goldens", opt->goldens, "golden JSON files (default: data/golden/*.json)");
  chk->add_option("--engine", opt->engine, "double (default), long-double, exact, mpfr:BITS");
  chk->add_option("--report", opt->report, "also write the results as JSON to FILE (atomically)");
  auto* cmp = sub->add_subcommand("compare", "compare another code's CSV (golden layout) with a golden file");
  cmp->add_option("golden", opt->golden, "golden JSON file")->required();
  cmp->add_option("theirs", opt->theirs, "CSV: scene,x,quantity,indices,exact,double")->required();
  cmp->add_option("--report", opt->report, "also write the results as JSON to FILE (atomically)");

  return [opt, gen, chk] {
    if (gen->parsed()) {
      // Everything is computed before anything is written.
      std::vector<golden::GoldenFile> files;
      for (const auto& s : opt->scenes) files.push_back(golden::generate_golden(s, version));
      golden::write_golden_files(files, opt->out, opt->update);
      for (const auto& g : files) {
        std::size_t n = 0;
        for (const auto& p : g.points) n += p.values.size();
        std::cout << golden::json_path(opt->out, g.name) << ", " << golden::csv_path(opt->out, g.name) << ": "
                  << g.points.size() << " points, " << n << " values\n";
      }
      return exit_ok;
    }
    if (chk->parsed()) {
      const auto engine = EngineSpec::parse_or_throw("--engine", opt->engine);
      std::vector<std::string> goldens = opt->goldens;
      if (goldens.empty()) {
        if (!std::filesystem::is_directory("data/golden"))
          throw BadInput("goldens", "(none)", "give golden files, or run from the repository root (data/golden/)");
        for (const auto& e : std::filesystem::directory_iterator("data/golden"))
          if (e.path().extension() == ".json") goldens.push_back(e.path().generic_string());
        std::sort(goldens.begin(), goldens.end());
      }
      bool failed = false;
      nlohmann::json files = nlohmann::json::array();
      std::vector<std::string> skipped;
      for (const auto& path : goldens) {
        // The catalogue in the exact engine: its MPFR reference files (the
        // Gaussian) are listed as not checked; named on the command line, refused.
        if (opt->goldens.empty() && engine.kind == EngineSpec::Kind::exact && !golden::holds_exact_values(path)) {
          std::cout << "golden " << path << ": NOT CHECKED in exact (MPFR reference values of a window that is not "
                                            "rational; check it in double or mpfr)\n";
          skipped.push_back(path);
          continue;
        }
        const auto out = golden::check_golden(path, engine);
        golden::print_outcome(std::cout, out);
        files.push_back(golden::outcome_json(out));
        failed = failed || out.failed();
      }
      if (!opt->report.empty())
        write_file_atomically(opt->report, nlohmann::json{{"tool", "enrich"}, {"version", version},
                                                          {"command", "golden check"}, {"engine", engine.name()},
                                                          {"files", files}, {"not_checked", skipped},
                                                          {"result", failed ? "fail" : "pass"}}
                                                   .dump(2) + "\n");
      std::cout << "summary: " << goldens.size() - skipped.size() << " golden file(s) checked in " << engine.name()
                << (skipped.empty() ? "" : ", " + std::to_string(skipped.size()) + " not checked") << ": "
                << (failed ? "FAIL" : "all values within their allowances") << "\n";
      return failed ? exit_check_failed : exit_ok;
    }
    const auto out = golden::compare_golden(opt->golden, opt->theirs);
    golden::print_outcome(std::cout, out);
    if (!opt->report.empty()) {
      nlohmann::json doc = golden::outcome_json(out);
      doc["tool"] = "enrich";
      doc["version"] = version;
      doc["command"] = "golden compare";
      write_file_atomically(opt->report, doc.dump(2) + "\n");
    }
    return out.failed() ? exit_check_failed : exit_ok;
  };
}

}  // namespace enrich::cli
