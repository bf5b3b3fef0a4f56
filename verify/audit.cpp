// `enrich audit SCENE... [--samples N] [--refine 1,2,4] [--basis B] [--report FILE] [--plot DIR] [--table] [--quiet]`:
// the conditioning audit of M(x) (lib/audit/scene_audit.hpp). Scenes whose
// M(x) is singular somewhere are read too: the audit finds and explains
// those points (Remark 2.3); so are point clouds ([cloud], audit/cloud_audit.hpp).
// Exit 0 when every scene meets the engine's accuracy goal, 1 otherwise, 2 on
// bad input.
#include "arith/errors.hpp"
#include "audit/audit_plots.hpp"
#include "audit/audit_report.hpp"
#include "audit/cloud_audit.hpp"
#include "commands.hpp"
#include "output/atomic_write.hpp"
#include "output/version.hpp"

#include <chrono>
#include <iostream>
#include <memory>

namespace enrich::cli {

Action add_audit(CLI::App& app) {
  struct Options {
    std::vector<std::string> scenes;
    int samples = 4, threads = 1;
    std::vector<int> refine{1};
    std::string basis = "scaled", report, plot;
    bool table = false, quiet = false;
  };
  auto opt = std::make_shared<Options>();
  auto* sub = app.add_subcommand("audit", "conditioning audit of the Gram matrix M(x): rank, C^M, kappa, double errors");
  sub->add_option("scenes", opt->scenes, "scene files (TOML)")->required();
  sub->add_option("--samples", opt->samples, "points per element besides the breakpoints (default 4)");
  sub->add_option("--refine", opt->refine, "homothetic refinement levels, e.g. 1,2,4 (default 1)")->delimiter(',');
  sub->add_option("--basis", opt->basis, "scaled (default), global or legendre");
  sub->add_option("--report", opt->report, "write a JSON report to FILE (atomically)");
  sub->add_option("--plot", opt->plot, "write PNG plots (gnuplot) into DIR");
  sub->add_option("--threads", opt->threads, "threads for the points (default 1; the figures do not depend on it)");
  sub->add_flag("--table", opt->table, "end with a markdown table of kappa against the double errors");
  sub->add_flag("--quiet", opt->quiet, "no progress lines on stderr");
  return [opt] {
    audit::AuditOptions options;
    if (opt->samples < 1 || opt->samples > SceneLimits{}.max_per_element)
      throw BadInput("--samples", std::to_string(opt->samples), "must be between 1 and " + std::to_string(SceneLimits{}.max_per_element));
    options.samples = opt->samples;
    if (opt->threads < 1 || opt->threads > 256)
      throw BadInput("--threads", std::to_string(opt->threads), "must be between 1 and 256");
    options.threads = opt->threads;
    for (int r : opt->refine)
      if (r < 1 || r > 1024) throw BadInput("--refine", std::to_string(r), "levels must be between 1 and 1024");
    options.refine = opt->refine;
    const auto basis = parse_basis(opt->basis);
    if (!basis) throw BadInput("--basis", opt->basis, "unknown basis (scaled, global, legendre)");
    options.basis = *basis;
    std::vector<SceneSpec> scenes;
    std::vector<CloudSpec> clouds;
    const SceneOptions singular_allowed{.foreign_tables = {}, .gram_everywhere = false, .limits = {}};
    for (const auto& path : opt->scenes) {
      if (is_cloud_scene(read_scene_text(path), path)) {
        clouds.push_back(read_cloud_scene(path));
        continue;
      }
      scenes.push_back(read_scene(path, singular_allowed));
      if (scenes.back().per_target()) require_one_dilation(scenes.back(), "audit");
    }
    std::vector<audit::SceneAudit> audits;
    std::vector<audit::CloudAudit> cloud_audits;
    bool goal = true;
    for (const auto& scene : scenes) {
      const auto start = std::chrono::steady_clock::now();
      if (!opt->quiet)
        std::cerr << "audit " << audits.size() + 1 << "/" << scenes.size() << ": " << scene.path << " ..." << std::flush;
      audits.push_back(audit::audit_scene(scene, options));
      if (!opt->quiet)
        std::cerr << " " << audits.back().points.size() << " points, "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n";
      audit::print_audit(std::cout, audits.back());
      goal = goal && audit::summarize(audits.back(), options.basis).goal_met;
      if (!opt->plot.empty()) audit::write_plots(opt->plot, audits.back());
    }
    // Point clouds: the exact rank and its reason at every sample point
    // (--samples, --refine, --basis and --plot are the 1D audit's).
    for (const auto& cloud : clouds) {
      cloud_audits.push_back(audit::audit_cloud(cloud, opt->threads));
      audit::print_cloud_audit(std::cout, cloud_audits.back());
      goal = goal && cloud_audits.back().goal_met();
    }
    if (opt->table) audit::print_error_table(std::cout, audits);
    if (!opt->report.empty()) {
      nlohmann::json doc;
      if (audits.size() + cloud_audits.size() == 1) {
        doc = audits.empty() ? audit::to_json(cloud_audits.front()) : audit::to_json(audits.front());
      } else {
        doc["scenes"] = nlohmann::json::array();
        for (const auto& a : audits) doc["scenes"].push_back(audit::to_json(a));
        for (const auto& a : cloud_audits) doc["scenes"].push_back(audit::to_json(a));
      }
      doc["tool"] = "enrich";
      doc["version"] = version;
      write_file_atomically(opt->report, doc.dump(2) + "\n");
    }
    return goal ? exit_ok : exit_check_failed;
  };
}

}  // namespace enrich::cli
