// `enrich run SCENE... [--report FILE] [--engines E,...] [--quiet]`: the checks
// of each scene, a table on stdout, JSON with --report (written atomically);
// with more than one scene a progress line per scene on stderr.
#include "arith/errors.hpp"
#include "checks/cloud_run.hpp"
#include "checks/run_table.hpp"
#include "commands.hpp"
#include "output/atomic_write.hpp"
#include "output/version.hpp"

#include <chrono>
#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_run(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenes, engines;
    std::string report;
    bool quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("run", "run the checks each scene lists; exit 0 all hold, 1 a check fails, 2 bad input");
  sub->add_option("scenes", opt->scenes, "scene files (TOML)")->required();
  sub->add_option("--report", opt->report, "write a JSON report to FILE (atomically)");
  sub->add_option("--engines", opt->engines, "override the scenes' engines: double, long-double, exact, mpfr:BITS")
      ->delimiter(',');
  sub->add_flag("--quiet", opt->quiet, "no progress lines on stderr (printed when more than one scene is given)");
  return [opt] {
    // Read and validate every scene before computing anything.
    std::vector<SceneSpec> scenes;
    std::vector<CloudSpec> clouds;
    std::vector<EngineSpec> engines;
    for (const auto& name : opt->engines) engines.push_back(EngineSpec::parse_or_throw("--engines", name));
    for (const auto& path : opt->scenes) {
      if (is_cloud_scene(read_scene_text(path), path)) {
        clouds.push_back(read_cloud_scene(path));
        for (const auto& e : engines) check_cloud_engine(clouds.back(), e, "--engines");
        continue;
      }
      scenes.push_back(read_scene(path));
      if (!opt->engines.empty()) {
        scenes.back().engines.clear();
        for (const auto& name : opt->engines) {
          const auto e = EngineSpec::parse_or_throw("--engines", name);
          check_engine_allowed(scenes.back(), e);
          scenes.back().engines.push_back(e);
        }
      }
    }
    RunSummary summary;
    nlohmann::json json_scenes = nlohmann::json::array();
    const bool progress = !opt->quiet && scenes.size() > 1;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      const SceneSpec& scene = scenes[i];
      const auto start = std::chrono::steady_clock::now();
      if (progress) std::cerr << "run " << i + 1 << "/" << scenes.size() << ": " << scene.path << " ..." << std::flush;
      const SceneReport report = run_scene(scene);
      if (progress)
        std::cerr << " " << report.results.size() << " check result(s), "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
      print_table(std::cout, report);
      summary.add(report);
      json_scenes.push_back(report.to_json(scene));
    }
    for (const auto& cloud : clouds) {
      const SceneReport report = run_cloud(cloud, engines);
      print_table(std::cout, report);
      summary.add(report);
      json_scenes.push_back(cloud_report_json(cloud, report));
    }
    std::cout << "summary: " << summary.line() << "\n";
    if (!opt->report.empty()) {
      nlohmann::json doc{{"tool", "enrich"}, {"version", version}, {"scenes", json_scenes},
                         {"summary", {{"scenes", summary.scenes}, {"pass", summary.pass},
                                      {"fail", summary.fail}, {"not_applicable", summary.not_applicable},
                                      {"partial", summary.partial}}}};
      write_file_atomically(opt->report, doc.dump(2) + "\n");
    }
    return summary.fail > 0 ? exit_check_failed : exit_ok;
  };
}

}  // namespace enrich::cli
